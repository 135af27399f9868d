#pragma once

/// Dynamic-object elimination (paper 002, Fig. 3): a person detector on every frame, then the
/// frame is dropped (the paper) or the detected pixels are masked (its suggested next step)
/// before the frame goes on to the mapper.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/dynamic/detector.hpp"
#include "slam/dynamic/geometric_detector.hpp"

namespace rgbdlab::slam {

/// The detector of the stage.
enum class DetectorKind { kHaar, kHog, kDnn, kGeometric };
/// What happens to a frame with a detection.
enum class EliminationMode {
  kDrop,  ///< The frame does not reach the mapper (paper 002).
  kMask,  ///< The depth of the boxes (geometric: of the regions), dilated, is removed.
};

/// "haar", "hog", "dnn", "geometric"; std::nullopt for another word.
std::optional<DetectorKind> ParseDetectorKind(const std::string& word);
/// "drop", "mask"; std::nullopt for another word.
std::optional<EliminationMode> ParseEliminationMode(const std::string& word);

/// Parameters of DynamicStage (PipelineConfig::dynamic).
struct DynamicConfig {
  bool enabled = false;           ///< Off: frames go to the mapper untouched.
  std::string detector = "haar";  ///< "haar", "hog", "dnn" or "geometric" (DetectorKind).
  std::string mode = "drop";      ///< "drop" or "mask" (EliminationMode).
  /// Masks grow by this many pixels around each box or region (the detectors' boxes are loose
  /// and a region misses the mixed pixels at its edge) [px] (ours). @pre >= 0.
  int margin_px = 8;
  HaarConfig haar;            ///< Used when detector is "haar".
  HogConfig hog;              ///< Used when detector is "hog".
  DnnConfig dnn;              ///< Used when detector is "dnn".
  GeometricConfig geometric;  ///< Used when detector is "geometric".

  DetectorKind detector_kind() const;        ///< @pre Validate() passed.
  EliminationMode elimination_mode() const;  ///< @pre Validate() passed.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(detector));
    a->Visit(RGBDLAB_NVP(mode));
    a->Visit(RGBDLAB_NVP(margin_px));
    a->Visit(RGBDLAB_NVP(haar));
    a->Visit(RGBDLAB_NVP(hog));
    a->Visit(RGBDLAB_NVP(dnn));
    a->Visit(RGBDLAB_NVP(geometric));
  }
};

/// What the stage did to one frame (RESULT/dynamic.csv and RESULT/dynamic_masks/).
struct DynamicRecord {
  std::uint64_t index = 0;  ///< SensorFrame::index.
  TimestampNs stamp_ns = 0;
  std::vector<DetectionBox> boxes;  ///< The detector's boxes (geometric: its regions' boxes).
  bool dropped = false;             ///< The frame did not reach the mapper.
  int masked_pixels = 0;            ///< Depth pixels removed (mask mode) [px].
  double detector_ms = 0.0;         ///< Wall time of the detector, steady clock [ms].
  /// In mask mode with a detection: row-major, 1 where depth was removed, of mask_width x
  /// mask_height (the frame's depth image); otherwise empty.
  std::vector<std::uint8_t> mask;
  int mask_width = 0;
  int mask_height = 0;
};

/// The pixels of `boxes`, each grown by margin_px and clipped to the image (1 inside).
std::vector<std::uint8_t> MaskOfBoxes(const std::vector<DetectionBox>& boxes,
                                      int width,
                                      int height,
                                      int margin_px);
/// `mask` dilated by margin_px in the chessboard metric (a (2 margin + 1)^2 square).
std::vector<std::uint8_t> DilateMask(const std::vector<std::uint8_t>& mask,
                                     int width,
                                     int height,
                                     int margin_px);
/// Sets the depth of every masked pixel to 0 (no return); returns how many had a return.
/// @pre mask is empty or of the depth image's size.
int ApplyMask(const std::vector<std::uint8_t>& mask, DepthImage* depth);

/// The elimination stage: detect, then drop or mask.
class DynamicStage {
 public:
  /// @throws std::exception if the config is invalid or the detector cannot be loaded.
  explicit DynamicStage(const DynamicConfig& config);

  /// Runs the detector on `frame` (the geometric one at the constant-velocity prediction from
  /// the last two observed poses); returns false when the frame is to be dropped. When it masked
  /// pixels (record->mask not empty), *masked holds the frame without their depth; otherwise
  /// *masked is untouched and `frame` goes on as it is. `record` receives what was done.
  bool Apply(const SensorFrame& frame, DynamicRecord* record, SensorFrame* masked);
  /// The frame (as it came, before masking) that the pipeline placed at T_map_camera.
  void Observe(const SensorFrame& frame, const Pose& T_map_camera);

  const DynamicConfig& config() const { return config_; }

 private:
  DynamicConfig config_;
  std::unique_ptr<Detector> detector_;
  std::vector<std::uint8_t> last_regions_;  // the last frame's detected pixels (for Observe)
  // the stamps and poses of the last two observed frames (the prediction's motion)
  std::optional<Pose> Predict(TimestampNs stamp_ns) const;
  std::deque<std::pair<TimestampNs, Pose>> placed_;
};

}  // namespace rgbdlab::slam
