// EkfFusion on frames of a robot that drives an arc: the frames' wheel odometry, a visual pose in
// the front end's map (the first camera) and the accelerometer reach the filter in its map (the
// first body frame), and a measurement that is missing or switched off is not applied.

#include "slam/fusion/ekf_fusion.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace rgbdlab::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// the optical frame (z forward, x right, y down) 0.3 m up on a body (x forward, z up), tilted
// down by 10 degrees
Pose BodyCamera() {
  Pose T = Pose::Identity();
  Eigen::Matrix3d optical;
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.linear() =
      Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix() * optical;
  T.translation() = Eigen::Vector3d(0.1, 0.0, 0.3);
  return T;
}

// the body on an arc of 0.3 m/s and 10 deg/s, starting at (2, 1) heading 30 degrees: the
// coordinated turn the filter's model drives exactly
Pose TrueBody(double t_s) {
  const double v = 0.3, omega = 10.0 * kDeg, yaw0 = 30.0 * kDeg;
  const double yaw = yaw0 + omega * t_s;
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.0 + v / omega * (std::sin(yaw) - std::sin(yaw0)),
                                    1.0 - v / omega * (std::cos(yaw) - std::cos(yaw0)),
                                    0.0);
  return T;
}

SensorFrame Frame(int k, bool with_odometry) {
  SensorFrame frame;
  frame.index = static_cast<std::uint64_t>(k);
  frame.stamp_ns = static_cast<TimestampNs>(k) * 50'000'000;  // 20 Hz
  frame.T_body_camera = BodyCamera();
  // the odometry frame is anywhere: only its increments count
  Pose T_odom_world = Pose::Identity();
  T_odom_world.translation() = Eigen::Vector3d(-5.0, 3.0, 0.0);
  T_odom_world.linear() = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (with_odometry) frame.T_odom_body = T_odom_world * TrueBody(NsToSeconds(frame.stamp_ns));
  // a level body reads +1 g up
  frame.accel_camera_mps2 = BodyCamera().linear().transpose() * Eigen::Vector3d(0.0, 0.0, 9.80665);
  return frame;
}

// the truth of frame k: the camera in the fusion map (the first body frame)
Pose TrueCameraInFusionMap(int k) {
  return TrueBody(0.0).inverse() * TrueBody(0.05 * k) * BodyCamera();
}

// the truth of frame k as the front end reports it: the camera in the first camera's frame
Pose TrueCameraInVoMap(int k) {
  return (TrueBody(0.0) * BodyCamera()).inverse() * TrueBody(0.05 * k) * BodyCamera();
}

double PositionError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

TEST(EkfFusion, WheelOdometryAloneTracksTheArcInTheFirstBodyFrame) {
  FusionConfig config;
  config.enabled = true;
  config.visual = false;
  EkfFusion fusion(config);
  double worst_m = 0.0;
  double last_m = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Pose T = fusion.Process(Frame(k, true), TrueCameraInVoMap(k));
    worst_m = std::max(worst_m, PositionError(T, TrueCameraInFusionMap(k)));
    last_m = PositionError(T, TrueCameraInFusionMap(k));
  }
  std::printf(
      "[ measured ] odometry alone: worst %.1f mm, last %.1f mm\n", 1e3 * worst_m, 1e3 * last_m);
  // the filter starts at rest while the robot already drives: a transient of about a centimetre
  // that the odometry's exact increments leave in place (dead reckoning keeps an offset)
  EXPECT_LT(worst_m, 0.02);
  ASSERT_EQ(fusion.records().size(), 100u);
  const FusionRecord& last = fusion.records().back();
  EXPECT_NEAR(last.state[kEkfV], 0.3, 1e-3);
  EXPECT_NEAR(last.state[kEkfOmega], 10.0 * kDeg, 1e-3);
  EXPECT_TRUE(last.step.odometry.applied);
  EXPECT_FALSE(last.step.visual.applied);  // switched off
  EXPECT_TRUE(last.step.accelerometer.applied);
  EXPECT_NEAR(last.state[kEkfRoll], 0.0, 1e-6);  // the accelerometer reads the body level
  EXPECT_NEAR(last.state[kEkfPitch], 0.0, 1e-6);
}

TEST(EkfFusion, TheVisualPoseIsMovedFromTheFirstCameraToTheFirstBody) {
  FusionConfig config;
  config.enabled = true;
  config.wheel_odometry = false;
  EkfFusion fusion(config);
  double worst_m = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Pose T = fusion.Process(Frame(k, false), TrueCameraInVoMap(k));
    if (k > 20) worst_m = std::max(worst_m, PositionError(T, TrueCameraInFusionMap(k)));
  }
  EXPECT_LT(worst_m, 0.005);
  EXPECT_TRUE(fusion.records().back().step.visual.applied);
  EXPECT_FALSE(fusion.records().back().step.odometry.applied);
  EXPECT_GE(fusion.records().back().step.visual.nis, 0.0);
}

TEST(EkfFusion, AMissingVisualPoseIsNotApplied) {
  FusionConfig config;
  config.enabled = true;
  EkfFusion fusion(config);
  fusion.Process(Frame(0, true), TrueCameraInVoMap(0));
  fusion.Process(Frame(1, true), TrueCameraInVoMap(1));
  EXPECT_TRUE(fusion.records().back().step.visual.applied);
  fusion.Process(Frame(2, true), std::nullopt);
  const EkfStepSummary& step = fusion.records().back().step;
  EXPECT_FALSE(step.visual.applied);
  EXPECT_EQ(step.visual.nis, -1.0);
  EXPECT_TRUE(step.odometry.applied);
  // the first frame starts the filter, with nothing applied
  EXPECT_FALSE(fusion.records().front().step.odometry.applied);
  EXPECT_EQ(fusion.records().front().state, EkfState::Zero());
}

TEST(EkfFusion, WhatTheFrontEndReportsWhileLostDoesNotEnter) {
  // the front end loses track for frames 40..59 and meanwhile slides 1 m along its map's z axis,
  // which stays in every pose it reports afterwards; the wheels carry the filter across
  FusionConfig config;
  config.enabled = true;
  EkfFusion fusion(config);
  Pose slide = Pose::Identity();
  slide.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  double worst_m = 0.0;
  for (int k = 0; k < 100; ++k) {
    const bool lost = k >= 40 && k < 60;
    const Pose reported = k >= 40 ? slide * TrueCameraInVoMap(k) : TrueCameraInVoMap(k);
    const Pose T = fusion.Process(Frame(k, true), lost ? std::nullopt : std::optional(reported));
    worst_m = std::max(worst_m, PositionError(T, TrueCameraInFusionMap(k)));
    const EkfStepSummary& step = fusion.records().back().step;
    // applied from frame 1 on (frame 0 starts the chain), not while lost, not at frame 60 where
    // the chain starts again
    EXPECT_EQ(step.visual.applied, k >= 1 && !lost && k != 60) << k;
  }
  EXPECT_LT(worst_m, 0.02);
}

TEST(FusionConfig, DefaultsAreValidAndTheFilterIsChecked) {
  EXPECT_EQ(FusionConfig{}.Validate(), std::nullopt);
  FusionConfig bad;
  bad.ekf.visual_position_sigma_m = 0.0;
  ASSERT_TRUE(bad.Validate().has_value());
  EXPECT_NE(bad.Validate()->find("FusionConfig::ekf"), std::string::npos);
  EXPECT_THROW(EkfFusion{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::slam
