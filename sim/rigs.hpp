#pragma once

/// Kinematic camera rigs without physics: a Kinect held at fixed poses, turned by a servo, or moved
/// along a given trajectory. Robots driven by Bullet live in sim/robot/.
///
/// A rig moves its `body` frame (x forward, y left, z up); the Kinect sits on the body at
/// `T_body_kinect`, whose default turns the body's axes into the IR camera's optical frame
/// (z forward, x right, y down) so that a level body gives a level, forward-looking Kinect.

#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rgbdlab::sim {

/// The rotation that makes a level, forward-looking optical frame out of a body frame.
Pose OpticalFromBody();

/// One timed pose of a `trajectory` rig's inline waypoints.
struct TimedPose {
  double t_s = 0.0;  ///< Time since the start [s]. @pre increasing.
  Pose T_world_body = Pose::Identity();

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(t_s));
    a->Visit(RGBDLAB_NVP(T_world_body));
  }
  std::optional<std::string> Validate() const { return std::nullopt; }
};

/// A Kinect on a servo (paper 000, experiment II): it turns `sweep_deg` about the base's z axis at
/// `rate_dps`, with linear speed ramps of `ramp_s` at both ends, after `hold_s` at rest, and rests
/// `hold_s` again at the end.
struct TurntableConfig {
  Pose T_world_base = Pose::Identity();  ///< Servo axis frame; its z axis is the turning axis.
  double start_yaw_deg = -45.0;          ///< Yaw of the body about base z at t = 0 [deg].
  double sweep_deg = 90.0;               ///< Total turn [deg] (paper 000: 90). @pre > 0.
  double rate_dps = 45.0;                ///< Cruise rate [deg/s] (paper 000: 45, 30, 15). @pre > 0.
  double ramp_s = 0.2;                   ///< Acceleration and deceleration time [s]. @pre >= 0.
  double hold_s = 0.2;                   ///< Rest before and after the turn [s]. @pre >= 0.

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(T_world_base));
    a->Visit(RGBDLAB_NVP(start_yaw_deg));
    a->Visit(RGBDLAB_NVP(sweep_deg));
    a->Visit(RGBDLAB_NVP(rate_dps));
    a->Visit(RGBDLAB_NVP(ramp_s));
    a->Visit(RGBDLAB_NVP(hold_s));
  }
};

/// Which rig carries the Kinect, and its parameters.
struct RigConfig {
  /// static | turntable | trajectory | robot (the robot is configured under `robot:`).
  std::string type = "static";
  /// Kinect on the body, for static, turntable and trajectory rigs (robots carry their own mount).
  Pose T_body_kinect = OpticalFromBody();
  /// static: one body pose per frame, one frame per acquisition period.
  std::vector<Pose> poses;
  TurntableConfig turntable;
  /// trajectory: a TUM file of body poses (relative to the scenario file), or inline waypoints;
  /// poses are interpolated (linear, slerp) at the frame times.
  std::string file;
  std::vector<TimedPose> waypoints;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(type));
    a->Visit(RGBDLAB_NVP(T_body_kinect));
    a->Visit(RGBDLAB_NVP(poses));
    a->Visit(RGBDLAB_NVP(turntable));
    a->Visit(RGBDLAB_NVP(file));
    a->Visit(RGBDLAB_NVP(waypoints));
  }
};

/// Yaw of a turntable at time t [rad], relative to base; the trapezoidal speed profile.
double TurntableYawRad(const TurntableConfig& config, double t_s);
/// Duration of a turntable run [s].
double TurntableDurationS(const TurntableConfig& config);

/// Interpolates a trajectory at time t (clamped to its ends): linear in position, slerp in
/// rotation.
Pose InterpolatePose(const Trajectory& trajectory, TimestampNs t_ns);

}  // namespace rgbdlab::sim
