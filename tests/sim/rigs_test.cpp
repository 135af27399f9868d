#include "sim/rigs.hpp"

#include <numbers>

#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

TEST(OpticalFromBody, LooksAlongBodyXWithImageYDown) {
  const Pose T = OpticalFromBody();
  // the optical z axis (viewing direction) is the body's x axis; image y points down (-z body)
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
}

TEST(Turntable, SweepsTheConfiguredAngleAtTheConfiguredRate) {
  TurntableConfig c;  // 90 deg at 45 deg/s, paper 000 experiment II
  const double duration = TurntableDurationS(c);
  EXPECT_NEAR(duration, 2 * c.hold_s + c.ramp_s + 2.0, 1e-12);
  EXPECT_NEAR(TurntableYawRad(c, 0.0), c.start_yaw_deg * kDegToRad, 1e-12);
  EXPECT_NEAR(TurntableYawRad(c, duration), (c.start_yaw_deg + 90.0) * kDegToRad, 1e-12);
  // during the cruise the rate is exactly rate_dps
  const double t = c.hold_s + c.ramp_s + 0.5;
  const double rate = (TurntableYawRad(c, t + 0.01) - TurntableYawRad(c, t)) / 0.01 / kDegToRad;
  EXPECT_NEAR(rate, 45.0, 1e-9);
  // the motion is continuous through the ramps
  for (double s = 0; s < duration; s += 0.001) {
    EXPECT_LT(std::abs(TurntableYawRad(c, s + 0.001) - TurntableYawRad(c, s)),
              45.0 * kDegToRad * 0.001 + 1e-12);
  }
}

TEST(RigConfig, RejectsInvalid) {
  RigConfig c;
  EXPECT_TRUE(c.Validate().has_value());  // a static rig needs poses
  c.poses.push_back(Pose::Identity());
  EXPECT_FALSE(c.Validate().has_value());
  c.type = "crane";
  EXPECT_NE(c.Validate()->find("type"), std::string::npos);
  c.type = "turntable";
  c.turntable.rate_dps = 0;
  EXPECT_NE(c.Validate()->find("rate_dps"), std::string::npos);
  c.type = "trajectory";
  EXPECT_TRUE(c.Validate().has_value());  // neither file nor waypoints
}

TEST(RigConfig, YamlRoundTrip) {
  RigConfig c;
  c.type = "turntable";
  c.turntable.rate_dps = 15;
  c.poses = {Pose(Eigen::Translation3d(1, 2, 3))};
  RigConfig back;
  ReadConfig(ParseYaml(SaveYaml(c), "rig"), "rig", &back);
  EXPECT_EQ(back.type, "turntable");
  EXPECT_EQ(back.turntable.rate_dps, 15);
  EXPECT_TRUE(back.T_body_kinect.isApprox(c.T_body_kinect, 1e-15));
  EXPECT_EQ(SaveYaml(back), SaveYaml(c));
}

TEST(InterpolatePose, IsLinearAndSlerpsBetweenStamps) {
  Trajectory t;
  t.Append(0, Pose::Identity());
  t.Append(1'000'000'000,
           Eigen::Translation3d(2, 0, 0) * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  const Pose mid = InterpolatePose(t, 250'000'000);
  EXPECT_NEAR(mid.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(mid.linear()).angle(), 0.25, 1e-12);
  EXPECT_TRUE(InterpolatePose(t, -5).isApprox(t.T_parent_body.front()));
  EXPECT_TRUE(InterpolatePose(t, 2'000'000'000).isApprox(t.T_parent_body.back()));
}

}  // namespace
}  // namespace rgbdlab::sim
