#include "slam/fusion/ekf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/check.hpp"
#include "core/consistency.hpp"

namespace rgbdlab::slam {

namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

double Square(double x) {
  return x * x;
}

}  // namespace

std::optional<std::string> EkfConfig::Validate() const {
  if (!(position_sigma_m_per_sqrt_s >= 0.0))
    return "EkfConfig::position_sigma_m_per_sqrt_s must be >= 0";
  if (!(z_sigma_m_per_sqrt_s >= 0.0)) return "EkfConfig::z_sigma_m_per_sqrt_s must be >= 0";
  if (!(tilt_sigma_deg_per_sqrt_s >= 0.0))
    return "EkfConfig::tilt_sigma_deg_per_sqrt_s must be >= 0";
  if (!(yaw_sigma_deg_per_sqrt_s >= 0.0)) return "EkfConfig::yaw_sigma_deg_per_sqrt_s must be >= 0";
  if (!(v_sigma_mps_per_sqrt_s > 0.0)) return "EkfConfig::v_sigma_mps_per_sqrt_s must be > 0";
  if (!(omega_sigma_dps_per_sqrt_s > 0.0))
    return "EkfConfig::omega_sigma_dps_per_sqrt_s must be > 0";
  if (!(odometry_wheel_noise_m_per_sqrt_m >= 0.0))
    return "EkfConfig::odometry_wheel_noise_m_per_sqrt_m must be >= 0";
  if (!(odometry_wheel_separation_m > 0.0))
    return "EkfConfig::odometry_wheel_separation_m must be > 0";
  if (!(odometry_v_floor_sigma_mps > 0.0))
    return "EkfConfig::odometry_v_floor_sigma_mps must be > 0";
  if (!(odometry_omega_floor_sigma_dps > 0.0))
    return "EkfConfig::odometry_omega_floor_sigma_dps must be > 0";
  if (!(visual_position_sigma_m > 0.0)) return "EkfConfig::visual_position_sigma_m must be > 0";
  if (!(visual_angle_sigma_deg > 0.0)) return "EkfConfig::visual_angle_sigma_deg must be > 0";
  if (!(visual_drift_per_m >= 0.0)) return "EkfConfig::visual_drift_per_m must be >= 0";
  if (!(visual_drift_deg_per_m >= 0.0)) return "EkfConfig::visual_drift_deg_per_m must be >= 0";
  if (!(visual_gate_probability > 0.0 && visual_gate_probability <= 1.0)) {
    return "EkfConfig::visual_gate_probability must be in (0, 1]";
  }
  if (!(visual_drift_deg_per_deg >= 0.0)) {
    return "EkfConfig::visual_drift_deg_per_deg must be >= 0";
  }
  if (!(accel_tilt_sigma_deg > 0.0)) return "EkfConfig::accel_tilt_sigma_deg must be > 0";
  if (!(gravity_mps2 > 0.0)) return "EkfConfig::gravity_mps2 must be > 0";
  if (!(accel_gate_mps2 > 0.0)) return "EkfConfig::accel_gate_mps2 must be > 0";
  if (!(initial_position_sigma_m > 0.0)) return "EkfConfig::initial_position_sigma_m must be > 0";
  if (!(initial_angle_sigma_deg > 0.0)) return "EkfConfig::initial_angle_sigma_deg must be > 0";
  if (!(initial_v_sigma_mps > 0.0)) return "EkfConfig::initial_v_sigma_mps must be > 0";
  if (!(initial_omega_sigma_dps > 0.0)) return "EkfConfig::initial_omega_sigma_dps must be > 0";
  return std::nullopt;
}

