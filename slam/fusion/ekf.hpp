#pragma once

/// The extended Kalman filter of paper 003 (sec. III-IV): the coordinated-turn motion model of
/// coordinated_turn.hpp predicts the state x = (X, Y, Z, roll, pitch, yaw, v, omega) over each
/// non-uniform sample time T_k, and linear measurements y_k = C x_k + e_k (eq. (7)) correct it:
/// wheel odometry (v, omega), the visual odometry's pose (X, Y, Z, roll, pitch, yaw) and the
/// Kinect accelerometer's tilt (roll, pitch). A measurement that could not be made is not applied.

#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/lie.hpp"
#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/fusion/coordinated_turn.hpp"

namespace rgbdlab::slam {

/// Parameters of Ekf: the process noise Q, the measurement noises R and the initial covariance.
///
/// Q is diagonal with independent random walks, Q_k = diag(q_i^2) T_k, so that it follows the
/// non-uniform sample times. The defaults come from the P3-DX robot that sim/robot models and from
/// the visual front end's measured error (README: corridor_walk ATE 0.0166 m, RPE at 1 s 13.4 mm
/// and 0.11 degrees).
struct EkfConfig {
  // process noise Q [unit / sqrt(s)]
  /// Planar position beyond the model (slip, wheel-floor creep) [m/sqrt(s)] (assumed). @pre >= 0.
  double position_sigma_m_per_sqrt_s = 0.005;
  /// Height: the chassis bobbing on its wheels and caster [m/sqrt(s)] (assumed). @pre >= 0.
  double z_sigma_m_per_sqrt_s = 0.002;
  /// Roll and pitch: the chassis rocking when it accelerates [deg/sqrt(s)] (assumed). @pre >= 0.
  double tilt_sigma_deg_per_sqrt_s = 0.2;
  /// Yaw beyond omega T [deg/sqrt(s)] (assumed). @pre >= 0.
  double yaw_sigma_deg_per_sqrt_s = 0.1;
  /// Speed: a change of the P3-DX's maximum acceleration in one second is one sigma
  /// [m/s/sqrt(s)] (sim/robot max_linear_accel_mps2 0.3, the ARIA default). @pre > 0.
  double v_sigma_mps_per_sqrt_s = 0.3;
  /// Yaw rate, likewise [deg/s/sqrt(s)] (sim/robot max_angular_accel_dps2 100, ARIA). @pre > 0.
  double omega_sigma_dps_per_sqrt_s = 100.0;

  // wheel odometry (v, omega): per-wheel distance errors of variance n^2 |d| (the encoder model of
  // sim/robot OdometryConfig) give Var(v) = n^2 (|d_l| + |d_r|) / (4 T^2),
  // Var(omega) = n^2 (|d_l| + |d_r|) / (b T)^2, plus a floor
  /// Per-wheel random-walk noise n [m/sqrt(m)] (sim/robot wheel_noise_m_per_sqrt_m). @pre >= 0.
  double odometry_wheel_noise_m_per_sqrt_m = 0.002;
  /// Wheel separation b [m] (P3-DX, sim/robot p3dx.wheel_separation_m). @pre > 0.
  double odometry_wheel_separation_m = 0.33;
  /// Speed floor: the mean speed over a 30 Hz interval differs from the speed at its end by up to
  /// 0.3 m/s^2 x 16.7 ms [m/s]. @pre > 0.
  double odometry_v_floor_sigma_mps = 0.005;
  /// Yaw-rate floor, likewise 100 deg/s^2 x 16.7 ms [deg/s]. @pre > 0.
  double odometry_omega_floor_sigma_dps = 1.7;

