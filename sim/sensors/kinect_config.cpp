#include "sim/sensors/kinect_config.hpp"

#include <cmath>

namespace rgbdlab::sim {
namespace {

bool InUnit(double x) {
  return x >= 0.0 && x <= 1.0;
}

}  // namespace

std::optional<std::string> KinectQuantisationConfig::Validate() const {
  if (!(step_inv_m > 0.0)) return "KinectQuantisationConfig::step_inv_m must be > 0";
  if (!(offset_inv_m > 0.0)) return "KinectQuantisationConfig::offset_inv_m must be > 0";
  if (raw_invalid < 1) return "KinectQuantisationConfig::raw_invalid must be > 0";
  return std::nullopt;
}

std::optional<std::string> KinectNoiseConfig::Validate() const {
  if (!(axial_a_m >= 0.0)) return "KinectNoiseConfig::axial_a_m must be >= 0";
  if (!(axial_b_per_m >= 0.0)) return "KinectNoiseConfig::axial_b_per_m must be >= 0";
  if (!(axial_z0_m >= 0.0)) return "KinectNoiseConfig::axial_z0_m must be >= 0";
  if (!(axial_c_m >= 0.0)) return "KinectNoiseConfig::axial_c_m must be >= 0";
  if (!(axial_angle_from_deg >= 0.0 && axial_angle_from_deg <= 90.0)) {
    return "KinectNoiseConfig::axial_angle_from_deg must be in [0, 90]";
  }
  if (!(lateral_a_px >= 0.0)) return "KinectNoiseConfig::lateral_a_px must be >= 0";
  if (!(lateral_b_px >= 0.0)) return "KinectNoiseConfig::lateral_b_px must be >= 0";
  if (!(rgb_sigma >= 0.0)) return "KinectNoiseConfig::rgb_sigma must be >= 0";
  return std::nullopt;
}

std::optional<std::string> KinectEdgeConfig::Validate() const {
  if (window_px < 3 || window_px % 2 == 0)
    return "KinectEdgeConfig::window_px must be odd and >= 3";
  if (!(jump_disparity_px > 0.0)) return "KinectEdgeConfig::jump_disparity_px must be > 0";
  if (!InUnit(min_support)) return "KinectEdgeConfig::min_support must be in [0, 1]";
  if (!(mixed_support >= min_support && mixed_support <= 1.0)) {
    return "KinectEdgeConfig::mixed_support must be in [min_support, 1]";
  }
  if (!InUnit(mixed_probability)) return "KinectEdgeConfig::mixed_probability must be in [0, 1]";
  return std::nullopt;
}

KinectConfig KinectConfig::Noiseless() {
  KinectConfig config;
  config.projector_shadow = false;
  config.max_incidence_deg = 90.0;
  config.quantisation.enabled = false;
  config.noise.axial = false;
  config.noise.lateral = false;
  config.noise.rgb_sigma = 0.0;
  config.edges.enabled = false;
  return config;
}

std::optional<std::string> KinectConfig::Validate() const {
  if (const auto error = ir_intrinsics.Validate()) return "KinectConfig::ir_intrinsics: " + *error;
  if (const auto error = rgb_intrinsics.Validate()) {
    return "KinectConfig::rgb_intrinsics: " + *error;
  }
  if (!T_ir_rgb.matrix().allFinite()) return "KinectConfig::T_ir_rgb must be finite";
  if (!(frame_rate_hz > 0.0)) return "KinectConfig::frame_rate_hz must be > 0";
  if (!(min_depth_m > 0.0)) return "KinectConfig::min_depth_m must be > 0";
  if (!(max_depth_m > min_depth_m)) return "KinectConfig::max_depth_m must be > min_depth_m";
  if (!(projector_baseline_m > 0.0)) return "KinectConfig::projector_baseline_m must be > 0";
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0)) {
    return "KinectConfig::max_incidence_deg must be in (0, 90]";
  }
  if (auto error = quantisation.Validate()) return error;
  if (auto error = noise.Validate()) return error;
  if (auto error = edges.Validate()) return error;
  return std::nullopt;
}

}  // namespace rgbdlab::sim