EkfMatrix ProcessNoise(const EkfConfig& c, double T_s) {
  EkfState q;
  q[kEkfX] = q[kEkfY] = Square(c.position_sigma_m_per_sqrt_s);
  q[kEkfZ] = Square(c.z_sigma_m_per_sqrt_s);
  q[kEkfRoll] = q[kEkfPitch] = Square(c.tilt_sigma_deg_per_sqrt_s * kRadPerDeg);
  q[kEkfYaw] = Square(c.yaw_sigma_deg_per_sqrt_s * kRadPerDeg);
  q[kEkfV] = Square(c.v_sigma_mps_per_sqrt_s);
  q[kEkfOmega] = Square(c.omega_sigma_dps_per_sqrt_s * kRadPerDeg);
  return (q * T_s).asDiagonal();
}

Eigen::Matrix2d OdometryNoise(const EkfConfig& c, const Eigen::Vector2d& v_omega, double T_s) {
  RGBDLAB_CHECK(T_s > 0.0, "OdometryNoise needs a sample time > 0");
  // the wheel distances that give this (v, omega) over T
  const double b = c.odometry_wheel_separation_m;
  const double d_left = std::abs((v_omega[0] - 0.5 * b * v_omega[1]) * T_s);
  const double d_right = std::abs((v_omega[0] + 0.5 * b * v_omega[1]) * T_s);
  const double n2 = Square(c.odometry_wheel_noise_m_per_sqrt_m);
  // v = (d_l + d_r) / 2T, omega = (d_r - d_l) / bT with Var(d_i) = n^2 |d_i|
  Eigen::Matrix2d R;
  R(0, 0) = n2 * (d_left + d_right) / (4.0 * T_s * T_s) + Square(c.odometry_v_floor_sigma_mps);
  R(1, 1) = n2 * (d_left + d_right) / Square(b * T_s) +
            Square(c.odometry_omega_floor_sigma_dps * kRadPerDeg);
  R(0, 1) = R(1, 0) = n2 * (d_right - d_left) / (2.0 * b * T_s * T_s);
  return R;
}

EkfMatrix InitialCovariance(const EkfConfig& c) {
  EkfState sigma;
  sigma.head<3>().setConstant(c.initial_position_sigma_m);
  sigma.segment<3>(kEkfRoll).setConstant(c.initial_angle_sigma_deg * kRadPerDeg);
  sigma[kEkfV] = c.initial_v_sigma_mps;
  sigma[kEkfOmega] = c.initial_omega_sigma_dps * kRadPerDeg;
  return sigma.cwiseAbs2().asDiagonal();
}

Ekf::Ekf(const EkfConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  visual_max_nis_ = config_.visual_gate_probability < 1.0
                        ? ChiSquareQuantile(config_.visual_gate_probability, 6)
                        : std::numeric_limits<double>::infinity();
}

void Ekf::Initialize(TimestampNs stamp_ns, const EkfState& x0, const EkfMatrix& P0) {
  stamp_ns_ = stamp_ns;
  x_ = x0;
  x_[kEkfYaw] = WrapAngle(x_[kEkfYaw]);
  P_ = P0;
  initialized_ = true;
  clone_.reset();
}

void Ekf::Initialize(TimestampNs stamp_ns, const Pose& T_map_body) {
  EkfState x0 = EkfState::Zero();
  x0.head<3>() = T_map_body.translation();
  x0.segment<3>(kEkfRoll) = RollPitchYaw(T_map_body.linear());
  Initialize(stamp_ns, x0, InitialCovariance(config_));
}

EkfStepSummary Ekf::Step(TimestampNs stamp_ns, const EkfMeasurements& m) {
  EkfStepSummary summary = Propagate(stamp_ns, m.odometry_v_omega);
  // update with the other measurements that were made
  if (m.T_map_body_visual) {
    summary.visual = UpdateVisualPose(*m.T_map_body_visual, m.visual_path_m, m.visual_turned_deg);
  }
  if (m.accel_body_mps2) summary.accelerometer = UpdateAccelerometer(*m.accel_body_mps2);
  return summary;
}

