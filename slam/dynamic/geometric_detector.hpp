#pragma once

/// A person detector with no appearance model (ours, beyond paper 002): the pixels whose depth is
/// nearer than the static scene that an earlier registered frame saw along the same ray, by more
/// than the Kinect's noise, grown into connected regions.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "slam/dynamic/detector.hpp"
#include "slam/registration/rgbd_alignment.hpp"

namespace rgbdlab::slam {

/// Parameters of the geometric detector.
struct GeometricConfig {
  /// The frame is compared with the processed frame this many frames earlier (or the oldest one
  /// kept, at the start): a walker at 1 m/s moves 40 cm in 12 frames at 30 Hz [1] (ours). @pre
  /// >= 1.
  int reference_frames_back = 12;
  DepthNoiseModel noise;  ///< Kinect depth sigma (Nguyen's axial sigma, disparity step).
  /// A pixel is a seed when its depth is nearer than the reference's by more than this many
  /// sigmas of the two returns ... [1] (ours). @pre > 0.
  double seed_sigmas = 4.0;
  /// ... plus this, for the pose prediction's error [m] (ours). @pre >= 0.
  double seed_margin_m = 0.05;
  /// ... plus this share of the depth, for the prediction's rotation error [1] (ours). @pre >= 0.
  double seed_margin_per_m = 0.02;
  /// Seeds are eroded by this many pixels first, so that one-pixel slivers along depth edges (the
  /// pose prediction's error) do not seed a region [px] (ours). @pre >= 0.
  int erode_px = 2;
  /// A region grows into a 4-neighbour whose depth differs by less than this [m] ... (ours). @pre >
  /// 0.
  double grow_step_m = 0.06;
  /// ... and that is not the reference's static surface: nearer than it by more than this many
  /// sigmas, unseen by it, or dynamic in it (a pixel farther than the reference is the floor or
  /// wall where the walker stood, not the walker) [1]. @pre >= 0.
  double grow_sigmas = 2.0;
  /// Regions smaller than this are dropped [px] (ours: a person at 4 m covers about 3000). @pre
  /// >= 1.
  int min_region_px = 300;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(reference_frames_back));
    a->Visit(RGBDLAB_NVP(noise));
    a->Visit(RGBDLAB_NVP(seed_sigmas));
    a->Visit(RGBDLAB_NVP(seed_margin_m));
    a->Visit(RGBDLAB_NVP(seed_margin_per_m));
    a->Visit(RGBDLAB_NVP(erode_px));
    a->Visit(RGBDLAB_NVP(grow_step_m));
    a->Visit(RGBDLAB_NVP(grow_sigmas));
    a->Visit(RGBDLAB_NVP(min_region_px));
  }
};

/// The geometric detector. It keeps the last reference_frames_back processed frames (depth,
/// estimated pose, and the pixels it called dynamic). For a new frame it warps the reference's
/// depth into the predicted camera (nearest surface wins) and marks:
///  - seeds: nearer than the reference by seed_sigmas x sigma + margins, eroded by erode_px;
///  - regions: grown from the seeds over depth-continuous neighbours that the reference does not
///    explain as static (a walker's body overlapping where it stood is dynamic in the reference);
/// and keeps the regions of at least min_region_px, each with its bounding box (score = pixels).
/// Before the first frame with a prediction there is nothing to compare with: no detections.
class GeometricDetector final : public Detector {
 public:
  /// @throws std::invalid_argument if the config is invalid.
  explicit GeometricDetector(const GeometricConfig& config);
  Detections Detect(const DetectorInput& input) override;
  void Observe(const SensorFrame& frame,
               const std::vector<std::uint8_t>& dynamic_mask,
               const Pose& T_map_camera) override;
  const GeometricConfig& config() const { return config_; }

 private:
  struct Reference {
    CameraIntrinsics intrinsics;
    std::vector<float> depth_m;
    std::vector<std::uint8_t> dynamic;
    Pose T_map_camera = Pose::Identity();
  };
  // the reference's depth and dynamic flags in the current camera (0 depth: unseen)
  void WarpReference(const Reference& reference,
                     const CameraIntrinsics& K,
                     const Pose& T_camera_reference);

  GeometricConfig config_;
  std::deque<Reference> references_;
  std::vector<float> warped_depth_m_;
  std::vector<std::uint8_t> warped_dynamic_;
};

}  // namespace rgbdlab::slam