  // visual odometry pose (X, Y, Z, roll, pitch, yaw)
  /// Position [m] (the front end's ATE on corridor_walk, 0.0166 m). @pre > 0.
  double visual_position_sigma_m = 0.0166;
  /// Angles [deg] (its rotational RPE at 1 s, 0.11 degrees, times the ATE / RPE ratio of the
  /// position, 0.0166 / 0.0134). @pre > 0.
  double visual_angle_sigma_deg = 0.14;
  /// A visual odometry drifts: its pose's sigma grows with the path it has travelled since its
  /// map's origin (EkfMeasurements::visual_path_m), sigma^2 = sigma_0^2 + (drift path)^2; in
  /// position by this per metre [1] (ours: the front end's RPE at 1 s on corridor_walk, 13.4 mm
  /// over 0.8 m walked) ... @pre >= 0.
  double visual_drift_per_m = 0.017;
  /// ... in its angles by this per metre [deg/m] (ours: its 0.11 degrees over the same 0.8 m) ...
  /// @pre >= 0.
  double visual_drift_deg_per_m = 0.14;
  /// ... and by this per degree turned [1] (ours: 1 %, the rotation over-estimate the front end
  /// shows on the omni loop). @pre >= 0.
  double visual_drift_deg_per_deg = 0.01;
  /// A visual pose whose NIS exceeds this quantile of chi-square with 6 dof is left out: the
  /// front end failed without knowing it (ours: 0.999, a 22.5 gate). @pre in (0, 1].
  double visual_gate_probability = 0.999;

  // accelerometer tilt (roll, pitch)
  /// Roll and pitch from the accelerometer [deg] (the Kinect for Windows SDK's 1 degree accuracy
  /// of its accelerometer). @pre > 0.
  double accel_tilt_sigma_deg = 1.0;
  /// Gravity [m/s^2] (standard gravity, libfreenect's conversion). @pre > 0.
  double gravity_mps2 = 9.80665;
  /// A reading whose magnitude differs from gravity by more than this is not used: the sensor is
  /// accelerating and its direction is not the vertical [m/s^2]. @pre > 0.
  double accel_gate_mps2 = 0.5;

  // initial covariance (the robot starts at rest, at the map origin)
  double initial_position_sigma_m = 0.001;  ///< [m] @pre > 0.
  double initial_angle_sigma_deg = 0.1;     ///< [deg] roll, pitch and yaw. @pre > 0.
  double initial_v_sigma_mps = 0.05;        ///< [m/s] @pre > 0.
  double initial_omega_sigma_dps = 3.0;     ///< [deg/s] @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(position_sigma_m_per_sqrt_s));
    a->Visit(RGBDLAB_NVP(z_sigma_m_per_sqrt_s));
    a->Visit(RGBDLAB_NVP(tilt_sigma_deg_per_sqrt_s));
    a->Visit(RGBDLAB_NVP(yaw_sigma_deg_per_sqrt_s));
    a->Visit(RGBDLAB_NVP(v_sigma_mps_per_sqrt_s));
    a->Visit(RGBDLAB_NVP(omega_sigma_dps_per_sqrt_s));
    a->Visit(RGBDLAB_NVP(odometry_wheel_noise_m_per_sqrt_m));
    a->Visit(RGBDLAB_NVP(odometry_wheel_separation_m));
    a->Visit(RGBDLAB_NVP(odometry_v_floor_sigma_mps));
    a->Visit(RGBDLAB_NVP(odometry_omega_floor_sigma_dps));
    a->Visit(RGBDLAB_NVP(visual_position_sigma_m));
    a->Visit(RGBDLAB_NVP(visual_angle_sigma_deg));
    a->Visit(RGBDLAB_NVP(visual_drift_per_m));
    a->Visit(RGBDLAB_NVP(visual_drift_deg_per_m));
    a->Visit(RGBDLAB_NVP(visual_drift_deg_per_deg));
    a->Visit(RGBDLAB_NVP(visual_gate_probability));
    a->Visit(RGBDLAB_NVP(accel_tilt_sigma_deg));
    a->Visit(RGBDLAB_NVP(gravity_mps2));
    a->Visit(RGBDLAB_NVP(accel_gate_mps2));
    a->Visit(RGBDLAB_NVP(initial_position_sigma_m));
    a->Visit(RGBDLAB_NVP(initial_angle_sigma_deg));
    a->Visit(RGBDLAB_NVP(initial_v_sigma_mps));
    a->Visit(RGBDLAB_NVP(initial_omega_sigma_dps));
  }
};

/// Q_k of `config` over a sample time `T_s` (diagonal, proportional to T_s).
EkfMatrix ProcessNoise(const EkfConfig& config, double T_s);

/// R of a wheel-odometry measurement (v, omega) over `T_s` (see EkfConfig). @pre T_s > 0.
Eigen::Matrix2d OdometryNoise(const EkfConfig& config, const Eigen::Vector2d& v_omega, double T_s);

/// The initial covariance P_0 of `config` (diagonal).
EkfMatrix InitialCovariance(const EkfConfig& config);

