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

/// Parameters of DepthToOrganizedCloud()'s normals: the "average 3D gradient" of an organised
/// cloud (Holzer et al. 2012, as PCL's IntegralImageNormalEstimation AVERAGE_3D_GRADIENT): the
/// points are box-averaged over a window, and the normal at a pixel is the cross product of the
/// differences of those averages to its left and right and above and below.
struct ImageNormalsConfig {
  /// Half size of the averaging window, and the pixel distance of the differences [px] (ours:
  /// 4, a 9 x 9 window, spans ~2 cm at 1 m and ~6 cm at 3 m, enough to smooth the Kinect's
  /// disparity steps). @pre >= 1.
  int window_px = 4;
  /// No normal where any of the four averaged neighbours differs in depth from the pixel by more
  /// than this fraction of its depth (a depth discontinuity) [1] (ours). @pre > 0.
  double max_depth_change = 0.05;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(window_px));
    a->Visit(RGBDLAB_NVP(max_depth_change));
  }
};

/// A depth image back-projected in place: one entry per pixel, row-major.
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  /// Camera frame [m]; NaN where the pixel has no return in range.
  std::vector<Eigen::Vector3d> points;
  /// Unit normals facing the camera; zero where none could be estimated (no point, too few
  /// neighbours, a depth discontinuity, the image border).
  std::vector<Eigen::Vector3d> normals;
  /// Each point moved along its normal onto the plane through its window's average: the
  /// surface without the Kinect's disparity terraces (a registration target); NaN where there
  /// is no normal.
  std::vector<Eigen::Vector3d> surface_points;
};

/// Back-projects every pixel in range (config.pixel_stride must be 1) and estimates its normal
/// from the neighbouring pixels (ImageNormalsConfig). Rows in parallel; deterministic.
/// @throws std::exception as DepthToCloud(), or if pixel_stride != 1 or `normals` is invalid.
OrganizedCloud DepthToOrganizedCloud(const SensorFrame& frame,
                                     const DepthToCloudConfig& config = {},
                                     const ImageNormalsConfig& normals = {});

/// As above, into `out`: a caller that passes the same OrganizedCloud for every frame reuses its
/// buffers (three 7 MB arrays at 640 x 480) instead of allocating and page-faulting them anew.
void DepthToOrganizedCloud(const SensorFrame& frame,
                           const DepthToCloudConfig& config,
                           const ImageNormalsConfig& normals,
                           OrganizedCloud* out);

/// Back-projects one pixel (u, v) with depth z [m] through the intrinsics K: camera frame [m].
inline Eigen::Vector3d BackProject(const CameraIntrinsics& K, double u, double v, double z) {
  return {(u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z};
}

}  // namespace rgbdlab::slam
