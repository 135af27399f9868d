#include "evaluation/metrics/overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "evaluation/metrics/error_stats.hpp"

namespace rgbdlab::eval {
namespace {

// frames loaded at once by SequenceOverlap: bounds the memory (1.2 MB per VGA frame)
constexpr size_t kBatchFrames = 32;

void CheckImage(const DepthImage& depth, const CameraIntrinsics& K, const char* which) {
  if (depth.width != K.width || depth.height != K.height ||
      depth.depth_m.size() != static_cast<size_t>(K.width) * K.height) {
    throw std::invalid_argument(std::string("CloudOverlap: ") + which + " depth image is " +
                                std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                                " but the intrinsics are " + std::to_string(K.width) + "x" +
                                std::to_string(K.height));
  }
}

}  // namespace

std::optional<std::string> OverlapConfig::Validate() const {
  if (pixel_stride < 1) return "OverlapConfig::pixel_stride must be >= 1";
  if (!(max_depth_difference_m > 0.0)) return "OverlapConfig::max_depth_difference_m must be > 0";
  if (!(relative_depth_difference >= 0.0)) {
    return "OverlapConfig::relative_depth_difference must be >= 0";
  }
  if (!(min_depth_m > 0.0)) return "OverlapConfig::min_depth_m must be > 0";
  return std::nullopt;
}

double CloudOverlap(const DepthImage& depth,
                    const Pose& T_world_camera,
                    const DepthImage& prev_depth,
                    const Pose& T_world_prev_camera,
                    const CameraIntrinsics& K,
                    const OverlapConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  CheckImage(depth, K, "current");
  CheckImage(prev_depth, K, "previous");
  const Eigen::Isometry3d T_prev_camera = T_world_prev_camera.inverse() * T_world_camera;
  const Eigen::Matrix3d R = T_prev_camera.linear();
  const Eigen::Vector3d t = T_prev_camera.translation();

  // whether the previous frame's depth at (u, v) agrees with z
  const auto agrees = [&](long u, long v, double z, double tolerance) {
    if (u < 0 || v < 0 || u >= K.width || v >= K.height) return false;
    const float z_prev = prev_depth.at(static_cast<int>(u), static_cast<int>(v));
    return z_prev > 0.0f && std::abs(z - z_prev) < tolerance;
  };

  long valid = 0;
  long overlapping = 0;
  for (int v = 0; v < K.height; v += config.pixel_stride) {
    for (int u = 0; u < K.width; u += config.pixel_stride) {
      const double z = depth.at(u, v);
      if (!(z > 0.0)) continue;
      ++valid;
      // back-project, move into the previous camera, project (pixel centres at integers)
      const Eigen::Vector3d p =
          R * Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z) + t;
      if (!(p.z() > config.min_depth_m)) continue;
      const double u_prev = K.fx * p.x() / p.z() + K.cx;
      const double v_prev = K.fy * p.y() / p.z() + K.cy;
      const long u_near = std::lround(u_prev);
      const long v_near = std::lround(v_prev);
      if (u_near < 0 || v_near < 0 || u_near >= K.width || v_near >= K.height) continue;
      const double tolerance =
          config.max_depth_difference_m + config.relative_depth_difference * p.z();
      bool seen = agrees(u_near, v_near, p.z(), tolerance);
      // a slanted surface: the other pixels of the 2x2 block around the projection
      const long u0 = static_cast<long>(std::floor(u_prev));
      const long v0 = static_cast<long>(std::floor(v_prev));
      for (long dv = 0; dv <= 1 && !seen; ++dv) {
        for (long du = 0; du <= 1 && !seen; ++du) {
          if (u0 + du == u_near && v0 + dv == v_near) continue;
          seen = agrees(u0 + du, v0 + dv, p.z(), tolerance);
        }
      }
      overlapping += seen ? 1 : 0;
    }
  }
  if (valid == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(overlapping) / static_cast<double>(valid);
}

OverlapStats SummarizeOverlaps(const std::vector<double>& values) {
  OverlapStats stats;
  stats.values = values;
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  const ErrorStats e = ComputeErrorStats(finite);
  stats.pairs = e.n;
  stats.mean = e.mean;
  stats.min = e.min;
  stats.median = e.median;
  stats.max = e.max;
  return stats;
}

OverlapStats SequenceOverlap(const std::vector<Pose>& T_world_camera,
                             const std::function<DepthImage(size_t)>& load_depth,
                             const CameraIntrinsics& K,
                             const OverlapConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const size_t n = T_world_camera.size();
  std::vector<double> values(n < 2 ? 0 : n - 1, std::numeric_limits<double>::quiet_NaN());

  // batches of frames [begin, end): frame begin - 1 is kept from the batch before
  DepthImage before;
  for (size_t begin = 0; begin < n; begin += kBatchFrames) {
    const size_t end = std::min(n, begin + kBatchFrames);
    std::vector<DepthImage> batch(end - begin);
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 1), [&](const auto& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) batch[i - begin] = load_depth(i);
    });
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, 1), [&](const auto& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) {
        if (i == 0) continue;
        const DepthImage& prev = i == begin ? before : batch[i - 1 - begin];
        values[i - 1] = CloudOverlap(
            batch[i - begin], T_world_camera[i], prev, T_world_camera[i - 1], K, config);
      }
    });
    before = std::move(batch.back());
  }
  return SummarizeOverlaps(values);
}

}  // namespace rgbdlab::eval
