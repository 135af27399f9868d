#include "sim/sensors/kinect_edge_effects.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

namespace rgbdlab::sim::kinect {
namespace {

constexpr int kStep = 320;            // first column of the far surface
constexpr float kNear = 1.0f / 1.5f;  // 1/Z left of the step [1/m]
constexpr float kFar = 1.0f / 3.0f;   // and from it on

KinectConfig EdgesOnly() {
  KinectConfig config = KinectConfig::Noiseless();
  config.edges.enabled = true;
  return config;
}

// a workspace whose 1/Z is a plate (kNear) left of column kStep and a wall (kFar) right of it
Workspace VerticalStep(const KinectConfig& config) {
  const int W = config.ir_intrinsics.width, H = config.ir_intrinsics.height;
  Workspace ws;
  ws.Resize(static_cast<size_t>(W) * H, static_cast<size_t>(W) * H);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) ws.inv[static_cast<size_t>(v) * W + u] = u < kStep ? kNear : kFar;
  }
  return ws;
}

TEST(JumpInverseDepth, IsOneDisparityPixelOverFocalTimesBaseline) {
  const KinectConfig config;
  EXPECT_FLOAT_EQ(JumpInverseDepth(config), static_cast<float>(1.0 / (594.21 * 0.075)));
}

TEST(RowWindowMinMax, IsTheMinAndMaxOverTheClampedWindow) {
  std::vector<float> row(37);
  for (size_t u = 0; u < row.size(); ++u) row[u] = static_cast<float>((u * 7919) % 23);
  const int width = static_cast<int>(row.size());
  for (const int r : {1, 2, 4, 7}) {
    std::vector<float> lo(width), hi(width), a(width + 2 * r), b(width + 2 * r);
    RowWindowMinMax(row.data(), width, r, lo.data(), hi.data(), a.data(), b.data());
    for (int u = 0; u < width; ++u) {
      const auto first = row.begin() + std::max(0, u - r);
      const auto last = row.begin() + std::min(width, u + r + 1);
      ASSERT_EQ(lo[u], *std::min_element(first, last)) << "r " << r << ", u " << u;
      ASSERT_EQ(hi[u], *std::max_element(first, last)) << "r " << r << ", u " << u;
    }
  }
}

TEST(FindEdges, FlagsThePixelsWhoseWindowStraddlesTheStep) {
  const KinectConfig config = EdgesOnly();
  Workspace ws = VerticalStep(config);
  // a hole: no return is a discontinuity too
  ws.inv[100 * 640 + 100] = 0.0f;
  tbb::task_arena arena(2);
  FindEdges(config, arena, &ws);
  const int r = config.edges.window_px / 2;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const bool straddles = u - r < kStep && u + r >= kStep;
      const bool near_hole =
          std::abs(u - 100) <= r && std::abs(v - 100) <= r && !(u == 100 && v == 100);
      ASSERT_EQ(ws.near_edge[static_cast<size_t>(v) * 640 + u], straddles || near_hole ? 1 : 0)
          << u << ", " << v;
    }
  }
}

TEST(ApplyEdgeEffects, HolesBelowMinSupportAndWindowMeansBelowMixedSupport) {
  // window 9: the pixel next to the step has 5/9 of its window on its surface (< min_support 0.6:
  // a hole), the next one 6/9 (< mixed_support 0.7: mixed, here always), the others 7/9 or more
  KinectConfig config = EdgesOnly();
  config.edges.mixed_probability = 1.0;
  Workspace ws = VerticalStep(config);
  tbb::task_arena arena(2);
  FindEdges(config, arena, &ws);
  ApplyEdgeEffects(config, 5, arena, &ws);
  const float mixed_near = (6 * kNear + 3 * kFar) / 9;
  const float mixed_far = (3 * kNear + 6 * kFar) / 9;
  for (int v = 0; v < 480; ++v) {
    const float* row = &ws.inv_edges[static_cast<size_t>(v) * 640];
    ASSERT_EQ(row[kStep - 1], 0.0f) << v;
    ASSERT_EQ(row[kStep], 0.0f) << v;
    ASSERT_NEAR(row[kStep - 2], mixed_near, 1e-6f) << v;
    ASSERT_NEAR(row[kStep + 1], mixed_far, 1e-6f) << v;
    for (int u = 0; u < 640; ++u) {
      if (u >= kStep - 2 && u <= kStep + 1) continue;
      ASSERT_EQ(row[u], u < kStep ? kNear : kFar) << u << ", " << v;
    }
  }
  // with probability 0 the holes stay and nothing mixes
  config.edges.mixed_probability = 0.0;
  ApplyEdgeEffects(config, 5, arena, &ws);
  EXPECT_EQ(ws.inv_edges[240 * 640 + kStep - 1], 0.0f);
  EXPECT_EQ(ws.inv_edges[240 * 640 + kStep - 2], kNear);
  EXPECT_EQ(ws.inv_edges[240 * 640 + kStep + 1], kFar);
}

TEST(ApplyEdgeEffects, MixesAboutMixedProbabilityOfTheCandidates) {
  KinectConfig config = EdgesOnly();
  config.edges.mixed_probability = 0.3;
  Workspace ws = VerticalStep(config);
  tbb::task_arena arena(2);
  FindEdges(config, arena, &ws);
  ApplyEdgeEffects(config, 11, arena, &ws);
  int mixed = 0;
  for (int v = 0; v < 480; ++v) {
    mixed += ws.inv_edges[static_cast<size_t>(v) * 640 + kStep - 2] != kNear;
    mixed += ws.inv_edges[static_cast<size_t>(v) * 640 + kStep + 1] != kFar;
  }
  // 960 candidates: binomial sd about 14
  EXPECT_NEAR(mixed, 0.3 * 960, 60);
}

}  // namespace
}  // namespace rgbdlab::sim::kinect
