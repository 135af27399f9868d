#include "slam/mapping/colorize.hpp"

#include <cmath>

namespace rgbdlab::slam {

std::vector<Rgb8> ColorsFromImage(const PointCloud& points_camera, const SensorFrame& frame) {
  const RgbImage& rgb = frame.rgb;
  if (rgb.empty() || rgb.width != frame.depth.width || rgb.height != frame.depth.height) return {};
  const CameraIntrinsics& K = frame.intrinsics;

  std::vector<Rgb8> colors(points_camera.size(), Rgb8(128, 128, 128));
  for (size_t i = 0; i < points_camera.size(); ++i) {
    const Eigen::Vector3d& p = points_camera[i];
    if (!(p.z() > 0.0)) continue;
    // pinhole projection to the nearest pixel
    const long u = std::lround(K.fx * p.x() / p.z() + K.cx);
    const long v = std::lround(K.fy * p.y() / p.z() + K.cy);
    if (u < 0 || v < 0 || u >= rgb.width || v >= rgb.height) continue;
    const size_t at = 3 * (static_cast<size_t>(v) * rgb.width + static_cast<size_t>(u));
    colors[i] = Rgb8(rgb.rgb[at], rgb.rgb[at + 1], rgb.rgb[at + 2]);
  }
  return colors;
}

}  // namespace rgbdlab::slam