EkfStepSummary Ekf::Propagate(TimestampNs stamp_ns,
                              const std::optional<Eigen::Vector2d>& odometry_v_omega) {
  RGBDLAB_CHECK(initialized_, "Ekf::Step before Initialize");
  RGBDLAB_CHECK(stamp_ns >= stamp_ns_, "Ekf::Step: time went backwards");
  EkfStepSummary summary;
  summary.T_s = NsToSeconds(stamp_ns - stamp_ns_);
  stamp_ns_ = stamp_ns;

  // the wheels' (v, omega) over (t_k-1, t_k] is the speed that the model drives over T_k: it
  // updates the state at t_k-1, before the prediction (after it, every change of speed would
  // reach the position and the yaw one step late: 10 degrees at the end of a 20 deg/s turn at
  // 2 Hz); odometry needs an interval to be a speed
  if (odometry_v_omega && summary.T_s > 0.0) {
    summary.odometry = UpdateOdometry(*odometry_v_omega, summary.T_s);
  }

  // predict over the non-uniform sample time T_k
  Predict(summary.T_s);
  return summary;
}

void Ekf::ClonePose() {
  RGBDLAB_CHECK(initialized_, "Ekf::ClonePose before Initialize");
  clone_ = EkfClone{stamp_ns_, x_.head<6>(), P_.topLeftCorner<6, 6>(), P_.leftCols<6>()};
}

void Ekf::Predict(double T_s) {
  RGBDLAB_CHECK(T_s >= 0.0, "Ekf::Predict needs a sample time >= 0");
  // linearise at the prior estimate, then move it (paper 003 eq. (3))
  const EkfMatrix F = CoordinatedTurnJacobian(x_, T_s);
  x_ = CoordinatedTurnStep(x_, T_s);
  P_ = F * P_ * F.transpose() + ProcessNoise(config_, T_s);
  // the clone stays where it was: only its correlation with x moves, Cov(f(x), c) = F Cov(x, c)
  if (clone_) clone_->cross = F * clone_->cross;
}

template <int M>
EkfUpdateSummary Ekf::LinearUpdate(const Eigen::Matrix<double, M, 1>& innovation,
                                   const Eigen::Matrix<double, M, kEkfStateDim>& C,
                                   const Eigen::Matrix<double, M, M>& R,
                                   double max_nis) {
  // S = C P C^T + R, K = P C^T S^-1 (paper 003 eq. (7): a linear measurement)
  const Eigen::Matrix<double, kEkfStateDim, M> PCt = P_ * C.transpose();
  const Eigen::Matrix<double, M, M> S = C * PCt + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  EkfUpdateSummary summary;
  if (llt.info() != Eigen::Success) return summary;
  // a measurement that the prediction makes improbable is left out (chi-square gate)
  const double nis = innovation.dot(llt.solve(innovation));
  if (!(nis <= max_nis)) {
    summary.gated = true;
    return summary;
  }
  const Eigen::Matrix<double, kEkfStateDim, M> K = llt.solve(PCt.transpose()).transpose();

  // the clone's part of the gain of the filter of (x, clone), whose C is (C, 0): K_c =
  // Cov(c, x) C^T S^-1; then c += K_c nu, Cov(c) -= K_c S K_c^T, Cov(x, c) -= K C Cov(x, c)
  if (clone_) {
    const Eigen::Matrix<double, M, 6> C_cross = C * clone_->cross;
    const Eigen::Matrix<double, 6, M> K_c = llt.solve(C_cross).transpose();
    clone_->pose += K_c * innovation;
    clone_->pose[kEkfYaw] = WrapAngle(clone_->pose[kEkfYaw]);
    clone_->covariance -= K_c * C_cross;
    clone_->covariance = 0.5 * (clone_->covariance + clone_->covariance.transpose()).eval();
    clone_->cross -= K * C_cross;
  }

  x_ += K * innovation;
  x_[kEkfYaw] = WrapAngle(x_[kEkfYaw]);
  // Joseph form: stays symmetric and positive definite under rounding
  const EkfMatrix I_KC = EkfMatrix::Identity() - K * C;
  P_ = I_KC * P_ * I_KC.transpose() + K * R * K.transpose();

  summary.applied = true;
  summary.dof = M;
  summary.nis = nis;
  return summary;
}

