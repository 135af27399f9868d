#include "sim/sensors/kinect_ir_rays.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "sim/world/world_model.hpp"
#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::sim::kinect {
namespace {

using testing::SceneOf;
using testing::WallAt;

// step 1 of a capture from the origin (ir optical frame = world frame), into `ws`
void Cast(const scenes::Scene& scene, const KinectConfig& config, Workspace* ws) {
  const WorldModel world(scene);
  const WorldSnapshot snapshot = world.SceneAt(0);
  const size_t n = static_cast<size_t>(config.ir_intrinsics.width) * config.ir_intrinsics.height;
  ws->Resize(n, n);
  tbb::task_arena arena(2);
  CastIrRays(config, snapshot, Pose::Identity(), arena, ws);
}

TEST(CastIrRays, WallGivesDepthIncidenceIdAndInverseDepth) {
  const KinectConfig config;  // the device: shadow and incidence limit on
  Workspace ws;
  Cast(SceneOf({WallAt(2.0, 7)}), config, &ws);
  const CameraIntrinsics& K = config.ir_intrinsics;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      // the ray (x, y, 1) meets the plane z = 2 at depth 2, at cos theta = 1 / |(x, y, 1)|
      const double x = (u - K.cx) / K.fx, y = (v - K.cy) / K.fy;
      ASSERT_NEAR(ws.z_ir[i], 2.0, 1e-5) << u << ", " << v;
      ASSERT_NEAR(ws.cos_ir[i], 1.0 / std::sqrt(x * x + y * y + 1.0), 1e-6) << u << ", " << v;
      ASSERT_EQ(ws.ids_ir[i], 7);
      ASSERT_NEAR(ws.inv[i], 0.5, 1e-6) << u << ", " << v;  // a plane casts no shadow on itself
    }
  }
}

TEST(CastIrRays, NoReturnOutOfRangeButTheHitIsKept) {
  const KinectConfig config;
  for (const double z : {0.4, 8.5}) {  // nearer than min_depth_m, farther than max_depth_m
    Workspace ws;
    Cast(SceneOf({WallAt(z)}), config, &ws);
    const size_t centre = 242 * 640 + 339;
    EXPECT_NEAR(ws.z_ir[centre], z, 1e-5);
    EXPECT_EQ(ws.inv[centre], 0.0f) << z;
  }
}

TEST(CastIrRays, NoReturnBeyondTheMaximumIncidence) {
  // a plane through (0, 0, 2) whose normal is tilted by `tilt` about y: pixel column u sees it at
  // incidence tilt + atan((u - cx) / fx) (folded into [0, 90] deg), so the returns end where that
  // reaches max_incidence_deg
  const KinectConfig config;
  const double tilt = 75.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3f along(
      static_cast<float>(std::cos(tilt)), 0, static_cast<float>(std::sin(tilt)));
  const auto plane = testing::StaticObject(
      1,
      "tilted",
      testing::Quad(Eigen::Vector3f(0, -3, 2) - 4.0f * along, 8.0f * along, {0, 6, 0}));
  Workspace ws;
  Cast(SceneOf({plane}), config, &ws);
  const CameraIntrinsics& K = config.ir_intrinsics;
  const int v = 242;  // the row through the principal point: incidence depends on u only
  const double limit = config.max_incidence_deg * std::numbers::pi / 180.0;
  for (int u = 0; u < K.width; ++u) {
    const size_t i = static_cast<size_t>(v) * K.width + u;
    if (ws.z_ir[i] == 0.0f) continue;
    const double incidence = std::acos(std::abs(std::cos(tilt + std::atan((u - K.cx) / K.fx))));
    if (std::abs(incidence - limit) < 0.002) continue;  // float rounding at the limit
    EXPECT_EQ(ws.inv[i] > 0.0f, incidence < limit) << "u " << u << ", incidence " << incidence;
  }
}

}  // namespace
}  // namespace rgbdlab::sim::kinect
