#include "sim/sensors/kinect_projector_shadow.hpp"

#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace rgbdlab::sim::kinect {
namespace {

constexpr int kWidth = 640;

// a row of depth `z_left` left of column `step` and `z_right` from it on, and its 1/Z
struct Row {
  std::vector<float> z, inv;
  Row(int step, double z_left, double z_right) : z(kWidth), inv(kWidth) {
    for (int u = 0; u < kWidth; ++u) {
      z[u] = static_cast<float>(u < step ? z_left : z_right);
      inv[u] = 1.0f / z[u];
    }
  }
  // pixels whose return the shadow cleared
  int Shadowed() const {
    int n = 0;
    for (const float x : inv) n += x == 0.0f;
    return n;
  }
};

TEST(ProjectorDisparityScale, IsFocalTimesBaseline) {
  const KinectConfig config;
  EXPECT_FLOAT_EQ(ProjectorDisparityScalePxM(config), 594.21f * 0.075f);
}

TEST(ShadowRowPair, ShadowLeftOfANearerSurfaceIsFocalTimesBaselineTimesInverseDepthStep) {
  // the projector sits at +x: a nearer surface right of a farther one hides a strip of the
  // farther one, f b (1/Z_near - 1/Z_far) px wide, ending at the step
  const float fb = ProjectorDisparityScalePxM(KinectConfig{});
  std::vector<float> scratch(4 * kWidth);
  for (const auto& [z_near, z_far] : {std::pair{1.0, 3.0}, std::pair{1.5, 3.0}, {2.0, 5.0}}) {
    Row a(300, z_far, z_near), b(420, z_far, z_near);
    ShadowRowPair(fb, a.z.data(), a.inv.data(), b.z.data(), b.inv.data(), kWidth, scratch.data());
    const double expected = fb * (1.0 / z_near - 1.0 / z_far);
    EXPECT_NEAR(a.Shadowed(), expected, 1.0) << z_near << " in front of " << z_far;
    EXPECT_NEAR(b.Shadowed(), expected, 1.0) << z_near << " in front of " << z_far;
    // the strip ends at the step, and the nearer surface keeps all its returns
    EXPECT_EQ(a.inv[299], 0.0f);
    EXPECT_GT(a.inv[300], 0.0f);
    EXPECT_EQ(b.inv[419], 0.0f);
    EXPECT_GT(b.inv[300], 0.0f);
  }
}

TEST(ShadowRowPair, NoShadowOnAPlaneRightOfANearerSurfaceOrBehindNothing) {
  const float fb = ProjectorDisparityScalePxM(KinectConfig{});
  std::vector<float> scratch(4 * kWidth);
  // nearer on the left: its shadow falls outside the ir camera's view of the farther surface
  Row a(300, 1.0, 3.0);
  // a flat wall with a gap of no return: a pixel without a hit occludes nothing
  Row b(0, 2.0, 2.0);
  for (int u = 400; u < 450; ++u) b.z[u] = b.inv[u] = 0.0f;
  ShadowRowPair(fb, a.z.data(), a.inv.data(), b.z.data(), b.inv.data(), kWidth, scratch.data());
  EXPECT_EQ(a.Shadowed(), 0);
  EXPECT_EQ(b.Shadowed(), 50);  // the gap only
}

TEST(ShadowRowPair, OneRowAsBothOfThePair) {
  // the last row of an image of odd height is scanned as both rows
  const float fb = ProjectorDisparityScalePxM(KinectConfig{});
  std::vector<float> scratch(4 * kWidth);
  Row a(300, 3.0, 1.0);
  ShadowRowPair(fb, a.z.data(), a.inv.data(), a.z.data(), a.inv.data(), kWidth, scratch.data());
  EXPECT_NEAR(a.Shadowed(), fb * (1.0 - 1.0 / 3.0), 1.0);
}

}  // namespace
}  // namespace rgbdlab::sim::kinect
