#pragma once

/// Configuration of the simulated robots (sim/robot/): the P3-DX differential drive of 3DLM
/// (paper 001) and the three-omni-wheel robot of paper 000, their path, wheel odometry and the
/// emulated laser localizer. One `RobotConfig` is the `robot:` key of a scenario file.
///
/// Frames: `body` is the robot base, x forward, y left, z up, with its origin on the floor under
/// the wheel axle (P3-DX) or under the centre of the wheel triangle (omni). `kinect` is the IR
/// camera optical frame (z forward, x right, y down). `odom` is the wheel-odometry frame, equal to
/// the world frame at t = 0; `map` is the localizer's map frame, equal to the world frame.

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::sim {

/// R_body_kinect of a level, forward-looking Kinect: columns are the kinect x, y, z axes in body
/// coordinates, (0,-1,0), (0,0,-1), (1,0,0); this is T_K^R of 3DLM Fig. 4.7.
inline Eigen::Matrix3d LevelKinectRotation() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

/// A level Kinect mount at `xyz_m` in the body frame.
inline Pose LevelKinectMount(const Eigen::Vector3d& xyz_m) {
  Pose T = Pose::Identity();
  T.linear() = LevelKinectRotation();
  T.translation() = xyz_m;
  return T;
}

/// One waypoint of a robot path, in the world frame.
struct Waypoint {
  double x_m = 0.0;  ///< [m] world x.
  double y_m = 0.0;  ///< [m] world y.
  /// How the robot changes direction here: "spot" stops and turns on the spot; "arc" drives
  /// through on a circular fillet of `arc_radius_m` tangent to both legs (it stays on the inner
  /// side of the corner by at most arc_radius_m * (1 / cos(turn / 2) - 1)).
  std::string turn = "spot";
  double arc_radius_m = 0.5;  ///< [m] fillet radius for turn = "arc". @pre > 0.
  /// When true the robot stops here and turns on the spot to `yaw_deg` (start pose on the first
  /// waypoint) before going on. @pre turn == "spot".
  bool use_yaw = false;
  double yaw_deg = 0.0;  ///< [deg] world yaw for use_yaw, counter-clockwise from +x.

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(x_m));
    a->Visit(RGBDLAB_NVP(y_m));
    a->Visit(RGBDLAB_NVP(turn));
    a->Visit(RGBDLAB_NVP(arc_radius_m));
    a->Visit(RGBDLAB_NVP(use_yaw));
    a->Visit(RGBDLAB_NVP(yaw_deg));
  }
};

/// The Pioneer 3-DX: chassis, two motorised wheels on hinge motors, a free rear caster. Numbers
/// from the datasheet of 3DLM appendix A.2 unless marked "assumed".
struct P3dxConfig {
  double wheel_radius_m = 0.0975;    ///< [m] 19.5 cm diameter tyres (A.2). @pre > 0.
  double wheel_width_m = 0.048;      ///< [m] 4.8 cm wide (A.2). @pre > 0.
  double wheel_separation_m = 0.33;  ///< [m] between the tyre centres (about 33 cm). @pre > 0.
  double wheel_mass_kg = 0.5;        ///< [kg] each (assumed). @pre > 0.
  double chassis_mass_kg = 7.8;      ///< [kg] with battery; 9 kg robot in all (A.2). @pre > 0.
  double caster_radius_m = 0.0375;   ///< [m] 7.5 cm rear caster (A.2). @pre > 0.
  double caster_x_m = -0.2;          ///< [m] caster centre behind the axle (assumed). @pre < 0.
  double com_x_m = -0.04;            ///< [m] chassis centre of mass ahead of the axle (assumed).
  double com_z_m = 0.14;             ///< [m] chassis centre of mass above the floor (assumed).
  double length_m = 0.485;           ///< [m] collision box length (A.2). @pre > 0.
  double width_m = 0.381;            ///< [m] collision box width, tyres included (A.2). @pre > 0.
  double height_m = 0.237;           ///< [m] top of the body above the floor (A.2).
  double clearance_m = 0.05;         ///< [m] bottom of the body above the floor (A.2).
  double box_x_m = -0.05;            ///< [m] collision box centre relative to the axle (assumed).
  double wheel_friction = 1.0;       ///< Tyre-floor Coulomb friction coefficient. @pre >= 0.
  double max_wheel_torque_nm = 3.0;  ///< [N m] hinge motor torque limit per wheel (assumed).
  int ticks_per_rev = 313657;        ///< Encoder ticks per wheel revolution (A.2). @pre >= 1.
  /// Kinect mount: T_K^R of 3DLM Fig. 4.7 (origins coincide in the plane), on top of the body
  /// (height assumed: 23.7 cm body plus the Kinect's base).
  Pose T_body_kinect = LevelKinectMount({0.0, 0.0, 0.30});

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(wheel_radius_m));
    a->Visit(RGBDLAB_NVP(wheel_width_m));
    a->Visit(RGBDLAB_NVP(wheel_separation_m));
    a->Visit(RGBDLAB_NVP(wheel_mass_kg));
    a->Visit(RGBDLAB_NVP(chassis_mass_kg));
    a->Visit(RGBDLAB_NVP(caster_radius_m));
    a->Visit(RGBDLAB_NVP(caster_x_m));
    a->Visit(RGBDLAB_NVP(com_x_m));
    a->Visit(RGBDLAB_NVP(com_z_m));
    a->Visit(RGBDLAB_NVP(length_m));
    a->Visit(RGBDLAB_NVP(width_m));
    a->Visit(RGBDLAB_NVP(height_m));
    a->Visit(RGBDLAB_NVP(clearance_m));
    a->Visit(RGBDLAB_NVP(box_x_m));
    a->Visit(RGBDLAB_NVP(wheel_friction));
    a->Visit(RGBDLAB_NVP(max_wheel_torque_nm));
    a->Visit(RGBDLAB_NVP(ticks_per_rev));
    a->Visit(RGBDLAB_NVP(T_body_kinect));
  }
};

