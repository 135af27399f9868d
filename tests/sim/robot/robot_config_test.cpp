#include "sim/robot/robot_config.hpp"

#include <string>

#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::sim {
namespace {

RobotConfig Parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  YAML::Node root = ParseYaml(text, "inline.yaml");
  for (const auto& o : overrides) ApplyOverride(&root, o);
  RobotConfig config;
  ReadConfig(root, "inline.yaml", &config);
  return config;
}

TEST(RobotConfig, DefaultsAreValid) {
  EXPECT_EQ(RobotConfig().Validate(), std::nullopt);
  RobotConfig omni;
  omni.type = "omni";
  EXPECT_EQ(omni.Validate(), std::nullopt);
}

TEST(RobotConfig, DefaultsComeFromTheDatasheet) {
  const RobotConfig c;
  EXPECT_EQ(c.max_linear_mps, 1.4);
  EXPECT_EQ(c.max_angular_dps, 300.0);
  EXPECT_EQ(c.p3dx.wheel_radius_m, 0.0975);
  EXPECT_EQ(c.p3dx.wheel_width_m, 0.048);
  EXPECT_EQ(c.physics_hz, 240);
  EXPECT_EQ(c.localizer.period_s, 1.5);
  EXPECT_NEAR(c.p3dx.chassis_mass_kg + 2 * c.p3dx.wheel_mass_kg + 0.2, 9.0, 1e-12);
  // the omni robot's Kinect is 33 cm above the floor, level (paper 000)
  EXPECT_EQ(c.omni.T_body_kinect.translation().z(), 0.33);
  EXPECT_TRUE(c.omni.T_body_kinect.linear().isApprox(LevelKinectRotation()));
}

TEST(RobotConfig, RejectsInvalid) {
  const auto expect_error = [](auto mutate, const std::string& field) {
    RobotConfig c;
    mutate(c);
    const auto error = c.Validate();
    ASSERT_TRUE(error.has_value()) << field;
    EXPECT_NE(error->find(field), std::string::npos) << *error;
  };
  expect_error([](RobotConfig& c) { c.type = "tank"; }, "type");
  expect_error([](RobotConfig& c) { c.max_linear_mps = 0.0; }, "max_linear_mps");
  expect_error([](RobotConfig& c) { c.max_linear_mps = 2.0; }, "max_linear_mps");
  expect_error([](RobotConfig& c) { c.max_angular_dps = 301.0; }, "max_angular_dps");
  expect_error([](RobotConfig& c) { c.max_linear_accel_mps2 = 0.0; }, "max_linear_accel_mps2");
  expect_error([](RobotConfig& c) { c.max_angular_accel_dps2 = -1.0; }, "max_angular_accel_dps2");
  expect_error([](RobotConfig& c) { c.physics_hz = 1; }, "physics_hz");
  expect_error([](RobotConfig& c) { c.kinect_tilt_deg = 100.0; }, "kinect_tilt_deg");
  expect_error([](RobotConfig& c) { c.path.resize(1); }, "path");
  expect_error([](RobotConfig& c) { c.path[1].turn = "zigzag"; }, "path[1].turn");
  expect_error([](RobotConfig& c) { c.path[1].arc_radius_m = 0.0; }, "path[1].arc_radius_m");
  expect_error(
      [](RobotConfig& c) {
        c.path[1].turn = "arc";
        c.path[1].use_yaw = true;
      },
      "path[1].use_yaw");
  expect_error([](RobotConfig& c) { c.path[1].x_m = 0.0; }, "path[1]");
  expect_error([](RobotConfig& c) { c.follower.feedback = "gps"; }, "feedback");
  expect_error([](RobotConfig& c) { c.follower.goal_tolerance_m = 0.0; }, "goal_tolerance_m");
  expect_error([](RobotConfig& c) { c.p3dx.wheel_radius_m = 0.0; }, "wheel_radius_m");
  expect_error([](RobotConfig& c) { c.p3dx.wheel_friction = -1.0; }, "wheel_friction");
  expect_error([](RobotConfig& c) { c.p3dx.ticks_per_rev = 0; }, "ticks_per_rev");
  expect_error([](RobotConfig& c) { c.p3dx.caster_x_m = 0.1; }, "caster_x_m");
  expect_error([](RobotConfig& c) { c.omni.wheel_distance_m = 0.0; }, "wheel_distance_m");
  expect_error([](RobotConfig& c) { c.odometry.baseline_error = 0.7; }, "baseline_error");
  expect_error([](RobotConfig& c) { c.odometry.wheel_radius_error[2] = -0.6; },
               "wheel_radius_error[2]");
  expect_error([](RobotConfig& c) { c.odometry.wheel_noise_m_per_sqrt_m = -1.0; },
               "wheel_noise_m_per_sqrt_m");
  expect_error([](RobotConfig& c) { c.localizer.period_s = 0.0; }, "period_s");
  expect_error([](RobotConfig& c) { c.localizer.sigma_xy_m = -0.1; }, "sigma_xy_m");
  expect_error([](RobotConfig& c) { c.localizer.bound_sigma = 0.0; }, "bound_sigma");
}

