#include "slam/dynamic/dynamic_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace rgbdlab::slam {

std::optional<DetectorKind> ParseDetectorKind(const std::string& word) {
  if (word == "haar") return DetectorKind::kHaar;
  if (word == "hog") return DetectorKind::kHog;
  if (word == "dnn") return DetectorKind::kDnn;
  if (word == "geometric") return DetectorKind::kGeometric;
  return std::nullopt;
}

std::optional<EliminationMode> ParseEliminationMode(const std::string& word) {
  if (word == "drop") return EliminationMode::kDrop;
  if (word == "mask") return EliminationMode::kMask;
  return std::nullopt;
}

DetectorKind DynamicConfig::detector_kind() const {
  return ParseDetectorKind(detector).value();
}
EliminationMode DynamicConfig::elimination_mode() const {
  return ParseEliminationMode(mode).value();
}

std::optional<std::string> DynamicConfig::Validate() const {
  if (!ParseDetectorKind(detector)) {
    return "DynamicConfig::detector must be \"haar\", \"hog\", \"dnn\" or \"geometric\", got \"" +
           detector + "\"";
  }
  if (!ParseEliminationMode(mode)) {
    return "DynamicConfig::mode must be \"drop\" or \"mask\", got \"" + mode + "\"";
  }
  if (margin_px < 0) return "DynamicConfig::margin_px must be >= 0";
  if (auto e = haar.Validate()) return "DynamicConfig::haar: " + *e;
  if (auto e = hog.Validate()) return "DynamicConfig::hog: " + *e;
  if (auto e = dnn.Validate()) return "DynamicConfig::dnn: " + *e;
  if (auto e = geometric.Validate()) return "DynamicConfig::geometric: " + *e;
  if (enabled && detector == "dnn" && dnn.model.empty()) {
    return "DynamicConfig::dnn.model must name a .cfg or .onnx file for the \"dnn\" detector";
  }
  return std::nullopt;
}

std::vector<std::uint8_t> MaskOfBoxes(const std::vector<DetectionBox>& boxes,
                                      int width,
                                      int height,
                                      int margin_px) {
  std::vector<std::uint8_t> mask(static_cast<size_t>(width) * height, 0);
  for (const DetectionBox& b : boxes) {
    const int u0 = std::max(0, b.x - margin_px), v0 = std::max(0, b.y - margin_px);
    const int u1 = std::min(width, b.x + b.width + margin_px);
    const int v1 = std::min(height, b.y + b.height + margin_px);
    for (int v = v0; v < v1; ++v) {
      std::fill(mask.begin() + static_cast<std::ptrdiff_t>(v) * width + u0,
                mask.begin() + static_cast<std::ptrdiff_t>(v) * width + std::max(u0, u1),
                1);
    }
  }
  return mask;
}

std::vector<std::uint8_t> DilateMask(const std::vector<std::uint8_t>& mask,
                                     int width,
                                     int height,
                                     int margin_px) {
  if (margin_px == 0) return mask;
  // a row pass, then a column pass of running maxima
  std::vector<std::uint8_t> rows(mask.size(), 0), out(mask.size(), 0);
  for (int v = 0; v < height; ++v) {
    const size_t row = static_cast<size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      if (!mask[row + u]) continue;
      std::fill(
          rows.begin() + static_cast<std::ptrdiff_t>(row) + std::max(0, u - margin_px),
          rows.begin() + static_cast<std::ptrdiff_t>(row) + std::min(width, u + margin_px + 1),
          1);
    }
  }
  for (int u = 0; u < width; ++u) {
    for (int v = 0; v < height; ++v) {
      if (!rows[static_cast<size_t>(v) * width + u]) continue;
      for (int k = std::max(0, v - margin_px); k <= std::min(height - 1, v + margin_px); ++k) {
        out[static_cast<size_t>(k) * width + u] = 1;
      }
    }
  }
  return out;
}

int ApplyMask(const std::vector<std::uint8_t>& mask, DepthImage* depth) {
  if (mask.empty()) return 0;
  if (mask.size() != depth->depth_m.size()) {
    throw std::invalid_argument("ApplyMask: the mask is not of the depth image's size");
  }
  int removed = 0;
  for (size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    removed += depth->depth_m[i] > 0.0f ? 1 : 0;
    depth->depth_m[i] = 0.0f;
  }
  return removed;
}

namespace {

std::unique_ptr<Detector> MakeDetector(const DynamicConfig& config) {
  switch (config.detector_kind()) {
    case DetectorKind::kHaar:
      return MakeHaarDetector(config.haar);
    case DetectorKind::kHog:
      return MakeHogDetector(config.hog);
    case DetectorKind::kDnn:
      return MakeDnnDetector(config.dnn);
    case DetectorKind::kGeometric:
      return std::make_unique<GeometricDetector>(config.geometric);
  }
  throw std::logic_error("MakeDetector: unknown detector");
}

// T_a_b scaled along its geodesic by s (constant-velocity extrapolation)
Pose ScaleMotion(const Pose& T, double s) {
  const Eigen::AngleAxisd rotation(T.linear());
  Pose out = Pose::Identity();
  out.linear() = Eigen::AngleAxisd(rotation.angle() * s, rotation.axis()).toRotationMatrix();
  out.translation() = s * T.translation();
  return out;
}

}  // namespace

DynamicStage::DynamicStage(const DynamicConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  detector_ = MakeDetector(config_);
}

std::optional<Pose> DynamicStage::Predict(TimestampNs stamp_ns) const {
  if (placed_.size() < 2) return std::nullopt;
  const auto& [t0, T0] = placed_.front();
  const auto& [t1, T1] = placed_.back();
  if (t1 <= t0) return T1;
  const double s = static_cast<double>(stamp_ns - t1) / static_cast<double>(t1 - t0);
  return T1 * ScaleMotion(T0.inverse() * T1, s);
}

bool DynamicStage::Apply(const SensorFrame& frame, DynamicRecord* record, SensorFrame* masked) {
  *record = DynamicRecord{};
  record->index = frame.index;
  record->stamp_ns = frame.stamp_ns;
  const auto start = std::chrono::steady_clock::now();
  DetectorInput input;
  input.frame = &frame;
  if (const std::optional<Pose> predicted = Predict(frame.stamp_ns)) {
    input.T_map_camera_predicted = *predicted;
    input.has_prediction = true;
  }
  Detections detections = detector_->Detect(input);
  record->detector_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  record->boxes = detections.boxes;
  last_regions_ = std::move(detections.region_mask);

  if (record->boxes.empty()) return true;
  // drop: the frame does not reach the mapper
  if (config_.elimination_mode() == EliminationMode::kDrop) {
    record->dropped = true;
    return false;
  }
  // mask: the regions (or the boxes), grown by the margin, lose their depth
  const int w = frame.depth.width, h = frame.depth.height;
  record->mask = last_regions_.empty() ? MaskOfBoxes(record->boxes, w, h, config_.margin_px)
                                       : DilateMask(last_regions_, w, h, config_.margin_px);
  record->mask_width = w;
  record->mask_height = h;
  *masked = frame;
  record->masked_pixels = ApplyMask(record->mask, &masked->depth);
  return true;
}

void DynamicStage::Observe(const SensorFrame& frame, const Pose& T_map_camera) {
  detector_->Observe(frame, last_regions_, T_map_camera);
  placed_.emplace_back(frame.stamp_ns, T_map_camera);
  while (placed_.size() > 2) placed_.pop_front();
}

}  // namespace rgbdlab::slam
