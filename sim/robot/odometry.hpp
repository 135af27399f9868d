#pragma once

/// Wheel encoders, odometry integrated from tick increments, and the 3DLM localizer.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/random.hpp"
#include "sim/robot/kinematics.hpp"
#include "sim/robot/robot_config.hpp"

namespace rgbdlab::sim {

/// An incremental encoder: the integer ticks of an unwrapped wheel angle [rad] (relative to the
/// chassis), floor(angle / 2 pi * ticks_per_rev).
std::int64_t EncoderTicks(double wheel_angle_rad, int ticks_per_rev);

/// The wheel geometry that the odometry believes, and its noise.
struct OdometryModel {
  bool omni = false;         ///< false: differential drive (2 wheels), true: three omni wheels.
  int ticks_per_rev = 1;     ///< Encoder resolution.
  Eigen::Vector3d radius_m;  ///< Believed radius per wheel [m].
  double baseline_m = 0.0;   ///< Believed separation (diff) or centre distance (omni) [m].
  double noise_m_per_sqrt_m = 0.0;  ///< Per-wheel random-walk noise [m / sqrt(m)].
};

/// The believed model of a robot config: nominal geometry times (1 + calibration error).
OdometryModel MakeOdometryModel(const RobotConfig& config);

/// Dead reckoning from encoder tick increments: each update converts the ticks since the last
/// update to wheel distances with the believed radii, adds per-wheel noise with variance
/// noise^2 * |distance|, and integrates the resulting body twist exactly (constant over the
/// update).
class WheelOdometry {
 public:
  /// `T_odom_body` starts at `start`; `seed` feeds the wheel noise.
  WheelOdometry(const OdometryModel& model, const Pose2& start, std::uint64_t seed);
  /// Integrates the ticks (2 or 3 used) read at this update.
  void Update(const std::array<std::int64_t, 3>& ticks);
  const Pose2& pose() const { return pose_; }

 private:
  OdometryModel model_;
  Pose2 pose_;
  Rng rng_;
  std::array<std::int64_t, 3> last_ticks_{0, 0, 0};
};

/// The 3DLM localizer (MMCL): every period a correction to the true pose with bounded Gaussian
/// error, odometry increments in between.
class Localizer {
 public:
  Localizer(const LocalizerConfig& config, std::uint64_t seed);
  /// Called every physics tick with the time, the true planar pose and the odometry pose.
  /// Corrects at t = 0, period, 2 period, ... (period rounded to whole nanoseconds).
  void Update(TimestampNs t_ns, const Pose2& truth, const Pose2& odom);
  /// The current estimate; empty before the first correction.
  const std::optional<Pose2>& pose() const { return pose_; }

 private:
  double TruncatedGaussian(double sigma);

  LocalizerConfig config_;
  Rng rng_;
  TimestampNs period_ns_;
  TimestampNs next_correction_ns_ = 0;
  std::optional<Pose2> pose_;
  Pose2 odom_at_correction_;
  Pose2 pose_at_correction_;
};

}  // namespace rgbdlab::sim
