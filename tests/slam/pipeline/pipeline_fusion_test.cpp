// The EKF as a prior: under 3DLM its prediction is where ICP starts (and where a cloud that ICP
// cannot place stays), and beside the back end its camera motion between keyframes is a graph
// edge; frames of a flat wall, wheel odometry with a scale error, an accelerometer that reads a
// pitched body.

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "slam/fusion/ekf_fusion.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPitchDeg = 3.0;       // the body's pitch that the accelerometer reads
constexpr double kOdometryScale = 1.1;  // the wheels' scale error
constexpr int kFrames = 12;

// the optical frame (z forward, x right, y down) on the body (x forward, y left, z up)
Pose BodyCamera() {
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

// frame i at 2 Hz: a 64 x 48 depth image of a wall 2 m ahead, the wheel odometry of a drive at
// 0.1 m/s turning 4 degrees/s (too far by kOdometryScale) and the accelerometer of a body pitched
// by kPitchDeg
SensorFrame WallFrame(int i) {
  SensorFrame frame;
  frame.index = static_cast<std::uint64_t>(i);
  frame.stamp_ns = static_cast<TimestampNs>(i) * 500'000'000;
  frame.intrinsics = {.width = 64, .height = 48, .fx = 50.0, .fy = 50.0, .cx = 31.5, .cy = 23.5};
  frame.depth = {64, 48, std::vector<float>(64 * 48, 2.0f)};
  frame.T_body_camera = BodyCamera();
  const double t_s = 0.5 * i;
  const double yaw = 4.0 * kDeg * t_s;
  Pose T_odom_body = Pose::Identity();
  T_odom_body.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // the chord of the arc of radius v / omega, scaled
  const double r = 0.1 / (4.0 * kDeg);
  T_odom_body.translation() =
      kOdometryScale * Eigen::Vector3d(r * std::sin(yaw), r * (1.0 - std::cos(yaw)), 0.0);
  frame.T_odom_body = T_odom_body;
  const double p = kPitchDeg * kDeg;
  const Eigen::Vector3d accel_body(-9.80665 * std::sin(p), 0.0, 9.80665 * std::cos(p));
  frame.accel_camera_mps2 = BodyCamera().linear().transpose() * accel_body;
  return frame;
}

PipelineConfig Ekf3dlm() {
  PipelineConfig config;
  config.type = "3dlm";
  config.mapper_3dlm.filters.mls_enabled = false;
  config.mapper_3dlm.decision.max_fitness = 1e-12;  // no registration is good enough
  config.fusion.enabled = true;
  config.fusion.accelerometer = true;
  return config;
}

Estimate RunOnWall(const PipelineConfig& config) {
  Pipeline pipeline(config);
  for (int i = 0; i < kFrames; ++i) pipeline.Process(WallFrame(i));
  return pipeline.Finish();
}

double PitchDeg(const Pose& T_map_camera) {
  const Pose T_map_body = T_map_camera * BodyCamera().inverse();
  return std::asin(-T_map_body.linear()(2, 0)) / kDeg;
}

TEST(Pipeline, Under3dlmTheCloudsThatIcpCannotPlaceStayAtTheEkfPrediction) {
  // 3DLM alone: the clouds stay at the wheel odometry (upright, the scale error in full)
  PipelineConfig plain = Ekf3dlm();
  plain.fusion.enabled = false;
  const Estimate odometry = RunOnWall(plain);
  // with the EKF: at the filter's prediction, which a filter beside the run reproduces
  const Estimate fused = RunOnWall(Ekf3dlm());
  ASSERT_EQ(fused.trajectory.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(fused.fusion.size(), static_cast<size_t>(kFrames));
  EkfFusion filter(Ekf3dlm().fusion);
  const Pose T_odom_body0 = *WallFrame(0).T_odom_body;
  for (int i = 0; i < kFrames; ++i) {
    const SensorFrame frame = WallFrame(i);
    const Pose predicted = T_odom_body0 * filter.Predict(frame) * BodyCamera();
    filter.Update(frame, std::nullopt);
    EXPECT_TRUE(fused.trajectory.T_parent_body[i].isApprox(predicted, 1e-12)) << "frame " << i;
    EXPECT_TRUE(
        odometry.trajectory.T_parent_body[i].isApprox(*frame.T_odom_body * BodyCamera(), 1e-12));
  }
  // the accelerometer's pitch has entered the prior, which the planar odometry does not have (on
  // its way there: 1 degree per reading against a start at 0 +- 0.1 degrees)
  EXPECT_NEAR(PitchDeg(odometry.trajectory.T_parent_body.back()), 0.0, 1e-9);
  EXPECT_GT(PitchDeg(fused.trajectory.T_parent_body.back()), 0.5 * kPitchDeg);
  EXPECT_LT(PitchDeg(fused.trajectory.T_parent_body.back()), kPitchDeg);
  // the filter follows the wheels it is given: the positions agree within the filter's lag
  const double gap_m = (fused.trajectory.T_parent_body.back().translation() -
                        odometry.trajectory.T_parent_body.back().translation())
                           .norm();
  EXPECT_LT(gap_m, 0.02);
  // and the same frames give the same bytes
  const Estimate again = RunOnWall(Ekf3dlm());
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(std::memcmp(again.trajectory.T_parent_body[i].data(),
                          fused.trajectory.T_parent_body[i].data(),
                          sizeof(double) * 16),
              0);
    EXPECT_EQ(again.fusion[i].covariance, fused.fusion[i].covariance);
  }
}

TEST(Pipeline, TheEkfBesideTheBackEndRunsAndRecordsEveryFrame) {
  PipelineConfig config;
  config.backend.enabled = true;
  config.fusion.enabled = true;
  config.fusion.visual = false;
  config.fusion.accelerometer = true;
  const Estimate estimate = RunOnWall(config);
  EXPECT_TRUE(estimate.has_backend);
  EXPECT_EQ(estimate.fusion.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(estimate.trajectory.size(), static_cast<size_t>(kFrames));
  // 3DLM with the back end and the EKF: the same
  PipelineConfig under_3dlm = Ekf3dlm();
  under_3dlm.backend.enabled = true;
  under_3dlm.fusion.visual = false;
  const Estimate estimate_3dlm = RunOnWall(under_3dlm);
  EXPECT_TRUE(estimate_3dlm.has_backend);
  EXPECT_EQ(estimate_3dlm.fusion.size(), static_cast<size_t>(kFrames));
}

}  // namespace
}  // namespace rgbdlab::slam
