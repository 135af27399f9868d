#pragma once

// Synthetic structured clouds for registration tests and benchmarks. Emulator frames from the
// simulator will replace these; every test takes its cloud from one of the functions below.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/random.hpp"
#include "core/types.hpp"
#include "slam/filters/voxel_grid.hpp"

namespace rgbdlab::slam::testing {

/// A rectangle origin + s * u + t * v, s and t in [0, 1].
struct Patch {
  Eigen::Vector3d origin;
  Eigen::Vector3d u;
  Eigen::Vector3d v;
};

/// The five visible faces (no bottom) of an axis-aligned box standing on z = z0.
inline void AddBox(std::vector<Patch>* patches,
                   const Eigen::Vector3d& corner,
                   const Eigen::Vector3d& size) {
  const Eigen::Vector3d x(size.x(), 0, 0);
  const Eigen::Vector3d y(0, size.y(), 0);
  const Eigen::Vector3d z(0, 0, size.z());
  patches->push_back({corner + z, x, y});  // top
  patches->push_back({corner, x, z});      // front
  patches->push_back({corner + y, x, z});  // back
  patches->push_back({corner, y, z});      // left
  patches->push_back({corner + x, y, z});  // right
}

/// Uniform random samples on the patches (density_per_m2 per square metre), Gaussian noise of
/// noise_m per axis, then a voxel grid of leaf_m (0: none).
inline PointCloud SamplePatches(const std::vector<Patch>& patches,
                                double density_per_m2,
                                double noise_m,
                                double leaf_m,
                                std::uint64_t seed) {
  Rng rng(seed);
  PointCloud cloud;
  for (const Patch& p : patches) {
    const double area = p.u.cross(p.v).norm();
    const auto n = static_cast<int>(std::lround(area * density_per_m2));
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d noise(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
      cloud.push_back(p.origin + rng.Uniform() * p.u + rng.Uniform() * p.v + noise_m * noise);
    }
  }
  if (leaf_m > 0.0) cloud = VoxelDownsample(cloud, VoxelGridConfig{.leaf_size_m = leaf_m});
  return cloud;
}

/// A room corner (floor and two walls, 2.5 m x 2.5 m x 2 m) with three boxes, z up.
inline std::vector<Patch> RoomCornerPatches() {
  std::vector<Patch> patches = {
      {{0, 0, 0}, {2.5, 0, 0}, {0, 2.5, 0}},  // floor
      {{0, 0, 0}, {0, 2.5, 0}, {0, 0, 2.0}},  // wall x = 0
      {{0, 0, 0}, {2.5, 0, 0}, {0, 0, 2.0}},  // wall y = 0
  };
  AddBox(&patches, {0.9, 1.1, 0}, {0.5, 0.4, 0.6});
  AddBox(&patches, {1.8, 0.4, 0}, {0.3, 0.3, 1.0});
  AddBox(&patches, {0.5, 1.9, 0}, {0.4, 0.5, 0.3});
  return patches;
}

/// A short corridor (3 m long, 1.8 m wide, walls 1.8 m high, no ceiling) with a pillar, a door
/// recess and a box, so that no direction is degenerate; x along the corridor, z up.
inline std::vector<Patch> CorridorPatches() {
  std::vector<Patch> patches = {
      {{0, -0.9, 0}, {3.0, 0, 0}, {0, 1.8, 0}},    // floor
      {{0, -0.9, 0}, {1.2, 0, 0}, {0, 0, 1.8}},    // right wall, before the door
      {{2.0, -0.9, 0}, {1.0, 0, 0}, {0, 0, 1.8}},  // right wall, after the door
      {{1.2, -1.2, 0}, {0.8, 0, 0}, {0, 0, 1.8}},  // door recess, back
      {{1.2, -1.2, 0}, {0, 0.3, 0}, {0, 0, 1.8}},  // door recess, side
      {{2.0, -1.2, 0}, {0, 0.3, 0}, {0, 0, 1.8}},  // door recess, side
      {{0, 0.9, 0}, {3.0, 0, 0}, {0, 0, 1.8}},     // left wall
      {{3.0, -0.9, 0}, {0, 1.8, 0}, {0, 0, 1.8}},  // end wall
  };
  AddBox(&patches, {0.8, 0.6, 0}, {0.3, 0.3, 1.8});   // pillar at the left wall
  AddBox(&patches, {2.2, -0.5, 0}, {0.5, 0.4, 0.5});  // box on the floor
  return patches;
}

/// The room corner sampled densely (1 cm apart on average) and voxelised at leaf_m.
inline PointCloud RoomCornerCloud(std::uint64_t seed,
                                  double leaf_m = 0.02,
                                  double noise_m = 0.001) {
  return SamplePatches(RoomCornerPatches(), 1.0e4, noise_m, leaf_m, seed);
}

/// Points inside the frustum of a camera at `eye` looking along +x (z up), with the Kinect v1's
/// field of view (57 x 43 degrees) and 4 m range.
inline PointCloud InKinectView(const PointCloud& cloud, const Eigen::Vector3d& eye) {
  const double tan_h = std::tan(28.5 * std::numbers::pi / 180.0);
  const double tan_v = std::tan(21.5 * std::numbers::pi / 180.0);
  PointCloud out;
  for (const auto& p : cloud) {
    const Eigen::Vector3d d = p - eye;
    if (d.x() > 0.3 && d.x() < 4.0 && std::abs(d.y()) < tan_h * d.x() &&
        std::abs(d.z()) < tan_v * d.x()) {
      out.push_back(p);
    }
  }
  return out;
}

/// The corridor sampled densely, voxelised at leaf_m and cut to what a Kinect 0.4 m into the
/// corridor sees (about 30 000 points at 2 cm).
inline PointCloud CorridorCloud(std::uint64_t seed, double leaf_m = 0.02, double noise_m = 0.001) {
  return InKinectView(SamplePatches(CorridorPatches(), 1.0e4, noise_m, leaf_m, seed),
                      Eigen::Vector3d(0.4, 0.0, 0.9));
}

/// Renders the depth image of a box room (back wall z = 3.5, floor y = 0.8, side walls x = +-1.2 in
/// the world frame, which is camera 0's optical frame) seen by a Kinect-like pinhole camera.
inline SensorFrame RenderBoxRoomDepth(const Pose& T_world_camera) {
  const Eigen::Vector3d normals[4] = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {1, 0, 0}};
  const double offsets[4] = {3.5, 0.8, -1.2, 1.2};
  SensorFrame frame;
  const CameraIntrinsics& K = frame.intrinsics;
  frame.depth.width = K.width;
  frame.depth.height = K.height;
  frame.depth.depth_m.assign(static_cast<size_t>(K.width) * K.height, 0.0f);
  const Eigen::Vector3d o = T_world_camera.translation();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      // ray with unit camera z, so the ray parameter is the depth
      const Eigen::Vector3d d =
          T_world_camera.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      double best = 0.0;
      for (int p = 0; p < 4; ++p) {
        const double nd = normals[p].dot(d);
        if (std::abs(nd) < 1e-9) continue;
        const double t = (offsets[p] - normals[p].dot(o)) / nd;
        if (t > 0 && (best == 0.0 || t < best)) best = t;
      }
      frame.depth.depth_m[static_cast<size_t>(v) * K.width + u] = static_cast<float>(best);
    }
  }
  return frame;
}