EkfUpdateSummary Ekf::UpdateOdometry(const Eigen::Vector2d& v_omega, double T_s) {
  Eigen::Matrix<double, 2, kEkfStateDim> C = Eigen::Matrix<double, 2, kEkfStateDim>::Zero();
  C(0, kEkfV) = 1.0;
  C(1, kEkfOmega) = 1.0;
  const Eigen::Vector2d innovation = v_omega - C * x_;
  return LinearUpdate<2>(innovation, C, OdometryNoise(config_, v_omega, T_s));
}

EkfUpdateSummary Ekf::UpdateVisualPose(const Pose& T_map_body, double path_m, double turned_deg) {
  Eigen::Matrix<double, 6, kEkfStateDim> C = Eigen::Matrix<double, 6, kEkfStateDim>::Zero();
  C.leftCols<6>().setIdentity();
  Eigen::Matrix<double, 6, 1> y;
  y.head<3>() = T_map_body.translation();
  y.tail<3>() = RollPitchYaw(T_map_body.linear());
  Eigen::Matrix<double, 6, 1> innovation = y - C * x_;
  for (int i = 3; i < 6; ++i) innovation[i] = WrapAngle(innovation[i]);
  Eigen::Matrix<double, 6, 1> sigma;
  const double drift_m = config_.visual_drift_per_m * path_m;
  const double drift_deg = config_.visual_drift_deg_per_m * path_m +
                           config_.visual_drift_deg_per_deg * std::abs(turned_deg);
  sigma.head<3>().setConstant(std::hypot(config_.visual_position_sigma_m, drift_m));
  sigma.tail<3>().setConstant(std::hypot(config_.visual_angle_sigma_deg, drift_deg) * kRadPerDeg);
  const Eigen::Matrix<double, 6, 6> R = sigma.cwiseAbs2().asDiagonal();
  return LinearUpdate<6>(innovation, C, R, visual_max_nis_);
}

EkfUpdateSummary Ekf::UpdateAccelerometer(const Eigen::Vector3d& accel_body_mps2) {
  // only a reading of about 1 g points along the vertical
  if (!(std::abs(accel_body_mps2.norm() - config_.gravity_mps2) <= config_.accel_gate_mps2)) {
    return {};
  }
  Eigen::Matrix<double, 2, kEkfStateDim> C = Eigen::Matrix<double, 2, kEkfStateDim>::Zero();
  C(0, kEkfRoll) = 1.0;
  C(1, kEkfPitch) = 1.0;
  Eigen::Vector2d innovation = RollPitchFromAccelerometer(accel_body_mps2) - C * x_;
  for (int i = 0; i < 2; ++i) innovation[i] = WrapAngle(innovation[i]);
  const Eigen::Matrix2d R =
      Eigen::Matrix2d::Identity() * Square(config_.accel_tilt_sigma_deg * kRadPerDeg);
  return LinearUpdate<2>(innovation, C, R);
}

Pose Ekf::T_map_body() const {
  return PoseOfState(x_);
}

namespace {

// the pose of (X, Y, Z, roll, pitch, yaw)
Pose PoseOfPose6(const EkfPose& p) {
  Pose T = Pose::Identity();
  T.linear() = RotationFromRollPitchYaw(p.tail<3>());
  T.translation() = p.head<3>();
  return T;
}

// the pose graph's residual of the camera motion from (from, to) against the measurement
// T_meas: (R_from^T (p_to - p_from) - p_meas, Log(R_meas^T R_from^T R_to))
Eigen::Matrix<double, 6, 1> MotionResidual(const EkfPose& from,
                                           const EkfPose& to,
                                           const Pose& T_body_camera,
                                           const Pose& T_meas) {
  const Pose T_from_to =
      (PoseOfPose6(from) * T_body_camera).inverse() * (PoseOfPose6(to) * T_body_camera);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = T_from_to.translation() - T_meas.translation();
  const Eigen::AngleAxisd log(T_meas.linear().transpose() * T_from_to.linear());
  r.tail<3>() = log.angle() * log.axis();
  return r;
}

}  // namespace

