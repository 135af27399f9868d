#include "sim/sensors/kinect_config.hpp"

#include <functional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::sim {
namespace {

using ::testing::HasSubstr;

TEST(KinectConfig, DefaultsAreValid) {
  EXPECT_EQ(KinectConfig{}.Validate(), std::nullopt);
}

TEST(KinectConfig, NoiselessIsValidAndExact) {
  const KinectConfig c = KinectConfig::Noiseless();
  EXPECT_EQ(c.Validate(), std::nullopt);
  EXPECT_FALSE(c.quantisation.enabled);
  EXPECT_FALSE(c.noise.axial);
  EXPECT_FALSE(c.noise.lateral);
  EXPECT_FALSE(c.edges.enabled);
  EXPECT_FALSE(c.projector_shadow);
  EXPECT_EQ(c.noise.rgb_sigma, 0.0);
}

TEST(KinectConfig, DefaultsAreTheDevice) {
  const KinectConfig c;
  EXPECT_EQ(c.ir_intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(c.ir_intrinsics.fx, 594.21);
  EXPECT_DOUBLE_EQ(c.rgb_intrinsics.fx, 529.22);
  EXPECT_DOUBLE_EQ(c.frame_rate_hz, 30.0);
  EXPECT_DOUBLE_EQ(c.projector_baseline_m, 0.075);
  EXPECT_DOUBLE_EQ(c.quantisation.step_inv_m, 2.894e-3);
  EXPECT_NEAR(c.T_ir_rgb.translation().x(), 0.01999, 1e-9);
  EXPECT_TRUE(c.register_depth);
}

struct BadCase {
  std::function<void(KinectConfig*)> mutate;
  std::string field;  // Struct::field named by the error
};

TEST(KinectConfig, RejectsInvalid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadCase> cases = {
      {[](KinectConfig* c) { c->ir_intrinsics.fx = 0; }, "KinectConfig::ir_intrinsics"},
      {[](KinectConfig* c) { c->rgb_intrinsics.width = 0; }, "KinectConfig::rgb_intrinsics"},
      {[=](KinectConfig* c) { c->T_ir_rgb.translation().x() = nan; }, "KinectConfig::T_ir_rgb"},
      {[](KinectConfig* c) { c->frame_rate_hz = 0; }, "KinectConfig::frame_rate_hz"},
      {[](KinectConfig* c) { c->min_depth_m = 0; }, "KinectConfig::min_depth_m"},
      {[](KinectConfig* c) { c->max_depth_m = 0.4; }, "KinectConfig::max_depth_m"},
      {[](KinectConfig* c) { c->projector_baseline_m = -0.075; },
       "KinectConfig::projector_baseline_m"},
      {[](KinectConfig* c) { c->max_incidence_deg = 91; }, "KinectConfig::max_incidence_deg"},
      {[](KinectConfig* c) { c->max_incidence_deg = 0; }, "KinectConfig::max_incidence_deg"},
      {[](KinectConfig* c) { c->quantisation.step_inv_m = 0; },
       "KinectQuantisationConfig::step_inv_m"},
      {[](KinectConfig* c) { c->quantisation.offset_inv_m = -1; },
       "KinectQuantisationConfig::offset_inv_m"},
      {[](KinectConfig* c) { c->quantisation.raw_invalid = 0; },
       "KinectQuantisationConfig::raw_invalid"},
      {[](KinectConfig* c) { c->noise.axial_a_m = -1e-3; }, "KinectNoiseConfig::axial_a_m"},
      {[](KinectConfig* c) { c->noise.axial_b_per_m = -1; }, "KinectNoiseConfig::axial_b_per_m"},
      {[](KinectConfig* c) { c->noise.axial_z0_m = -1; }, "KinectNoiseConfig::axial_z0_m"},
      {[](KinectConfig* c) { c->noise.axial_c_m = -1; }, "KinectNoiseConfig::axial_c_m"},
      {[](KinectConfig* c) { c->noise.axial_angle_from_deg = 100; },
       "KinectNoiseConfig::axial_angle_from_deg"},
      {[](KinectConfig* c) { c->noise.lateral_a_px = -1; }, "KinectNoiseConfig::lateral_a_px"},
      {[](KinectConfig* c) { c->noise.lateral_b_px = -1; }, "KinectNoiseConfig::lateral_b_px"},
      {[](KinectConfig* c) { c->noise.rgb_sigma = -1; }, "KinectNoiseConfig::rgb_sigma"},
      {[](KinectConfig* c) { c->edges.window_px = 8; }, "KinectEdgeConfig::window_px"},
      {[](KinectConfig* c) { c->edges.window_px = 1; }, "KinectEdgeConfig::window_px"},
      {[](KinectConfig* c) { c->edges.jump_disparity_px = 0; },
       "KinectEdgeConfig::jump_disparity_px"},
      {[](KinectConfig* c) { c->edges.min_support = 1.5; }, "KinectEdgeConfig::min_support"},
      {[](KinectConfig* c) { c->edges.mixed_support = 0.5; }, "KinectEdgeConfig::mixed_support"},
      {[](KinectConfig* c) { c->edges.mixed_probability = -0.1; },
       "KinectEdgeConfig::mixed_probability"},
  };
  for (const BadCase& bad : cases) {
    KinectConfig config;
    bad.mutate(&config);
    const auto error = config.Validate();
    ASSERT_TRUE(error.has_value()) << bad.field;
    EXPECT_THAT(*error, HasSubstr(bad.field));
  }
}

TEST(KinectConfig, YamlRoundTrip) {
  KinectConfig config = KinectConfig::Noiseless();
  config.register_depth = false;
  config.ir_intrinsics.fx = 580.0;
  config.noise.rgb_sigma = 3.5;
  config.edges.window_px = 7;
  config.T_ir_rgb.translation() = Eigen::Vector3d(0.025, 0.0, 0.0);
  const std::string text = SaveYaml(config);
  KinectConfig loaded;
  ReadConfig(ParseYaml(text, "round_trip.yaml"), "round_trip.yaml", &loaded);
  EXPECT_EQ(SaveYaml(loaded), text);
  EXPECT_FALSE(loaded.register_depth);
  EXPECT_DOUBLE_EQ(loaded.ir_intrinsics.fx, 580.0);
  EXPECT_EQ(loaded.edges.window_px, 7);
  EXPECT_TRUE(loaded.T_ir_rgb.isApprox(config.T_ir_rgb));
}

TEST(KinectConfig, YamlRejectsUnknownKeysAndInvalidValues) {
  KinectConfig config;
  EXPECT_THAT(
      [&] { ReadConfig(ParseYaml("noise: {axial_sigma: 1}\n", "k.yaml"), "k.yaml", &config); },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("noise.axial_sigma")));
  EXPECT_THAT(
      [&] { ReadConfig(ParseYaml("min_depth_m: -1\n", "k.yaml"), "k.yaml", &config); },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("KinectConfig::min_depth_m")));
}

}  // namespace
}  // namespace rgbdlab::sim