/// Centroid of a cloud.
inline Eigen::Vector3d Centroid(const PointCloud& cloud) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : cloud) c += p;
  return c / static_cast<double>(cloud.size());
}

/// Every point moved by T.
inline PointCloud Transformed(const PointCloud& cloud, const Pose& T) {
  PointCloud out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) out.push_back(T * p);
  return out;
}

/// Rotation of angle_deg about `axis` through `center`, then a translation.
inline Pose MakeOffset(const Eigen::Vector3d& translation_m,
                       const Eigen::Vector3d& axis,
                       double angle_deg,
                       const Eigen::Vector3d& center) {
  const Eigen::AngleAxisd R(angle_deg * std::numbers::pi / 180.0, axis.normalized());
  return Eigen::Translation3d(center + translation_m) * R * Eigen::Translation3d(-center);
}

/// Translation error |t_a - t_b| [m].
inline double TranslationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

/// Rotation angle of a^-1 b [deg].
inline double RotationErrorDeg(const Pose& a, const Pose& b) {
  const Eigen::AngleAxisd d((a.linear().transpose() * b.linear()).eval());
  return std::abs(d.angle()) * 180.0 / std::numbers::pi;
}

/// Pose comparison with tolerances in metres and degrees.
inline ::testing::AssertionResult PoseNear(const Pose& actual,
                                           const Pose& expected,
                                           double trans_tol_m,
                                           double rot_tol_deg) {
  const double dt = TranslationError(actual, expected);
  const double dr = RotationErrorDeg(actual, expected);
  if (dt <= trans_tol_m && dr <= rot_tol_deg) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "translation error " << dt * 1e3 << " mm (tolerance " << trans_tol_m * 1e3
         << "), rotation error " << dr << " deg (tolerance " << rot_tol_deg << ")";
}

}  // namespace rgbdlab::slam::testing
