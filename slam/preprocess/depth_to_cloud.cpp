#include "slam/preprocess/depth_to_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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
  // room for every pixel: no regrowth (only the pages that are written are touched)
  const int s = config.pixel_stride;
  cloud.reserve(static_cast<size_t>((K.width + s - 1) / s) * ((K.height + s - 1) / s));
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

std::optional<std::string> ImageNormalsConfig::Validate() const {
  if (window_px < 1) return "ImageNormalsConfig::window_px must be >= 1";
  if (!(max_depth_change > 0.0)) return "ImageNormalsConfig::max_depth_change must be > 0";
  return std::nullopt;
}

namespace {

// sums of the valid points (and their count) over a rectangle of pixels, from an integral image
class PointIntegral {
 public:
  // every entry is written by the two parallel passes (no serial zero fill of ~10 MB)
  PointIntegral(const std::vector<Eigen::Vector3d>& points, int width, int height)
      : stride_(width + 1), sums_(static_cast<size_t>(width + 1) * (height + 1)) {
    // prefix sums along each row, then down each column (both passes in parallel)
    tbb::parallel_for(tbb::blocked_range<int>(0, height + 1), [&](const auto& rows) {
      for (int v = rows.begin(); v != rows.end(); ++v) {
        Eigen::Vector4d acc = Eigen::Vector4d::Zero();
        at(0, v) = acc;
        for (int u = 0; u < width; ++u) {
          if (v > 0) {
            const Eigen::Vector3d& p = points[static_cast<size_t>(v - 1) * width + u];
            if (!std::isnan(p.z())) acc += Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
          }
          at(u + 1, v) = acc;
        }
      }
    });
    tbb::parallel_for(tbb::blocked_range<int>(1, width + 1, 64), [&](const auto& cols) {
      for (int v = 2; v <= height; ++v) {
        for (int u = cols.begin(); u != cols.end(); ++u) at(u, v) += at(u, v - 1);
      }
    });
  }

  // (sum x, sum y, sum z, count) over pixels u0..u1, v0..v1 (inclusive, inside the image)
  Eigen::Vector4d Box(int u0, int v0, int u1, int v1) const {
    return at(u1 + 1, v1 + 1) - at(u0, v1 + 1) - at(u1 + 1, v0) + at(u0, v0);
  }

 private:
  Eigen::Vector4d& at(int u, int v) { return sums_[static_cast<size_t>(v) * stride_ + u]; }
  const Eigen::Vector4d& at(int u, int v) const {
    return sums_[static_cast<size_t>(v) * stride_ + u];
  }

  int stride_;
  std::vector<Eigen::Vector4d> sums_;  // (height + 1) x (width + 1), zero first row and column
};

}  // namespace

OrganizedCloud DepthToOrganizedCloud(const SensorFrame& frame,
                                     const DepthToCloudConfig& config,
                                     const ImageNormalsConfig& normals) {
  OrganizedCloud out;
  DepthToOrganizedCloud(frame, config, normals, &out);
  return out;
}

void DepthToOrganizedCloud(const SensorFrame& frame,
                           const DepthToCloudConfig& config,
                           const ImageNormalsConfig& normals,
                           OrganizedCloud* out) {
  CheckInput(frame, config);
  if (config.pixel_stride != 1) {
    throw std::invalid_argument("DepthToOrganizedCloud: pixel_stride must be 1");
  }
  if (const auto error = normals.Validate()) throw std::invalid_argument(*error);
  const CameraIntrinsics& K = frame.intrinsics;
  const int W = K.width;
  const int H = K.height;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // every pass below writes each of its pixels, so the buffers need no fill (and, reused
  // across frames, no allocation: each is 7 MB at 640 x 480)
  out->width = W;
  out->height = H;
  const size_t n = static_cast<size_t>(W) * H;
  out->points.resize(n);
  out->normals.resize(n);
  out->surface_points.resize(n);
  std::vector<Eigen::Vector3d>& points = out->points;
  // the window averages live in surface_points until the last pass replaces each by its pixel's
  // surface point
  std::vector<Eigen::Vector3d>& means = out->surface_points;

  // back-projection, row by row; NaN where there is no return in range
  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const auto& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v) {
      for (int u = 0; u < W; ++u) {
        const double z = frame.depth.at(u, v);
        points[static_cast<size_t>(v) * W + u] = z >= config.min_range_m && z <= config.max_range_m
                                                     ? BackProject(K, u, v, z)
                                                     : Eigen::Vector3d::Constant(nan);
      }
    }
  });

  // the average of the window centred at each pixel; NaN where too few of its pixels have one
  const int r = normals.window_px;
  const double min_count = 0.5 * (2 * r + 1) * (2 * r + 1);
  {
    const PointIntegral integral(points, W, H);
    tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const auto& rows) {
      for (int v = rows.begin(); v != rows.end(); ++v) {
        const int v0 = std::max(0, v - r);
        const int v1 = std::min(H - 1, v + r);
        for (int u = 0; u < W; ++u) {
          const Eigen::Vector4d s =
              integral.Box(std::max(0, u - r), v0, std::min(W - 1, u + r), v1);
          means[static_cast<size_t>(v) * W + u] = s.w() >= min_count
                                                      ? Eigen::Vector3d(s.head<3>() / s.w())
                                                      : Eigen::Vector3d::Constant(nan);
        }
      }
    });
  }

  // normals: cross product of the differences of box-averaged points r pixels to either side;
  // zero at the border, where a point is missing or at a depth discontinuity
  const auto normal_at = [&](int u, int v) -> Eigen::Vector3d {
    if (v < r || v >= H - r || u < r || u >= W - r) return Eigen::Vector3d::Zero();
    const size_t i = static_cast<size_t>(v) * W + u;
    const Eigen::Vector3d& p = points[i];
    if (std::isnan(p.z())) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d& left = means[i - r];
    const Eigen::Vector3d& right = means[i + r];
    const Eigen::Vector3d& up = means[i - static_cast<size_t>(r) * W];
    const Eigen::Vector3d& down = means[i + static_cast<size_t>(r) * W];
    const double max_change = normals.max_depth_change * p.z();
    // NaN fails these tests too
    if (!(std::abs(left.z() - p.z()) <= max_change && std::abs(right.z() - p.z()) <= max_change &&
          std::abs(up.z() - p.z()) <= max_change && std::abs(down.z() - p.z()) <= max_change)) {
      return Eigen::Vector3d::Zero();
    }
    Eigen::Vector3d normal = (right - left).cross(down - up);
    const double norm = normal.norm();
    if (!(norm > 0.0) || std::isnan(means[i].z())) return Eigen::Vector3d::Zero();
    normal /= norm;
    if (normal.dot(p) > 0.0) normal = -normal;  // face the camera
    return normal;
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, H), [&](const auto& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v) {
      for (int u = 0; u < W; ++u) out->normals[static_cast<size_t>(v) * W + u] = normal_at(u, v);
    }
  });

  // surface points: each point moved along its normal onto its window's plane (reads only its
  // own pixel's average, so it can overwrite it)
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const auto& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const Eigen::Vector3d& normal = out->normals[i];
      out->surface_points[i] =
          normal.isZero() ? Eigen::Vector3d::Constant(nan)
                          : Eigen::Vector3d(points[i] - normal * normal.dot(points[i] - means[i]));
    }
  });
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
