#include "sim/robot/robot_config.hpp"

#include <cmath>
#include <numbers>

namespace rgbdlab::sim {

namespace {

bool Positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
bool NonNegative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

}  // namespace

std::optional<std::string> P3dxConfig::Validate() const {
  if (!Positive(wheel_radius_m)) return "P3dxConfig::wheel_radius_m must be > 0";
  if (!Positive(wheel_width_m)) return "P3dxConfig::wheel_width_m must be > 0";
  if (!Positive(wheel_separation_m)) return "P3dxConfig::wheel_separation_m must be > 0";
  if (!Positive(wheel_mass_kg)) return "P3dxConfig::wheel_mass_kg must be > 0";
  if (!Positive(chassis_mass_kg)) return "P3dxConfig::chassis_mass_kg must be > 0";
  if (!Positive(caster_radius_m)) return "P3dxConfig::caster_radius_m must be > 0";
  if (!(caster_x_m < 0.0)) return "P3dxConfig::caster_x_m must be < 0 (behind the axle)";
  if (!Positive(length_m) || !Positive(width_m)) {
    return "P3dxConfig::length_m and width_m must be > 0";
  }
  if (!(clearance_m > 0.0 && height_m > clearance_m)) {
    return "P3dxConfig::height_m must be > clearance_m > 0";
  }
  if (!(com_z_m > 0.0)) return "P3dxConfig::com_z_m must be > 0";
  if (!NonNegative(wheel_friction)) return "P3dxConfig::wheel_friction must be >= 0";
  if (!Positive(max_wheel_torque_nm)) return "P3dxConfig::max_wheel_torque_nm must be > 0";
  if (ticks_per_rev < 1) return "P3dxConfig::ticks_per_rev must be >= 1";
  return std::nullopt;
}

std::optional<std::string> OmniConfig::Validate() const {
  if (!Positive(wheel_radius_m)) return "OmniConfig::wheel_radius_m must be > 0";
  if (!Positive(wheel_distance_m)) return "OmniConfig::wheel_distance_m must be > 0";
  if (!Positive(body_radius_m)) return "OmniConfig::body_radius_m must be > 0";
  if (!(body_height_m > 0.03)) return "OmniConfig::body_height_m must be > 0.03";
  if (ticks_per_rev < 1) return "OmniConfig::ticks_per_rev must be >= 1";
  return std::nullopt;
}

std::optional<std::string> FollowerConfig::Validate() const {
  if (feedback != "truth" && feedback != "estimate") {
    return "FollowerConfig::feedback must be 'truth' or 'estimate', got '" + feedback + "'";
  }
  if (!NonNegative(k_along_per_s)) return "FollowerConfig::k_along_per_s must be >= 0";
  if (!NonNegative(k_cross_per_m2)) return "FollowerConfig::k_cross_per_m2 must be >= 0";
  if (!NonNegative(k_yaw_per_s)) return "FollowerConfig::k_yaw_per_s must be >= 0";
  if (!Positive(goal_tolerance_m)) return "FollowerConfig::goal_tolerance_m must be > 0";
  if (!Positive(goal_tolerance_deg)) return "FollowerConfig::goal_tolerance_deg must be > 0";
  if (!NonNegative(timeout_s)) return "FollowerConfig::timeout_s must be >= 0";
  return std::nullopt;
}

std::optional<std::string> OdometryConfig::Validate() const {
  for (int i = 0; i < 3; ++i) {
    if (!(wheel_radius_error[i] > -0.5 && wheel_radius_error[i] < 0.5)) {
      return "OdometryConfig::wheel_radius_error[" + std::to_string(i) + "] must be in (-0.5, 0.5)";
    }
  }
  if (!(baseline_error > -0.5 && baseline_error < 0.5)) {
    return "OdometryConfig::baseline_error must be in (-0.5, 0.5)";
  }
  if (!NonNegative(wheel_noise_m_per_sqrt_m)) {
    return "OdometryConfig::wheel_noise_m_per_sqrt_m must be >= 0";
  }
  if (seed_stream < 0) return "OdometryConfig::seed_stream must be >= 0";
  return std::nullopt;
}

std::optional<std::string> LocalizerConfig::Validate() const {
  if (!Positive(period_s)) return "LocalizerConfig::period_s must be > 0";
  if (!NonNegative(sigma_xy_m)) return "LocalizerConfig::sigma_xy_m must be >= 0";
  if (!NonNegative(sigma_yaw_deg)) return "LocalizerConfig::sigma_yaw_deg must be >= 0";
  if (!Positive(bound_sigma)) return "LocalizerConfig::bound_sigma must be > 0";
  if (seed_stream < 0) return "LocalizerConfig::seed_stream must be >= 0";
  return std::nullopt;
}

std::optional<std::string> RobotConfig::Validate() const {
  if (type != "p3dx" && type != "omni") {
    return "RobotConfig::type must be 'p3dx' or 'omni', got '" + type + "'";
  }
  if (!Positive(max_linear_mps)) return "RobotConfig::max_linear_mps must be > 0";
  if (!Positive(max_angular_dps)) return "RobotConfig::max_angular_dps must be > 0";
  if (type == "p3dx" && max_linear_mps > 1.4) {
    return "RobotConfig::max_linear_mps must be <= 1.4 for the P3-DX (datasheet)";
  }
  if (type == "p3dx" && max_angular_dps > 300.0) {
    return "RobotConfig::max_angular_dps must be <= 300 for the P3-DX (datasheet)";
  }
  if (!Positive(max_linear_accel_mps2)) return "RobotConfig::max_linear_accel_mps2 must be > 0";
  if (!Positive(max_angular_accel_dps2)) return "RobotConfig::max_angular_accel_dps2 must be > 0";
  if (physics_hz < 10 || physics_hz > 10000) return "RobotConfig::physics_hz must be in 10..10000";
  if (!std::isfinite(floor_z_m)) return "RobotConfig::floor_z_m must be finite";
  if (!(std::abs(kinect_tilt_deg) <= 90.0))
    return "RobotConfig::kinect_tilt_deg must be in [-90, 90]";
  if (path.size() < 2) return "RobotConfig::path must have at least two waypoints";
  for (size_t i = 0; i < path.size(); ++i) {
    const Waypoint& w = path[i];
    const std::string where = "RobotConfig::path[" + std::to_string(i) + "]";
    if (!std::isfinite(w.x_m) || !std::isfinite(w.y_m) || !std::isfinite(w.yaw_deg)) {
      return where + " must have finite x_m, y_m, yaw_deg";
    }
    if (w.turn != "spot" && w.turn != "arc") {
      return where + ".turn must be 'spot' or 'arc', got '" + w.turn + "'";
    }
    if (!Positive(w.arc_radius_m)) return where + ".arc_radius_m must be > 0";
    if (w.use_yaw && w.turn != "spot") return where + ".use_yaw needs turn 'spot'";
    if (i > 0 && std::hypot(w.x_m - path[i - 1].x_m, w.y_m - path[i - 1].y_m) < 1e-6 &&
        !w.use_yaw) {
      return where + " repeats the previous position without use_yaw";
    }
  }
  if (!path.front().use_yaw &&
      std::hypot(path[1].x_m - path[0].x_m, path[1].y_m - path[0].y_m) < 1e-6) {
    return "RobotConfig::path[0] needs use_yaw when path[1] is at the same position";
  }
  if (auto e = follower.Validate()) return e;
  if (auto e = p3dx.Validate()) return e;
  if (auto e = omni.Validate()) return e;
  if (auto e = odometry.Validate()) return e;
  if (auto e = localizer.Validate()) return e;
  return std::nullopt;
}

Pose KinectMount(const RobotConfig& config) {
  const Pose& T_body_mount =
      config.type == "omni" ? config.omni.T_body_kinect : config.p3dx.T_body_kinect;
  // T_offset of 3DLM Fig. 4.11: a rotation of omega_k about x_k
  Pose T_offset = Pose::Identity();
  T_offset.linear() =
      Eigen::AngleAxisd(config.kinect_tilt_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  return T_body_mount * T_offset;
}

}  // namespace rgbdlab::sim