/// The measurements available at one step. Each is optional: one that could not be made (no
/// odometry, a visual odometry that lost track, no accelerometer sample) is left empty.
struct EkfMeasurements {
  /// (v [m/s], omega [rad/s]) over the interval that ends at this step, from the wheel odometry
  /// (VelocityFromOdometry of two odometry.txt poses).
  std::optional<Eigen::Vector2d> odometry_v_omega;
  /// The body pose in the map frame from the visual odometry (z up).
  std::optional<Pose> T_map_body_visual;
  /// The path [m] and the turning [deg] of the visual odometry since its map's origin (its
  /// drift grows with them; 0: the sigmas of EkfConfig as they are).
  double visual_path_m = 0.0;
  double visual_turned_deg = 0.0;
  /// The accelerometer's specific force in the body's axes [m/s^2]
  /// (R_body_camera * SensorFrame::accel_camera_mps2).
  std::optional<Eigen::Vector3d> accel_body_mps2;
};

/// What one measurement update did.
struct EkfUpdateSummary {
  bool applied = false;  ///< False when the measurement was absent or gated out.
  bool gated = false;    ///< True when it was made but left out by the NIS gate.
  int dof = 0;           ///< Dimension of the measurement (0 when not applied).
  double nis = -1.0;     ///< nu^T S^-1 nu; -1 when not applied.
};

/// What one Step() did.
struct EkfStepSummary {
  double T_s = 0.0;  ///< The sample time T_k of the prediction [s].
  EkfUpdateSummary odometry;
  EkfUpdateSummary visual;
  EkfUpdateSummary accelerometer;
};

/// The pose part (X, Y, Z, roll, pitch, yaw) of an EkfState.
using EkfPose = Eigen::Matrix<double, 6, 1>;
using EkfPoseMatrix = Eigen::Matrix<double, 6, 6>;

/// A copy of the filter's pose at an earlier step (Ekf::ClonePose), with what a filter whose state
/// were (x, the copy) would hold of it.
struct EkfClone {
  TimestampNs stamp_ns = 0;                          ///< The step it was taken at.
  EkfPose pose = EkfPose::Zero();                    ///< Its estimate, updated since.
  EkfPoseMatrix covariance = EkfPoseMatrix::Zero();  ///< Its covariance.
  /// The cross-covariance of the state now and the copy, Cov(x, clone) (8 x 6).
  Eigen::Matrix<double, kEkfStateDim, 6> cross = Eigen::Matrix<double, kEkfStateDim, 6>::Zero();
};

/// The EKF. Holds the state estimate, its covariance and the time of the last step.
class Ekf {
 public:
  /// @throws std::exception if the config is invalid.
  explicit Ekf(const EkfConfig& config = {});

  /// Starts the filter at `stamp_ns` with state `x0` and covariance `P0`.
  void Initialize(TimestampNs stamp_ns, const EkfState& x0, const EkfMatrix& P0);
  /// Starts the filter at rest at `T_map_body` with InitialCovariance(config()).
  void Initialize(TimestampNs stamp_ns, const Pose& T_map_body);

  /// One filter step over T_k = stamp_ns - the last step's time: the wheel odometry's speed
  /// over that interval updates the state first (it is the speed the model applies over T_k),
  /// then the state is predicted to `stamp_ns`, and the visual pose, then the accelerometer,
  /// update it, each where present.
  /// @pre initialized() and stamp_ns >= the last step's time (aborts otherwise).
  EkfStepSummary Step(TimestampNs stamp_ns, const EkfMeasurements& measurements);
  /// The first part of Step(): the time step to `stamp_ns` with the wheel odometry's speed
  /// (when given) and the prediction; the other updates are the caller's. Same @pre as Step().
  EkfStepSummary Propagate(TimestampNs stamp_ns,
                           const std::optional<Eigen::Vector2d>& odometry_v_omega);

  /// Stochastic cloning (Roumeliotis and Burdick 2002): keeps a copy of the pose now, and from
  /// then on gives it the predictions and updates that a filter of the state (x, copy) would
  /// (the copy does not move; the updates correct it through its correlation with x), so that
  /// the motion since then has its proper covariance. Replaces the clone before.
  /// @pre initialized().
  void ClonePose();
  /// The clone, when ClonePose() was called since Initialize().
  const std::optional<EkfClone>& clone() const { return clone_; }

