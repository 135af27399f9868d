#pragma once

/// Small rotation helpers shared by the registrations and the back end.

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

}  // namespace rgbdlab
