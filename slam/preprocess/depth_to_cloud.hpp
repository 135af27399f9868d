#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of DepthToCloud().
struct DepthToCloudConfig {
  double min_range_m = 0.2;  ///< Returns closer than this (in z) are dropped [m]. @pre >= 0.
  double max_range_m =
      8.0;               ///< Returns farther than this (in z) are dropped [m]. @pre > min_range_m.
  int pixel_stride = 1;  ///< Use every n-th pixel in u and v. @pre >= 1.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(min_range_m));
    a->Visit(RGBDLAB_NVP(max_range_m));
    a->Visit(RGBDLAB_NVP(pixel_stride));
  }
};

/// Back-projects a depth image into a point cloud in the camera frame (pinhole, no distortion).
/// Pixels are visited row by row, so the output order is deterministic.
/// @throws std::exception if the config is invalid or the depth image does not match the
/// intrinsics' size.
PointCloud DepthToCloud(const SensorFrame& frame, const DepthToCloudConfig& config = {});

/// A camera-frame cloud that remembers where each point came from (for feature steps).
struct PixelCloud {
  PointCloud points;                    ///< Camera frame [m].
  std::vector<Eigen::Vector2i> pixels;  ///< (u, v) of each point [px]; same length as points.
  /// RGB of each point, same length as points when the frame has an RGB image the size of the
  /// depth image (registered depth), else empty.
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> colors;
};

/// As DepthToCloud(), but also returns each point's pixel and, when available, its colour.
/// @throws std::exception as DepthToCloud().
PixelCloud DepthToPixelCloud(const SensorFrame& frame, const DepthToCloudConfig& config = {});

/// Back-projects one pixel (u, v) with depth z [m] through the intrinsics K: camera frame [m].
inline Eigen::Vector3d BackProject(const CameraIntrinsics& K, double u, double v, double z) {
  return {(u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z};
}

}  // namespace rgbdlab::slam
