#include "slam/preprocess/depth_to_cloud.hpp"

#include <stdexcept>

namespace rgbdlab::slam {

namespace {

void CheckInput(const SensorFrame& frame, const DepthToCloudConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const CameraIntrinsics& K = frame.intrinsics;
  if (frame.depth.width != K.width || frame.depth.height != K.height ||
      frame.depth.depth_m.size() != static_cast<size_t>(K.width) * K.height) {
    throw std::invalid_argument("DepthToCloud: depth image is " +
                                std::to_string(frame.depth.width) + "x" +
                                std::to_string(frame.depth.height) + " but the intrinsics say " +
                                std::to_string(K.width) + "x" + std::to_string(K.height));
  }
}

}  // namespace

std::optional<std::string> DepthToCloudConfig::Validate() const {
  if (!(min_range_m >= 0.0)) return "DepthToCloudConfig::min_range_m must be >= 0";
  if (!(max_range_m > min_range_m)) return "DepthToCloudConfig::max_range_m must be > min_range_m";
  if (pixel_stride < 1) return "DepthToCloudConfig::pixel_stride must be >= 1";
  return std::nullopt;
}

PointCloud DepthToCloud(const SensorFrame& frame, const DepthToCloudConfig& config) {
  CheckInput(frame, config);
  const CameraIntrinsics& K = frame.intrinsics;

  PointCloud cloud;
  for (int v = 0; v < K.height; v += config.pixel_stride) {
    for (int u = 0; u < K.width; u += config.pixel_stride) {
      const double z = frame.depth.at(u, v);
      // zero depth means "no return"; the range gate drops it too
      if (!(z >= config.min_range_m && z <= config.max_range_m)) continue;
      cloud.push_back(BackProject(K, u, v, z));
    }
  }
  return cloud;
}

PixelCloud DepthToPixelCloud(const SensorFrame& frame, const DepthToCloudConfig& config) {
  CheckInput(frame, config);
  const CameraIntrinsics& K = frame.intrinsics;
  const bool has_color = frame.rgb.width == K.width && frame.rgb.height == K.height &&
                         frame.rgb.rgb.size() == static_cast<size_t>(K.width) * K.height * 3;

  PixelCloud out;
  for (int v = 0; v < K.height; v += config.pixel_stride) {
    for (int u = 0; u < K.width; u += config.pixel_stride) {
      const double z = frame.depth.at(u, v);
      if (!(z >= config.min_range_m && z <= config.max_range_m)) continue;
      out.points.push_back(BackProject(K, u, v, z));
      out.pixels.emplace_back(u, v);
      if (has_color) {
        const size_t i = (static_cast<size_t>(v) * K.width + u) * 3;
        out.colors.emplace_back(frame.rgb.rgb[i], frame.rgb.rgb[i + 1], frame.rgb.rgb[i + 2]);
      }
    }
  }
  return out;
}

}  // namespace rgbdlab::slam
