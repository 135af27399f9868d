#include "sim/rigs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rgbdlab::sim {

Pose OpticalFromBody() {
  Pose T = Pose::Identity();
  // columns: optical x (right) = -body y, optical y (down) = -body z, optical z (forward) = body x
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

std::optional<std::string> TurntableConfig::Validate() const {
  if (!(sweep_deg > 0)) return "TurntableConfig::sweep_deg must be > 0";
  if (!(rate_dps > 0)) return "TurntableConfig::rate_dps must be > 0";
  if (!(ramp_s >= 0)) return "TurntableConfig::ramp_s must be >= 0";
  if (!(hold_s >= 0)) return "TurntableConfig::hold_s must be >= 0";
  if (ramp_s * rate_dps > sweep_deg) {
    return "TurntableConfig::ramp_s too long: the ramps alone would turn more than sweep_deg";
  }
  return std::nullopt;
}

std::optional<std::string> RigConfig::Validate() const {
  if (type == "static") {
    if (poses.empty()) return "RigConfig::poses must hold at least one pose for a static rig";
  } else if (type == "turntable") {
    return turntable.Validate();
  } else if (type == "trajectory") {
    if (file.empty() == waypoints.empty()) {
      return "RigConfig: a trajectory rig needs exactly one of 'file' or 'waypoints'";
    }
    for (size_t i = 1; i < waypoints.size(); ++i) {
      if (!(waypoints[i].t_s > waypoints[i - 1].t_s)) {
        return "RigConfig::waypoints[" + std::to_string(i) + "].t_s must increase";
      }
    }
  } else if (type != "robot") {
    return "RigConfig::type must be static, turntable, trajectory or robot, got '" + type + "'";
  }
  return std::nullopt;
}

double TurntableDurationS(const TurntableConfig& c) {
  // the ramps turn rate * ramp_s in all (two halves), the cruise the rest
  return 2.0 * c.hold_s + c.ramp_s + c.sweep_deg / c.rate_dps;
}

double TurntableYawRad(const TurntableConfig& c, double t_s) {
  const double w = c.rate_dps;
  const double cruise_s = c.sweep_deg / w - c.ramp_s;
  double t = std::clamp(t_s - c.hold_s, 0.0, 2.0 * c.ramp_s + cruise_s);
  double turned_deg = 0.0;
  // accelerate, cruise, decelerate: the area under the trapezoidal speed profile
  if (c.ramp_s > 0 && t < c.ramp_s) {
    turned_deg = 0.5 * w / c.ramp_s * t * t;
  } else if (t < c.ramp_s + cruise_s) {
    turned_deg = 0.5 * w * c.ramp_s + w * (t - c.ramp_s);
  } else {
    const double left = 2.0 * c.ramp_s + cruise_s - t;  // time to stop
    turned_deg = c.sweep_deg - (c.ramp_s > 0 ? 0.5 * w / c.ramp_s * left * left : 0.0);
  }
  return (c.start_yaw_deg + turned_deg) * std::numbers::pi / 180.0;
}

Pose InterpolatePose(const Trajectory& trajectory, TimestampNs t_ns) {
  const auto& s = trajectory.stamps_ns;
  if (t_ns <= s.front()) return trajectory.T_parent_body.front();
  if (t_ns >= s.back()) return trajectory.T_parent_body.back();
  const size_t i = static_cast<size_t>(std::upper_bound(s.begin(), s.end(), t_ns) - s.begin());
  const Pose& a = trajectory.T_parent_body[i - 1];
  const Pose& b = trajectory.T_parent_body[i];
  const double f = static_cast<double>(t_ns - s[i - 1]) / static_cast<double>(s[i] - s[i - 1]);
  Pose out = Pose::Identity();
  out.translation() = (1.0 - f) * a.translation() + f * b.translation();
  out.linear() =
      Eigen::Quaterniond(a.linear()).slerp(f, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  return out;
}

}  // namespace rgbdlab::sim
