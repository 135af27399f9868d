#include "sim/robot/kinematics.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace rgbdlab::sim {

namespace {

Eigen::Matrix3d OmniMatrix(double r_m, double L_m) {
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i) {
    const double a = kOmniWheelAnglesRad[i];
    J.row(i) << -std::sin(a) / r_m, std::cos(a) / r_m, L_m / r_m;
  }
  return J;
}

}  // namespace

double WrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

Pose ToPose(const Pose2& p) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
  return T;
}

Pose2 ToPose2(const Pose& T) {
  const Eigen::Vector3d x_axis = T.linear().col(0);
  return {T.translation().x(), T.translation().y(), std::atan2(x_axis.y(), x_axis.x())};
}

Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m,
          a.y_m + s * b.x_m + c * b.y_m,
          WrapAngle(a.yaw_rad + b.yaw_rad)};
}

Pose2 Integrate(const Pose2& start, double vx_mps, double vy_mps, double omega_rps, double dt_s) {
  // exact motion under a constant body twist: the body-frame displacement is V(theta) * v dt
  const double th = omega_rps * dt_s;
  double a = 1.0, b = 0.0;  // sin(th)/th, (1 - cos(th))/th
  if (std::abs(th) > 1e-9) {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th;
  } else {
    a = 1.0 - th * th / 6.0;
    b = th / 2.0;
  }
  const Pose2 delta{(a * vx_mps - b * vy_mps) * dt_s, (b * vx_mps + a * vy_mps) * dt_s, th};
  return Compose(start, delta);
}

Eigen::Vector2d DiffDriveInverse(double v_mps, double omega_rps, double r_m, double b_m) {
  return {(v_mps - 0.5 * b_m * omega_rps) / r_m, (v_mps + 0.5 * b_m * omega_rps) / r_m};
}

Eigen::Vector2d DiffDriveForward(const Eigen::Vector2d& wheel_rps, double r_m, double b_m) {
  return {0.5 * r_m * (wheel_rps[0] + wheel_rps[1]), r_m * (wheel_rps[1] - wheel_rps[0]) / b_m};
}

Eigen::Vector3d OmniInverse(const Eigen::Vector3d& twist, double r_m, double L_m) {
  return OmniMatrix(r_m, L_m) * twist;
}

Eigen::Vector3d OmniForward(const Eigen::Vector3d& wheel_rps, double r_m, double L_m) {
  return OmniMatrix(r_m, L_m).inverse() * wheel_rps;
}

}  // namespace rgbdlab::sim
