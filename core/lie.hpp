#pragma once

/// Small rotation helpers shared by the registrations, the back end, the EKF and evaluation.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rgbdlab {

/// [v]x, the matrix with [v]x w = v x w.
inline Eigen::Matrix3d SkewSymmetric(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// The rotation of a rotation vector omega [rad] (its exponential map); identity below 1e-12.
inline Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& omega) {
  const double angle = omega.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix();
}

/// (roll, pitch, yaw) of a rotation R = Rz(yaw) Ry(pitch) Rx(roll) [rad]; pitch in [-pi/2, pi/2].
inline Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

/// Rz(yaw) Ry(pitch) Rx(roll) of (roll, pitch, yaw) [rad].
inline Eigen::Matrix3d RotationFromRollPitchYaw(const Eigen::Vector3d& roll_pitch_yaw) {
  return (Eigen::AngleAxisd(roll_pitch_yaw[2], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(roll_pitch_yaw[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_pitch_yaw[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace rgbdlab
