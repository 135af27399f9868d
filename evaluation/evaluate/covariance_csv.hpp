#pragma once

/// RESULT/covariance.csv (INTERFACE.md): the EKF of the ekf_* pipelines after each frame (its
/// state, the 8 variances, the pose block of its covariance, the NIS of each update), and the
/// "fusion" statistics of metrics.json drawn from it: NEES against the truth, mean NIS, and the
/// 95 % chi-square bounds that a consistent filter's averages stay within.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/consistency.hpp"
#include "core/types.hpp"
#include "evaluation/metrics/ate.hpp"

namespace rgbdlab::eval {

/// One row of covariance.csv. The state is (X, Y, Z [m], roll, pitch, yaw [rad], v [m/s],
/// omega [rad/s]) of the body in the filter's map frame (the body frame of the first frame).
struct CovarianceRow {
  TimestampNs stamp_ns = 0;
  Eigen::Matrix<double, 8, 1> state = Eigen::Matrix<double, 8, 1>::Zero();
  Eigen::Matrix<double, 8, 1> variance = Eigen::Matrix<double, 8, 1>::Zero();  ///< P's diagonal.
  /// The covariance of (X, Y, Z, roll, pitch, yaw), symmetric.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double nis_odometry = -1.0;       ///< NIS of the wheel-odometry update; -1 when not applied.
  double nis_visual = -1.0;         ///< ... of the visual pose (6 dof) ...
  double nis_accelerometer = -1.0;  ///< ... of the accelerometer tilt (2 dof).
};

/// The header line of covariance.csv: timestamp, the state, var_* of the 8 states, p_a_b of the
/// pose block's upper triangle (a, b in x y z roll pitch yaw), then nis_odometry, nis_visual,
/// nis_accelerometer.
std::string CovarianceCsvHeader();

/// The text of a covariance.csv: the header and one line per row.
std::string FormatCovarianceCsv(const std::vector<CovarianceRow>& rows);

/// Parses the text of a covariance.csv; `where` (the path) prefixes every error message.
/// @throws std::exception naming `where` and the line for a wrong header, a row without the
///         header's 41 fields, or a field that does not parse.
std::vector<CovarianceRow> ParseCovarianceCsv(const std::string& text, const std::string& where);

/// Reads covariance.csv. @throws std::exception naming the path when it is missing or malformed.
std::vector<CovarianceRow> ReadCovarianceCsv(const std::string& path);

/// The mean of one kind of chi-square statistic and the bounds of a consistent filter.
struct ChiSquareMean {
  double mean = 0.0;
  int samples = 0;         ///< Values averaged (0: none; then mean and bounds are meaningless).
  int dof = 0;             ///< Degrees of freedom of each value.
  ChiSquareBounds bounds;  ///< 95 % two-sided bounds of the mean of `samples` values.
};

/// The consistency of the filter of covariance.csv.
struct FusionStats {
  int frames = 0;  ///< Rows.
  /// NEES of the pose (X, Y, Z, roll, pitch, yaw; 6 dof) against the truth; empty without truth
  /// (see `message`).
  std::optional<ChiSquareMean> nees;
  std::string message;              ///< Why `nees` is empty, or "".
  ChiSquareMean nis_odometry;       ///< 2 dof.
  ChiSquareMean nis_visual;         ///< 6 dof.
  ChiSquareMean nis_accelerometer;  ///< 2 dof.
  /// Every applied update together, per degree of freedom: the sum of the NIS over the sum of
  /// their dof (1 for a consistent filter), with the bounds of that sum (dof 1, samples = the
  /// summed dof).
  ChiSquareMean nis_per_dof;
  /// Share of the frames after the first whose visual pose was applied [1]: the rest are the
  /// frames where vision failed (or was not used).
  double visual_share = 0.0;
};

/// The statistics of `rows` against `truth_body` (T_world_body of the robot's body, as
/// groundtruth_base.txt holds it; empty for a dataset without it): the filter's map is the body
/// frame of its first row, so the true state of row k is T_world_body(t_0)^-1 T_world_body(t_k),
/// each truth pose the one nearest in time within `association`'s max_difference_s; the pose
/// error is estimate - truth with the angles wrapped, its NEES e^T P_pose^-1 e.
/// `nees` is empty when `truth_body` is empty or has no pose for some row.
FusionStats ComputeFusionStats(const std::vector<CovarianceRow>& rows,
                               const Trajectory& truth_body,
                               const AteConfig& association = {});

}  // namespace rgbdlab::eval
