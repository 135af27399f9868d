#pragma once

/// Planar poses and wheel kinematics of the differential-drive and the three-omni-wheel robots.

#include <array>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::sim {

/// A planar pose (x [m], y [m], yaw [rad]) of the body in some parent frame.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);
/// The 3D pose of a planar pose (z = 0, roll = pitch = 0).
Pose ToPose(const Pose2& p);
/// The planar part of a 3D pose (yaw of the body x axis projected on the floor).
Pose2 ToPose2(const Pose& T);
/// Composes a = a * b for planar poses (b expressed in a's body frame).
Pose2 Compose(const Pose2& a, const Pose2& b);
/// The planar pose reached by moving with the body twist (vx, vy, omega) for dt: the exact
/// integral of a constant twist, used for odometry updates and the kinematic omni base.
Pose2 Integrate(const Pose2& start, double vx_mps, double vy_mps, double omega_rps, double dt_s);

/// Differential drive: wheel angular rates (left, right) [rad/s] for a body twist
/// (v [m/s], omega [rad/s]) with wheel radius r and separation b [m].
Eigen::Vector2d DiffDriveInverse(double v_mps, double omega_rps, double r_m, double b_m);
/// Differential drive: body twist (v, omega) from wheel rates (left, right) [rad/s].
Eigen::Vector2d DiffDriveForward(const Eigen::Vector2d& wheel_rps, double r_m, double b_m);

/// Angles of the omni wheels around the centre, from body +x counter-clockwise [rad].
constexpr std::array<double, 3> kOmniWheelAnglesRad = {0.0, 2.0943951023931953, 4.1887902047863905};

/// Three-omni-wheel inverse kinematics: wheel i at angle a_i, distance L from the centre, drives
/// along the tangent (-sin a_i, cos a_i), so its rim speed is
/// u_i = -sin(a_i) vx + cos(a_i) vy + L omega and its rate u_i / r [rad/s].
/// Input: body twist (vx [m/s], vy [m/s], omega [rad/s]).
Eigen::Vector3d OmniInverse(const Eigen::Vector3d& twist, double r_m, double L_m);
/// Three-omni-wheel forward kinematics: the body twist from the three wheel rates [rad/s]
/// (the inverse of the 3x3 matrix of OmniInverse).
Eigen::Vector3d OmniForward(const Eigen::Vector3d& wheel_rps, double r_m, double L_m);

}  // namespace rgbdlab::sim