EkfCameraMotion CameraMotionSinceClone(const Ekf& ekf, const Pose& T_body_camera) {
  RGBDLAB_CHECK(ekf.clone().has_value(), "CameraMotionSinceClone needs a clone");
  const EkfClone& clone = *ekf.clone();
  const EkfPose now = ekf.state().head<6>();
  EkfCameraMotion motion;
  motion.T_from_to =
      (PoseOfPose6(clone.pose) * T_body_camera).inverse() * (PoseOfPose6(now) * T_body_camera);

  // J = d residual / d (clone, now) by central differences
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, 6, 12> J;
  for (int i = 0; i < 12; ++i) {
    EkfPose from_plus = clone.pose, from_minus = clone.pose, to_plus = now, to_minus = now;
    if (i < 6) {
      from_plus[i] += kStep;
      from_minus[i] -= kStep;
    } else {
      to_plus[i - 6] += kStep;
      to_minus[i - 6] -= kStep;
    }
    J.col(i) = (MotionResidual(from_plus, to_plus, T_body_camera, motion.T_from_to) -
                MotionResidual(from_minus, to_minus, T_body_camera, motion.T_from_to)) /
               (2.0 * kStep);
  }
  // the joint covariance of (clone, pose now)
  Eigen::Matrix<double, 12, 12> sigma;
  sigma.topLeftCorner<6, 6>() = clone.covariance;
  sigma.bottomRightCorner<6, 6>() = ekf.covariance().topLeftCorner<6, 6>();
  sigma.topRightCorner<6, 6>() = clone.cross.topRows<6>().transpose();
  sigma.bottomLeftCorner<6, 6>() = clone.cross.topRows<6>();
  motion.covariance = J * sigma * J.transpose();
  motion.covariance = 0.5 * (motion.covariance + motion.covariance.transpose()).eval();
  return motion;
}

EkfState EkfStateError(const EkfState& estimate, const EkfState& truth) {
  EkfState error = estimate - truth;
  for (const int i : {kEkfRoll, kEkfPitch, kEkfYaw}) error[i] = WrapAngle(error[i]);
  return error;
}

Pose PoseOfState(const EkfState& x) {
  Pose T = Pose::Identity();
  T.linear() = RotationFromRollPitchYaw(x.segment<3>(kEkfRoll));
  T.translation() = x.head<3>();
  return T;
}

Eigen::Vector2d RollPitchFromAccelerometer(const Eigen::Vector3d& a) {
  return {std::atan2(a.y(), a.z()), std::atan2(-a.x(), std::hypot(a.y(), a.z()))};
}

Eigen::Vector2d VelocityFromOdometry(const Pose& T_odom_body_before,
                                     const Pose& T_odom_body_after,
                                     double T_s) {
  RGBDLAB_CHECK(T_s > 0.0, "VelocityFromOdometry needs a sample time > 0");
  // the planar increment: the change of yaw, and the chord in the earlier heading's axes
  const double yaw_before = RollPitchYaw(T_odom_body_before.linear())[2];
  const double delta_yaw = WrapAngle(RollPitchYaw(T_odom_body_after.linear())[2] - yaw_before);
  const Eigen::Vector3d chord = T_odom_body_after.translation() - T_odom_body_before.translation();
  // the chord points along the mean heading, yaw_before + delta_yaw / 2
  const double half = 0.5 * delta_yaw;
  const double along =
      chord.x() * std::cos(yaw_before + half) + chord.y() * std::sin(yaw_before + half);
  return {along / (T_s * Sinc(half)), delta_yaw / T_s};
}

}  // namespace rgbdlab::slam