/// The three-omni-wheel robot of paper 000: wheels at 0, 120 and 240 deg around the centre.
/// It is a kinematic base (the commanded twist is integrated exactly, walls stop it), and wheel
/// slip lives in the odometry noise model; see sim/robot/README.md for why.
struct OmniConfig {
  double wheel_radius_m = 0.05;   ///< [m] omni wheel radius (assumed). @pre > 0.
  double wheel_distance_m = 0.2;  ///< [m] centre to wheel contact (assumed). @pre > 0.
  double body_radius_m = 0.25;    ///< [m] cylinder used against walls (assumed). @pre > 0.
  double body_height_m = 0.30;    ///< [m] top of the cylinder above the floor. @pre > 0.03.
  int ticks_per_rev = 2000;       ///< Encoder ticks per wheel revolution (assumed). @pre >= 1.
  /// Kinect 33 cm above the floor (paper 000, Experiment III), level, at the centre.
  Pose T_body_kinect = LevelKinectMount({0.0, 0.0, 0.33});

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(wheel_radius_m));
    a->Visit(RGBDLAB_NVP(wheel_distance_m));
    a->Visit(RGBDLAB_NVP(body_radius_m));
    a->Visit(RGBDLAB_NVP(body_height_m));
    a->Visit(RGBDLAB_NVP(ticks_per_rev));
    a->Visit(RGBDLAB_NVP(T_body_kinect));
  }
};

/// The path follower's tracking gains and stop rules.
struct FollowerConfig {
  /// Which pose the follower feeds back: "truth" (perfect navigation) or "estimate" (the
  /// localizer when enabled, else odometry, as the real robot navigates).
  std::string feedback = "truth";
  double k_along_per_s = 1.5;       ///< [1/s] along-track position gain. @pre >= 0.
  double k_cross_per_m2 = 6.0;      ///< [1/m^2] cross-track gain (Kanayama). @pre >= 0.
  double k_yaw_per_s = 3.0;         ///< [1/s] heading gain. @pre >= 0.
  double goal_tolerance_m = 0.05;   ///< [m] end of path reached within this. @pre > 0.
  double goal_tolerance_deg = 3.0;  ///< [deg] and this heading error. @pre > 0.
  double timeout_s = 30.0;          ///< [s] after the reference ends, give up (path not completed).

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(feedback));
    a->Visit(RGBDLAB_NVP(k_along_per_s));
    a->Visit(RGBDLAB_NVP(k_cross_per_m2));
    a->Visit(RGBDLAB_NVP(k_yaw_per_s));
    a->Visit(RGBDLAB_NVP(goal_tolerance_m));
    a->Visit(RGBDLAB_NVP(goal_tolerance_deg));
    a->Visit(RGBDLAB_NVP(timeout_s));
  }
};

/// Wheel odometry from encoder tick increments.
struct OdometryConfig {
  /// Relative error of the wheel radius the odometry believes, per wheel (P3-DX: left, right,
  /// unused; omni: wheels at 0, 120, 240 deg): r_believed = r_true * (1 + error).
  Eigen::Vector3d wheel_radius_error{0.0, 0.0, 0.0};
  /// Relative error of the believed wheel separation (P3-DX) or centre-to-wheel distance (omni).
  double baseline_error = 0.0;
  /// [m / sqrt(m)] per-wheel random-walk noise: the std of a wheel's distance error grows with
  /// the square root of the distance it rolled (assumed). @pre >= 0.
  double wheel_noise_m_per_sqrt_m = 0.002;
  int seed_stream = 11;  ///< Stream id mixed with the run seed (DeriveSeed). @pre >= 0.

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(wheel_radius_error));
    a->Visit(RGBDLAB_NVP(baseline_error));
    a->Visit(RGBDLAB_NVP(wheel_noise_m_per_sqrt_m));
    a->Visit(RGBDLAB_NVP(seed_stream));
  }
};

