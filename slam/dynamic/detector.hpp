#pragma once

/// Person detectors behind one interface (paper 002, section V): each returns boxes with scores
/// in the pixels of the frame's depth image (registered to RGB), and the geometric detector also
/// the pixels it found.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// An axis-aligned box in image pixels: columns [x, x + width), rows [y, y + height).
struct DetectionBox {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  double score = 0.0;  ///< The detector's confidence; larger is surer (its own scale).
};

/// What a detector found in one frame.
struct Detections {
  std::vector<DetectionBox> boxes;
  /// Row-major, one byte per pixel of the depth image, 1 where a pixel is dynamic; empty for the
  /// detectors that give boxes only.
  std::vector<std::uint8_t> region_mask;
};

/// What a detector sees of a frame: the sensor frame and, for the geometric detector, where the
/// pipeline expects the camera to be (its constant-velocity prediction; never the truth).
struct DetectorInput {
  const SensorFrame* frame = nullptr;
  Pose T_map_camera_predicted = Pose::Identity();
  bool has_prediction = false;  ///< False before the pipeline has placed two frames.
};

/// A person detector. Detect() may keep state across frames (the geometric detector compares a
/// frame with the frames before it); Observe() tells it where a processed frame ended up.
class Detector {
 public:
  virtual ~Detector() = default;
  virtual Detections Detect(const DetectorInput& input) = 0;
  /// The frame after the pipeline placed it at T_map_camera, with the mask of the pixels this
  /// detector called dynamic (empty: none). The default ignores it.
  virtual void Observe(const SensorFrame& /*frame*/,
                       const std::vector<std::uint8_t>& /*dynamic_mask*/,
                       const Pose& /*T_map_camera*/) {}
};

/// Viola-Jones Haar cascades (the paper's fast detector): OpenCV's cascades of Debian's
/// opencv-data package, run on the grey image; a hit of any cascade is a person.
struct HaarConfig {
  /// Folder of the cascade files (Debian opencv-data).
  std::string cascade_dir = "/usr/share/opencv4/haarcascades";
  /// The cascades, by file name in cascade_dir (paper 002: faces and bodies). @pre not empty.
  std::vector<std::string> cascades = {"haarcascade_frontalface_default.xml",
                                       "haarcascade_fullbody.xml",
                                       "haarcascade_upperbody.xml"};
  double scale_factor = 1.1;  ///< Image pyramid step (OpenCV's default) [1]. @pre > 1.
  int min_neighbors = 3;  ///< Overlapping hits needed to keep one (OpenCV's default). @pre >= 0.
  int min_size_px =
      40;  ///< Smallest object searched (a face at 4 m is about 30 px) [px]. @pre >= 1.
  /// A face or upper-body hit stands for the whole person below it: the box is extended to the
  /// body by the head-to-height proportion of an adult (a head is 1/7.5 of the height, the
  /// shoulders 3 heads wide); false keeps the cascade's own box.
  bool extend_to_body = true;
  /// Each cascade's hits are kept at level weights of at least this [1] (OpenCV's
  /// outputRejectLevels score; the cascades' last stage passes at about 0).
  double min_score = 0.0;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(cascade_dir));
    a->Visit(RGBDLAB_NVP(cascades));
    a->Visit(RGBDLAB_NVP(scale_factor));
    a->Visit(RGBDLAB_NVP(min_neighbors));
    a->Visit(RGBDLAB_NVP(min_size_px));
    a->Visit(RGBDLAB_NVP(extend_to_body));
    a->Visit(RGBDLAB_NVP(min_score));
  }
};

/// Dalal and Triggs' HOG with OpenCV's linear SVM for people (64 x 128 window).
struct HogConfig {
  double hit_threshold = 0.0;  ///< SVM margin a window needs (OpenCV's default) [1].
  int win_stride_px = 8;       ///< Window step (one HOG cell) [px]. @pre >= 1.
  double scale = 1.05;         ///< Pyramid step (OpenCV's default) [1]. @pre > 1.
  double group_threshold = 2;  ///< Overlapping windows needed to keep a box [1]. @pre >= 0.
  /// The window is 64 x 128 px around a person of about 48 x 100 px; each box is shrunk to the
  /// person as OpenCV's people detector sample does (10 % off each side, 7 % off the top, to
  /// 80 % of the height). False keeps the window.
  bool shrink_to_person = true;
  /// The image is enlarged by this before detection, so that people shorter than 128 px reach
  /// the window's size [1]. @pre >= 1.
  double upscale = 1.0;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(hit_threshold));
    a->Visit(RGBDLAB_NVP(win_stride_px));
    a->Visit(RGBDLAB_NVP(scale));
    a->Visit(RGBDLAB_NVP(group_threshold));
    a->Visit(RGBDLAB_NVP(shrink_to_person));
    a->Visit(RGBDLAB_NVP(upscale));
  }
};

/// A YOLO-style CNN through OpenCV DNN (the paper's tiny YOLOv3): darknet `.cfg` + `.weights`, or
/// an `.onnx` file whose outputs are YOLO rows (cx, cy, w, h, objectness, class scores...) in
/// input-relative units. No weights ship with rgbdlab: tiny YOLOv3 trained on COCO is
/// yolov3-tiny.cfg / yolov3-tiny.weights of the darknet project (pjreddie.com/darknet/yolo).
struct DnnConfig {
  std::string model;         ///< The .cfg or .onnx file. @pre not empty when the detector is "dnn".
  std::string weights;       ///< The darknet .weights file (empty for ONNX).
  int input_width_px = 416;  ///< Network input size (tiny YOLOv3: 416) [px]. @pre >= 1.
  int input_height_px = 416;     ///< ... [px]. @pre >= 1.
  int person_class = 0;          ///< The class index of a person (COCO: 0) [1]. @pre >= 0.
  double score_threshold = 0.5;  ///< Objectness x class score a box needs [1]. @pre in [0, 1].
  double nms_threshold =
      0.4;  ///< IoU above which the weaker box goes (darknet's) [1]. @pre in [0, 1].

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(model));
    a->Visit(RGBDLAB_NVP(weights));
    a->Visit(RGBDLAB_NVP(input_width_px));
    a->Visit(RGBDLAB_NVP(input_height_px));
    a->Visit(RGBDLAB_NVP(person_class));
    a->Visit(RGBDLAB_NVP(score_threshold));
    a->Visit(RGBDLAB_NVP(nms_threshold));
  }
};

/// @throws std::exception (naming the file) if a cascade cannot be loaded.
std::unique_ptr<Detector> MakeHaarDetector(const HaarConfig& config);
std::unique_ptr<Detector> MakeHogDetector(const HogConfig& config);
/// @throws std::exception (naming the file) if the network cannot be loaded.
std::unique_ptr<Detector> MakeDnnDetector(const DnnConfig& config);

/// The grey image of a frame's RGB (what the appearance detectors look at); the baseline of
/// BM_Detector. @pre the frame has RGB.
std::vector<std::uint8_t> GreyImage(const RgbImage& rgb);

}  // namespace rgbdlab::slam