TEST(RobotConfig, YamlRoundTrip) {
  RobotConfig c;
  c.type = "omni";
  c.max_linear_mps = 0.2;
  c.kinect_tilt_deg = -6.0;
  c.path = {Waypoint{.x_m = 1.0, .y_m = 2.0},
            Waypoint{.x_m = 4.0, .y_m = 2.0, .turn = "arc", .arc_radius_m = 0.7},
            Waypoint{.x_m = 4.0, .y_m = 5.0, .use_yaw = true, .yaw_deg = 45.0}};
  c.odometry.wheel_radius_error = Eigen::Vector3d(0.01, -0.02, 0.0);
  c.localizer.enabled = false;
  const RobotConfig back = Parse(SaveYaml(c));
  EXPECT_EQ(SaveYaml(back), SaveYaml(c));
  EXPECT_EQ(back.path.size(), 3u);
  EXPECT_EQ(back.path[1].turn, "arc");
  EXPECT_EQ(back.odometry.wheel_radius_error[1], -0.02);
}

TEST(RobotConfig, ScenarioOverridesOfTable51) {
  // T1..T8 of 3DLM Table 5.1 are --set overrides of these keys
  const RobotConfig c =
      Parse("type: p3dx\n", {"max_linear_mps=0.2", "max_angular_dps=40", "kinect_tilt_deg=6"});
  EXPECT_EQ(c.max_linear_mps, 0.2);
  EXPECT_EQ(c.max_angular_dps, 40.0);
  EXPECT_THROW(Parse("max_linear_mpss: 0.2\n"), std::invalid_argument);
  EXPECT_THROW(Parse("path: [{x_m: 0}, {x_m: 1, turns: arc}]\n"), std::invalid_argument);
}

TEST(KinectMount, P3dxMountIsFig47WithTilt) {
  RobotConfig c;
  Eigen::Matrix3d R_fig47;
  R_fig47 << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // T_K^R of 3DLM Fig. 4.7
  EXPECT_TRUE(KinectMount(c).linear().isApprox(R_fig47, 1e-15));
  c.kinect_tilt_deg = 10.0;
  const Eigen::Matrix3d R = KinectMount(c).linear();
  const double w = 10.0 * std::numbers::pi / 180.0;
  Eigen::Matrix3d T_offset;  // Fig. 4.11
  T_offset << 1, 0, 0, 0, std::cos(w), -std::sin(w), 0, std::sin(w), std::cos(w);
  EXPECT_TRUE(R.isApprox(R_fig47 * T_offset, 1e-15));
}

}  // namespace
}  // namespace rgbdlab::sim
