#pragma once

/// Instantaneous-speed statistics of 3DLM Tables 5.10 and 5.13, at the acquisition times.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rgbdlab::sim {

/// What meta.json records about the robot's speed at the kept frames. A statistic over zero
/// samples is NaN (write it as null).
struct SpeedStats {
  int samples = 0;                         ///< Number of speed samples.
  double linear_mean_mps = 0.0;            ///< [m/s] mean of |v| (3DLM Table 5.13 "Mean").
  double linear_std_mps = 0.0;             ///< [m/s] population std of |v| (Table 5.13).
  double linear_above_half_max_pct = 0.0;  ///< [%] of samples with |v| > v_max / 2 (Table 5.13).
  double angular_mean_dps = 0.0;           ///< [deg/s] mean of |omega| (Table 5.10 "Mean").
  double angular_std_dps = 0.0;            ///< [deg/s] population std of |omega| (Table 5.10).
  double angular_above_10dps_pct = 0.0;    ///< [%] of samples with |omega| > 10 deg/s (Table 5.10).
};

/// Computes the statistics from speed samples (linear [m/s], angular [rad/s]) as returned by
/// RobotRig::body_speed(), with `max_linear_mps` the configured v_Rovmax (NaN when there is
/// none, which makes linear_above_half_max_pct NaN).
SpeedStats ComputeSpeedStats(const std::vector<Eigen::Vector2d>& speeds, double max_linear_mps);

}  // namespace rgbdlab::sim