  /// x <- f(x), P <- F P F^T + Q over `T_s` (paper 003 eq. (3)). @pre T_s >= 0.
  void Predict(double T_s);
  /// Update with (v, omega) of the wheel odometry over the last `T_s` seconds. @pre T_s > 0.
  EkfUpdateSummary UpdateOdometry(const Eigen::Vector2d& v_omega, double T_s);
  /// Update with the visual odometry's body pose (the angle innovations wrapped), its noise
  /// grown by the drift over `path_m` [m] travelled and `turned_deg` [deg] turned.
  EkfUpdateSummary UpdateVisualPose(const Pose& T_map_body,
                                    double path_m = 0.0,
                                    double turned_deg = 0.0);
  /// Update with roll and pitch from an accelerometer reading in body axes; not applied when
  /// its magnitude is off gravity by more than accel_gate_mps2.
  EkfUpdateSummary UpdateAccelerometer(const Eigen::Vector3d& accel_body_mps2);

  bool initialized() const { return initialized_; }
  TimestampNs stamp_ns() const { return stamp_ns_; }
  const EkfState& state() const { return x_; }
  const EkfMatrix& covariance() const { return P_; }
  /// The state's pose, R_map_body = Rz(yaw) Ry(pitch) Rx(roll), t = (X, Y, Z).
  Pose T_map_body() const;
  const EkfConfig& config() const { return config_; }

 private:
  template <int M>
  EkfUpdateSummary LinearUpdate(const Eigen::Matrix<double, M, 1>& innovation,
                                const Eigen::Matrix<double, M, kEkfStateDim>& C,
                                const Eigen::Matrix<double, M, M>& R,
                                double max_nis = std::numeric_limits<double>::infinity());

  EkfConfig config_;
  bool initialized_ = false;
  TimestampNs stamp_ns_ = 0;
  EkfState x_ = EkfState::Zero();
  EkfMatrix P_ = EkfMatrix::Identity();
  double visual_max_nis_ = 0.0;  // the visual gate, from visual_gate_probability
  std::optional<EkfClone> clone_;
};

/// The motion of a camera (at T_body_camera on the body) from the pose of the filter's clone to
/// its pose now, with its covariance in PoseGraphEdge's residual coordinates: translation x y z
/// in the earlier camera's frame [m], then the rotation's angle-axis x y z [rad].
struct EkfCameraMotion {
  Pose T_from_to = Pose::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// The camera's motion since the clone of `ekf`, its covariance J Sigma J^T from the joint
/// covariance Sigma of (clone, pose now) and the Jacobian J of that residual with respect to both
/// poses (central differences: the residual chains two Euler-angle poses and a camera mount, and
/// a numerical J of it is shorter than the written-out one and as exact to 1e-8).
/// @pre ekf.clone() is set (aborts otherwise).
EkfCameraMotion CameraMotionSinceClone(const Ekf& ekf, const Pose& T_body_camera);

/// The estimation error of an EKF state against the truth, estimate - truth, with the angle
/// differences (roll, pitch, yaw) wrapped to [-pi, pi).
EkfState EkfStateError(const EkfState& estimate, const EkfState& truth);

/// The pose of state `x`: rotation from its roll, pitch, yaw, translation (X, Y, Z).
Pose PoseOfState(const EkfState& x);

/// (roll, pitch) [rad] of a body whose accelerometer, at rest, reads `accel_body_mps2` in body
/// axes: the reading is R_map_body^T (0, 0, g) = g (-sin pitch, cos pitch sin roll,
/// cos pitch cos roll), so roll = atan2(a_y, a_z), pitch = atan2(-a_x, sqrt(a_y^2 + a_z^2)).
Eigen::Vector2d RollPitchFromAccelerometer(const Eigen::Vector3d& accel_body_mps2);

/// (v [m/s], omega [rad/s]) of the body between two wheel-odometry poses `T_s` apart, assuming a
/// constant twist (the coordinated turn): omega = delta yaw / T, and v from the planar chord,
/// |chord| = v T sinc(omega T / 2) along the mean heading, signed by the direction of travel.
/// Roll, pitch and height changes are ignored (odometry.txt poses are planar). @pre T_s > 0.
Eigen::Vector2d VelocityFromOdometry(const Pose& T_odom_body_before,
                                     const Pose& T_odom_body_after,
                                     double T_s);

}  // namespace rgbdlab::slam
