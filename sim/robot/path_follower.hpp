#pragma once

/// The path follower: a time-parameterised reference along a waypoint path, and the tracking
/// laws that turn the reference and a pose into a velocity command within the robot's limits.

#include <vector>

#include <Eigen/Core>

#include "sim/robot/kinematics.hpp"
#include "sim/robot/robot_config.hpp"

namespace rgbdlab::sim {

/// Speed and acceleration limits of the follower, in SI units.
struct MotionLimits {
  double v_mps = 0.2;        ///< [m/s] cruise speed and limit.
  double omega_rps = 0.35;   ///< [rad/s] turn rate and limit.
  double a_mps2 = 0.3;       ///< [m/s^2] linear acceleration limit.
  double alpha_rps2 = 1.75;  ///< [rad/s^2] angular acceleration limit.
};

/// The limits of a RobotConfig (degrees converted to radians).
MotionLimits LimitsOf(const RobotConfig& config);

/// The reference at one time: pose and body twist (vx along the heading, omega).
struct ReferenceSample {
  Pose2 pose;
  double v_mps = 0.0;
  double omega_rps = 0.0;
};

/// A time-parameterised reference through a waypoint path. The path is cut into motions: turns
/// on the spot (trapezoidal rate profile) and drives (lines joined by "arc" fillets, with the
/// time-optimal speed profile under the speed limit v, omega * radius on arcs, and the
/// acceleration limit, starting and ending at rest). On straight legs the reference cruises at
/// exactly `limits.v_mps`.
class ReferencePath {
 public:
  /// @throws std::invalid_argument if a fillet does not fit between its neighbours.
  ReferencePath(const std::vector<Waypoint>& path, const MotionLimits& limits);

  /// The reference at `t_s` [s] since the start; held at the end pose after duration_s().
  ReferenceSample At(double t_s) const;
  /// [s] total duration of the reference.
  double duration_s() const { return duration_s_; }
  /// The start pose (first waypoint, facing the second unless it sets a yaw).
  const Pose2& start() const { return start_; }
  /// The final pose.
  const Pose2& goal() const { return goal_; }
  /// [m] length driven (turns on the spot excluded).
  double length_m() const { return length_m_; }

 private:
  struct Piece {  // a line (radius 0) or an arc of a drive
    Eigen::Vector2d p0;
    double heading0_rad = 0.0;
    double curvature_per_m = 0.0;  // signed, 0 for a line
    double length_m = 0.0;
  };
  struct Motion {
    bool is_turn = true;
    double t0_s = 0.0, duration_s = 0.0;
    // turn on the spot
    Pose2 start;
    double dyaw_rad = 0.0, w_peak_rps = 0.0, t_ramp_s = 0.0;
    // drive: pieces and a speed profile sampled every ds along s
    std::vector<Piece> pieces;
    std::vector<double> piece_s0;         // arc length at the start of each piece
    std::vector<double> s_m, v_mps, t_s;  // profile samples
  };

  void AddTurn(const Pose2& at, double to_yaw_rad);
  void AddDrive(std::vector<Piece> pieces);
  ReferenceSample SampleDrive(const Motion& m, double t_s) const;

  MotionLimits limits_;
  std::vector<Motion> motions_;
  Pose2 start_, goal_;
  double duration_s_ = 0.0;
  double length_m_ = 0.0;
};

/// A velocity command in the body frame: vx, vy [m/s] (vy = 0 for the differential drive) and
/// omega [rad/s].
using Twist = Eigen::Vector3d;

/// Unicycle tracking (Kanayama et al. 1990) with a heading term that also acts while turning on
/// the spot: v = v_r cos(e_yaw) + k_along e_x, omega = omega_r + v_r k_cross e_y + k_yaw
/// sin(e_yaw), with (e_x, e_y) the reference position in the body frame.
Twist TrackUnicycle(const ReferenceSample& ref, const Pose2& pose, const FollowerConfig& gains);
/// Holonomic tracking for the omni base: the reference velocity plus k_along times the position
/// error, and the unicycle heading law.
Twist TrackHolonomic(const ReferenceSample& ref, const Pose2& pose, const FollowerConfig& gains);

/// Clamps a command to the speed limits and moves `previous` towards it no faster than the
/// acceleration limits allow in dt.
Twist LimitCommand(const Twist& wanted,
                   const Twist& previous,
                   const MotionLimits& limits,
                   double dt_s);

}  // namespace rgbdlab::sim
