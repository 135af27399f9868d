#include "slam/dynamic/geometric_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rgbdlab::slam {
namespace {

// seeds kept only where every pixel within r (chessboard) is a seed: a row pass, then a column
// pass of running minima
std::vector<std::uint8_t> Erode(const std::vector<std::uint8_t>& in, int w, int h, int r) {
  if (r == 0) return in;
  std::vector<std::uint8_t> rows(in.size()), out(in.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      std::uint8_t all = 1;
      for (int k = std::max(0, u - r); k <= std::min(w - 1, u + r) && all; ++k) {
        all = in[static_cast<size_t>(v) * w + k];
      }
      rows[static_cast<size_t>(v) * w + u] = all;
    }
  }
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      std::uint8_t all = 1;
      for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r) && all; ++k) {
        all = rows[static_cast<size_t>(k) * w + u];
      }
      out[static_cast<size_t>(v) * w + u] = all;
    }
  }
  return out;
}

}  // namespace

std::optional<std::string> GeometricConfig::Validate() const {
  if (reference_frames_back < 1) return "GeometricConfig::reference_frames_back must be >= 1";
  if (auto e = noise.Validate()) return "GeometricConfig::noise: " + *e;
  if (!(seed_sigmas > 0.0)) return "GeometricConfig::seed_sigmas must be > 0";
  if (!(seed_margin_m >= 0.0)) return "GeometricConfig::seed_margin_m must be >= 0";
  if (!(seed_margin_per_m >= 0.0)) return "GeometricConfig::seed_margin_per_m must be >= 0";
  if (erode_px < 0) return "GeometricConfig::erode_px must be >= 0";
  if (!(grow_step_m > 0.0)) return "GeometricConfig::grow_step_m must be > 0";
  if (!(grow_sigmas >= 0.0)) return "GeometricConfig::grow_sigmas must be >= 0";
  if (min_region_px < 1) return "GeometricConfig::min_region_px must be >= 1";
  return std::nullopt;
}

GeometricDetector::GeometricDetector(const GeometricConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
}

void GeometricDetector::Observe(const SensorFrame& frame,
                                const std::vector<std::uint8_t>& dynamic_mask,
                                const Pose& T_map_camera) {
  Reference reference;
  reference.intrinsics = frame.intrinsics;
  reference.depth_m = frame.depth.depth_m;
  reference.dynamic = dynamic_mask;
  reference.dynamic.resize(reference.depth_m.size(), 0);
  reference.T_map_camera = T_map_camera;
  references_.push_back(std::move(reference));
  while (references_.size() > static_cast<size_t>(config_.reference_frames_back)) {
    references_.pop_front();
  }
}

void GeometricDetector::WarpReference(const Reference& reference,
                                      const CameraIntrinsics& K,
                                      const Pose& T_camera_reference) {
  const size_t n = static_cast<size_t>(K.width) * K.height;
  warped_depth_m_.assign(n, 0.0f);
  warped_dynamic_.assign(n, 0);
  const CameraIntrinsics& R = reference.intrinsics;
  const Eigen::Matrix3d rotation = T_camera_reference.linear();
  const Eigen::Vector3d translation = T_camera_reference.translation();
  for (int v = 0; v < R.height; ++v) {
    for (int u = 0; u < R.width; ++u) {
      const size_t i = static_cast<size_t>(v) * R.width + u;
      const double z = reference.depth_m[i];
      if (!(z > 0.0)) continue;
      const Eigen::Vector3d p_ref((u - R.cx) * z / R.fx, (v - R.cy) * z / R.fy, z);
      const Eigen::Vector3d p = rotation * p_ref + translation;
      if (!(p.z() > 0.0)) continue;
      // splat into the 2x2 pixels around the projection, nearest surface wins
      const double x = K.fx * p.x() / p.z() + K.cx - 0.5, y = K.fy * p.y() / p.z() + K.cy - 0.5;
      const int u0 = static_cast<int>(std::floor(x)), v0 = static_cast<int>(std::floor(y));
      for (int dv = 0; dv <= 1; ++dv) {
        for (int du = 0; du <= 1; ++du) {
          const int uu = u0 + du, vv = v0 + dv;
          if (uu < 0 || vv < 0 || uu >= K.width || vv >= K.height) continue;
          const size_t j = static_cast<size_t>(vv) * K.width + uu;
          const float zc = static_cast<float>(p.z());
          if (warped_depth_m_[j] == 0.0f || zc < warped_depth_m_[j]) {
            warped_depth_m_[j] = zc;
            warped_dynamic_[j] = reference.dynamic[i];
          }
        }
      }
    }
  }
}

