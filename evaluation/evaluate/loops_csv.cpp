#include "evaluation/evaluate/loops_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/csv_fields.hpp"

namespace rgbdlab::eval {
namespace {

using csv::Fail;
using csv::ParseDouble;
using csv::ParseIndex;
using csv::ParseInt;
using csv::SplitFields;

constexpr size_t kColumns = 16;
constexpr const char* kPoseColumns[] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};

TimestampNs ParseStamp(const std::string& text,
                       const char* column,
                       const std::string& where,
                       int line) {
  TimestampNs stamp_ns = 0;
  if (!io::ParseSecondsToNs(text, &stamp_ns)) {
    Fail(where, line, std::string(column) + " \"" + text + "\" is not a decimal number of seconds");
  }
  return stamp_ns;
}

}  // namespace

std::vector<LoopRow> ParseLoopsCsv(const std::string& text, const std::string& where) {
  std::vector<LoopRow> rows;
  bool header_seen = false;
  csv::ForEachLine(text, [&](int line_number, const std::string& line) {
    // the header names the columns in INTERFACE.md's order
    if (!header_seen) {
      if (line != kLoopsCsvHeader) {
        Fail(where, line_number, std::string("expected the header \"") + kLoopsCsvHeader + "\"");
      }
      header_seen = true;
      return;
    }

    // one closure per row
    const std::vector<std::string> fields = csv::SplitRecord(line, kColumns, where, line_number);
    LoopRow row;
    row.from_stamp_ns = ParseStamp(fields[0], "from_timestamp", where, line_number);
    row.to_stamp_ns = ParseStamp(fields[1], "to_timestamp", where, line_number);
    row.from_frame = ParseIndex(fields[2], "from_frame", where, line_number);
    row.to_frame = ParseIndex(fields[3], "to_frame", where, line_number);

    // the estimate T_from_to, TUM order: t, then q
    double pose[7];
    for (size_t i = 0; i < 7; ++i) {
      pose[i] = ParseDouble(fields[4 + i], kPoseColumns[i], where, line_number);
      if (!std::isfinite(pose[i])) {
        Fail(where,
             line_number,
             std::string(kPoseColumns[i]) + " \"" + fields[4 + i] + "\" is not finite");
      }
    }
    const Eigen::Quaterniond q(pose[6], pose[3], pose[4], pose[5]);
    if (q.norm() < 1e-6) Fail(where, line_number, "quaternion has zero length");
    row.T_from_to = Pose::Identity();
    row.T_from_to.linear() = q.normalized().toRotationMatrix();
    row.T_from_to.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);

    // the fit and the verdict
    row.feature_inliers = ParseInt(fields[11], "feature_inliers", where, line_number);
    row.overlap = ParseDouble(fields[12], "overlap", where, line_number);
    row.rmse_m = ParseDouble(fields[13], "rmse_m", where, line_number);
    if (fields[14] != "accepted" && fields[14] != "rejected") {
      Fail(where, line_number, "verdict \"" + fields[14] + "\" is not one of accepted, rejected");
    }
    row.accepted = fields[14] == "accepted";
    row.reason = fields[15];
    rows.push_back(std::move(row));
  });
  if (!header_seen) throw std::invalid_argument(where + ": empty file, expected a header line");
  return rows;
}

std::vector<LoopRow> ReadLoopsCsv(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  return ParseLoopsCsv(io::ReadTextFile(path), path);
}

std::optional<std::string> LoopClosureCheckConfig::Validate() const {
  if (!(max_translation_error_m > 0.0)) {
    return "LoopClosureCheckConfig::max_translation_error_m must be > 0";
  }
  if (!(max_rotation_error_deg > 0.0)) {
    return "LoopClosureCheckConfig::max_rotation_error_deg must be > 0";
  }
  return std::nullopt;
}

LoopClosureStats ComputeLoopClosureStats(const std::vector<LoopRow>& rows,
                                         const Trajectory& truth,
                                         const AteConfig& association,
                                         const LoopClosureCheckConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (const auto error = association.Validate()) throw std::invalid_argument(*error);

  // the verdicts
  LoopClosureStats stats;
  for (const LoopRow& row : rows) ++(row.accepted ? stats.accepted : stats.rejected);
  if (truth.empty()) {
    stats.message = "the dataset has no ground truth: false closures are not counted";
    return stats;
  }

  // each accepted estimate against the truth's relative pose
  int false_closures = 0;
  for (const LoopRow& row : rows) {
    if (!row.accepted) continue;
    const Pose* T_world_from = PoseNearestInTime(truth, row.from_stamp_ns, association);
    const Pose* T_world_to = PoseNearestInTime(truth, row.to_stamp_ns, association);
    if (T_world_from == nullptr || T_world_to == nullptr) {
      stats.message =
          "no ground truth pose within max_difference_s of the closure at " +
          io::FormatNsAsSeconds(T_world_from == nullptr ? row.from_stamp_ns : row.to_stamp_ns) +
          ": false closures are not counted";
      stats.translation_errors_m.clear();
      stats.rotation_errors_deg.clear();
      return stats;
    }
    const Pose T_from_to_true = T_world_from->inverse() * *T_world_to;
    const Pose error = T_from_to_true.inverse() * row.T_from_to;
    const double translation_m = error.translation().norm();
    const double rotation_deg =
        Eigen::AngleAxisd(error.linear()).angle() * 180.0 / std::numbers::pi;
    stats.translation_errors_m.push_back(translation_m);
    stats.rotation_errors_deg.push_back(rotation_deg);
    if (translation_m > config.max_translation_error_m ||
        rotation_deg > config.max_rotation_error_deg) {
      ++false_closures;
    }
  }
  stats.false_closures = false_closures;
  return stats;
}

}  // namespace rgbdlab::eval