/// The laser localizer of 3DLM (MMCL, paper 001 sec. 2.2.3): odometry between corrections, and
/// every `period_s` a correction to the true pose plus bounded Gaussian error.
struct LocalizerConfig {
  bool enabled = true;
  double period_s = 1.5;       ///< [s] correction period (paper 001 sec. 2.2.3). @pre > 0.
  double sigma_xy_m = 0.03;    ///< [m] std of x and y error at a correction (assumed). @pre >= 0.
  double sigma_yaw_deg = 1.0;  ///< [deg] std of yaw error at a correction (assumed). @pre >= 0.
  double bound_sigma = 3.0;    ///< Errors are truncated at this many sigma. @pre > 0.
  int seed_stream = 12;        ///< Stream id mixed with the run seed (DeriveSeed). @pre >= 0.

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(period_s));
    a->Visit(RGBDLAB_NVP(sigma_xy_m));
    a->Visit(RGBDLAB_NVP(sigma_yaw_deg));
    a->Visit(RGBDLAB_NVP(bound_sigma));
    a->Visit(RGBDLAB_NVP(seed_stream));
  }
};

/// A simulated robot: its type, motion limits, path, odometry and localizer.
struct RobotConfig {
  std::string type = "p3dx";  ///< "p3dx" (Bullet rigid bodies) or "omni" (kinematic base).
  /// [m/s] cruise speed of the path follower and the speed limit (v_Rovmax of 3DLM Table 5.1;
  /// P3-DX datasheet max 1.4 m/s, A.2). @pre > 0, <= 1.4 for p3dx.
  double max_linear_mps = 1.4;
  /// [deg/s] turn rate of the follower and the limit (v_Rotmax of 3DLM Table 5.1; datasheet max
  /// 300 deg/s, A.2). @pre > 0, <= 300 for p3dx.
  double max_angular_dps = 300.0;
  double max_linear_accel_mps2 = 0.3;     ///< [m/s^2] ARIA default TransAccel. @pre > 0.
  double max_angular_accel_dps2 = 100.0;  ///< [deg/s^2] ARIA default RotAccel. @pre > 0.
  /// [Hz] physics rate; one tick is 1e9 / physics_hz ns on an integer clock. @pre 10..10000.
  int physics_hz = 240;
  double floor_z_m = 0.0;  ///< [m] height of the floor; floor triangles there become a plane.
  /// [deg] omega_k of 3DLM Fig. 4.11: rotation of the Kinect about its x axis on top of the
  /// mount (positive looks up).
  double kinect_tilt_deg = 0.0;
  /// At least two waypoints; the robot starts on the first (default: 1 m straight ahead).
  std::vector<Waypoint> path{Waypoint{}, Waypoint{.x_m = 1.0}};
  FollowerConfig follower;
  P3dxConfig p3dx;  ///< Used when type == "p3dx".
  OmniConfig omni;  ///< Used when type == "omni".
  OdometryConfig odometry;
  LocalizerConfig localizer;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(type));
    a->Visit(RGBDLAB_NVP(max_linear_mps));
    a->Visit(RGBDLAB_NVP(max_angular_dps));
    a->Visit(RGBDLAB_NVP(max_linear_accel_mps2));
    a->Visit(RGBDLAB_NVP(max_angular_accel_dps2));
    a->Visit(RGBDLAB_NVP(physics_hz));
    a->Visit(RGBDLAB_NVP(floor_z_m));
    a->Visit(RGBDLAB_NVP(kinect_tilt_deg));
    a->Visit(RGBDLAB_NVP(path));
    a->Visit(RGBDLAB_NVP(follower));
    a->Visit(RGBDLAB_NVP(p3dx));
    a->Visit(RGBDLAB_NVP(omni));
    a->Visit(RGBDLAB_NVP(odometry));
    a->Visit(RGBDLAB_NVP(localizer));
  }
};

/// The effective Kinect mount of a config: the type's mount times the tilt of 3DLM Fig. 4.11,
/// T_body_kinect = T_body_mount * T_offset(omega_k).
Pose KinectMount(const RobotConfig& config);

}  // namespace rgbdlab::sim