Detections GeometricDetector::Detect(const DetectorInput& input) {
  Detections out;
  if (!input.has_prediction || references_.empty()) return out;
  const SensorFrame& frame = *input.frame;
  const CameraIntrinsics& K = frame.intrinsics;
  const int w = K.width, h = K.height;
  const std::vector<float>& depth = frame.depth.depth_m;
  const Reference& reference = references_.front();
  WarpReference(reference, K, input.T_map_camera_predicted.inverse() * reference.T_map_camera);

  // seeds: nearer than the reference's surface beyond the noise of both returns and the margins
  const auto sigma = [&](size_t i) {
    const double s = config_.noise.DepthSigmaM(depth[i]);
    const double r = config_.noise.DepthSigmaM(warped_depth_m_[i]);
    return std::sqrt(s * s + r * r);
  };
  std::vector<std::uint8_t> seeds(depth.size(), 0);
  for (size_t i = 0; i < depth.size(); ++i) {
    if (!(depth[i] > 0.0f) || warped_depth_m_[i] == 0.0f) continue;
    const double nearer = warped_depth_m_[i] - depth[i];
    seeds[i] = nearer > config_.seed_sigmas * sigma(i) + config_.seed_margin_m +
                            config_.seed_margin_per_m * depth[i];
  }
  seeds = Erode(seeds, w, h, config_.erode_px);

  // regions: grown over depth-continuous pixels that the reference does not see as static
  const auto growable = [&](size_t i) {
    if (!(depth[i] > 0.0f)) return false;
    if (warped_depth_m_[i] == 0.0f || warped_dynamic_[i] != 0) return true;
    return warped_depth_m_[i] - depth[i] > config_.grow_sigmas * sigma(i);
  };
  out.region_mask.assign(depth.size(), 0);
  std::vector<int> label(depth.size(), -1);
  std::vector<size_t> stack, members;
  int next_label = 0;
  for (size_t s = 0; s < depth.size(); ++s) {
    if (!seeds[s] || label[s] >= 0) continue;
    members.clear();
    stack.assign(1, s);
    label[s] = next_label;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      const int nu[4] = {u - 1, u + 1, u, u}, nv[4] = {v, v, v - 1, v + 1};
      for (int k = 0; k < 4; ++k) {
        if (nu[k] < 0 || nv[k] < 0 || nu[k] >= w || nv[k] >= h) continue;
        const size_t j = static_cast<size_t>(nv[k]) * w + nu[k];
        if (label[j] >= 0 || std::abs(depth[j] - depth[i]) >= config_.grow_step_m) continue;
        if (!seeds[j] && !growable(j)) continue;
        label[j] = next_label;
        stack.push_back(j);
      }
    }
    ++next_label;
    if (static_cast<int>(members.size()) < config_.min_region_px) continue;
    // a region: its pixels and its bounding box, scored by its size
    int u0 = w, v0 = h, u1 = -1, v1 = -1;
    for (const size_t i : members) {
      out.region_mask[i] = 1;
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      u0 = std::min(u0, u), v0 = std::min(v0, v), u1 = std::max(u1, u), v1 = std::max(v1, v);
    }
    out.boxes.push_back({u0, v0, u1 - u0 + 1, v1 - v0 + 1, static_cast<double>(members.size())});
  }
  return out;
}

}  // namespace rgbdlab::slam
