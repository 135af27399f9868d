#pragma once

/// RESULT/loops.csv (INTERFACE.md): one row per loop closure a back end tried, with its estimate
/// and verdict, and the "loop_closures" statistics of metrics.json drawn from it: how many were
/// accepted and rejected, and how many of the accepted ones the truth contradicts.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "evaluation/metrics/ate.hpp"

namespace rgbdlab::eval {

/// The header line loops.csv must start with.
inline constexpr const char* kLoopsCsvHeader =
    "from_timestamp,to_timestamp,from_frame,to_frame,tx,ty,tz,qx,qy,qz,qw,feature_inliers,"
    "overlap,rmse_m,verdict,reason";

/// One row of loops.csv: a closure between an older ("from") and a newer ("to") keyframe.
/// Numbers the back end did not compute are -1.
struct LoopRow {
  TimestampNs from_stamp_ns = 0;  ///< Sensor stamp of the older keyframe [ns].
  TimestampNs to_stamp_ns = 0;    ///< ... of the newer one [ns].
  std::uint64_t from_frame = 0;   ///< SensorFrame::index of the older keyframe.
  std::uint64_t to_frame = 0;     ///< ... of the newer one.
  /// The estimate: the newer keyframe camera's pose in the older keyframe camera's frame
  /// (quaternion normalised).
  Pose T_from_to = Pose::Identity();
  int feature_inliers = -1;  ///< RANSAC inliers of the feature match [1].
  double overlap = -1.0;     ///< Share of the ICP's points with a pair [1].
  double rmse_m = -1.0;      ///< RMS distance of those pairs [m].
  bool accepted = false;     ///< The verdict: accepted (true) or rejected.
  std::string reason;        ///< Why it was rejected ("" when accepted).
};

/// Parses the text of a loops.csv; `where` (the path) prefixes every error message.
/// @throws std::exception naming `where` and the line for a wrong header, a row without the
///         header's 16 fields, a stamp or number that does not parse, a non-finite pose value, a
///         zero quaternion or a verdict other than accepted | rejected.
std::vector<LoopRow> ParseLoopsCsv(const std::string& text, const std::string& where);

/// Reads loops.csv. @throws std::exception naming the path when it is missing or malformed.
std::vector<LoopRow> ReadLoopsCsv(const std::string& path);

/// When an accepted closure is false (ComputeLoopClosureStats()).
struct LoopClosureCheckConfig {
  /// An accepted closure whose translation differs from the true relative pose's by more than
  /// this is false [m] (ours). @pre > 0.
  double max_translation_error_m = 0.10;
  /// ... or whose rotation differs from it by more than this angle [deg] (ours). @pre > 0.
  double max_rotation_error_deg = 5.0;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(max_translation_error_m));
    a->Visit(RGBDLAB_NVP(max_rotation_error_deg));
  }
};

/// The closures of loops.csv, counted and checked against the truth.
struct LoopClosureStats {
  int accepted = 0;  ///< Rows accepted.
  int rejected = 0;  ///< Rows rejected.
  /// Accepted rows whose estimate differs from the true relative pose by more than the
  /// LoopClosureCheckConfig bounds; empty when some accepted row has no truth (see `message`).
  std::optional<int> false_closures;
  std::string message;  ///< Why `false_closures` is empty, or "".
  /// Per accepted row, in file order, the translation [m] and rotation [deg] error of the
  /// estimate against the truth; empty with `false_closures`.
  std::vector<double> translation_errors_m;
  std::vector<double> rotation_errors_deg;
};

/// Counts `rows` and checks each accepted one against `truth` (T_world_camera of the camera the
/// estimate is of, as groundtruth.txt holds it): its true relative pose is T_world_from^-1
/// T_world_to, with each keyframe's truth pose the one nearest in time to its stamp plus
/// `association.offset_s`, within `association.max_difference_s` (exclusive, as the ATE pairs
/// poses; an exact stamp always matches). The error is E = T_true^-1 T_estimate; a closure is
/// false when |t(E)| > max_translation_error_m or angle(E) > max_rotation_error_deg.
/// `false_closures` is empty when `truth` is empty (a dataset without ground truth) or when an
/// accepted row's stamps have no truth pose.
/// @throws std::exception for an invalid config.
LoopClosureStats ComputeLoopClosureStats(const std::vector<LoopRow>& rows,
                                         const Trajectory& truth,
                                         const AteConfig& association = {},
                                         const LoopClosureCheckConfig& config = {});

}  // namespace rgbdlab::eval
