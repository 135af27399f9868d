#include "evaluation/evaluate/covariance_csv.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/lie.hpp"
#include "evaluation/evaluate/csv_fields.hpp"

namespace rgbdlab::eval {
namespace {

constexpr const char* kStateNames[] = {"x", "y", "z", "roll", "pitch", "yaw", "v", "omega"};
constexpr size_t kColumns = 1 + 8 + 8 + 21 + 3;

double Wrap(double angle_rad) {
  return std::remainder(angle_rad, 2.0 * std::numbers::pi);
}

// the mean of the non-negative values of `values` (a -1 is an update not applied)
ChiSquareMean MeanOf(const std::vector<double>& values, int dof) {
  ChiSquareMean out;
  out.dof = dof;
  double sum = 0.0;
  for (const double v : values) {
    if (v < 0.0) continue;
    sum += v;
    ++out.samples;
  }
  if (out.samples == 0) return out;
  out.mean = sum / out.samples;
  out.bounds = AverageChiSquareBounds(dof, out.samples);
  return out;
}

}  // namespace

std::string CovarianceCsvHeader() {
  std::string header = "timestamp";
  for (const char* name : kStateNames) header += std::string(",") + name;
  for (const char* name : kStateNames) header += std::string(",var_") + name;
  for (int a = 0; a < 6; ++a) {
    for (int b = a; b < 6; ++b) {
      header += std::string(",p_") + kStateNames[a] + "_" + kStateNames[b];
    }
  }
  return header + ",nis_odometry,nis_visual,nis_accelerometer";
}

std::string FormatCovarianceCsv(const std::vector<CovarianceRow>& rows) {
  std::string text = CovarianceCsvHeader() + "\n";
  char number[32];
  const auto append = [&](double value) {
    std::snprintf(number, sizeof(number), ",%.9g", value);
    text += number;
  };
  for (const CovarianceRow& row : rows) {
    text += io::FormatNsAsSeconds(row.stamp_ns);
    for (int i = 0; i < 8; ++i) append(row.state[i]);
    for (int i = 0; i < 8; ++i) append(row.variance[i]);
    for (int a = 0; a < 6; ++a) {
      for (int b = a; b < 6; ++b) append(row.pose_covariance(a, b));
    }
    append(row.nis_odometry);
    append(row.nis_visual);
    append(row.nis_accelerometer);
    text += "\n";
  }
  return text;
}

std::vector<CovarianceRow> ParseCovarianceCsv(const std::string& text, const std::string& where) {
  const std::string header = CovarianceCsvHeader();
  std::vector<CovarianceRow> rows;
  bool header_seen = false;
  csv::ForEachLine(text, [&](int line_number, const std::string& line) {
    if (!header_seen) {
      if (line != header) csv::Fail(where, line_number, "expected the covariance.csv header");
      header_seen = true;
      return;
    }
    const std::vector<std::string> f = csv::SplitRecord(line, kColumns, where, line_number);
    CovarianceRow row;
    if (!io::ParseSecondsToNs(f[0], &row.stamp_ns)) {
      csv::Fail(
          where, line_number, "timestamp \"" + f[0] + "\" is not a decimal number of seconds");
    }
    size_t k = 1;
    const auto next = [&](const char* column) {
      const double value = csv::ParseDouble(f[k], column, where, line_number);
      ++k;
      return value;
    };
    for (int i = 0; i < 8; ++i) row.state[i] = next(kStateNames[i]);
    for (int i = 0; i < 8; ++i) row.variance[i] = next("var");
    for (int a = 0; a < 6; ++a) {
      for (int b = a; b < 6; ++b) {
        row.pose_covariance(a, b) = row.pose_covariance(b, a) = next("p");
      }
    }
    row.nis_odometry = next("nis_odometry");
    row.nis_visual = next("nis_visual");
    row.nis_accelerometer = next("nis_accelerometer");
    rows.push_back(row);
  });
  if (!header_seen) csv::Fail(where, 1, "empty file: expected the covariance.csv header");
  return rows;
}

std::vector<CovarianceRow> ReadCovarianceCsv(const std::string& path) {
  return ParseCovarianceCsv(io::ReadTextFile(path), path);
}

FusionStats ComputeFusionStats(const std::vector<CovarianceRow>& rows,
                               const Trajectory& truth_body,
                               const AteConfig& association) {
  FusionStats stats;
  stats.frames = static_cast<int>(rows.size());
  std::vector<double> odometry, visual, accelerometer;
  for (const CovarianceRow& row : rows) {
    odometry.push_back(row.nis_odometry);
    visual.push_back(row.nis_visual);
    accelerometer.push_back(row.nis_accelerometer);
  }
  stats.nis_odometry = MeanOf(odometry, 2);
  stats.nis_visual = MeanOf(visual, 6);
  stats.nis_accelerometer = MeanOf(accelerometer, 2);
  stats.nis_per_dof.dof = 1;
  double nis_sum = 0.0;
  for (const ChiSquareMean* m :
       {&stats.nis_odometry, &stats.nis_visual, &stats.nis_accelerometer}) {
    nis_sum += m->mean * m->samples;
    stats.nis_per_dof.samples += m->samples * m->dof;
  }
  if (stats.nis_per_dof.samples > 0) {
    stats.nis_per_dof.mean = nis_sum / stats.nis_per_dof.samples;
    stats.nis_per_dof.bounds = AverageChiSquareBounds(1, stats.nis_per_dof.samples);
  }
  if (rows.size() > 1) {
    stats.visual_share = static_cast<double>(stats.nis_visual.samples) / (rows.size() - 1);
  }

  // NEES of the pose against the truth in the filter's map frame
  if (rows.empty()) return stats;
  if (truth_body.empty()) {
    stats.message = "the dataset has no body truth (groundtruth_base.txt)";
    return stats;
  }
  const Pose* T_world_body0 = PoseNearestInTime(truth_body, rows.front().stamp_ns, association);
  std::vector<double> nees;
  for (const CovarianceRow& row : rows) {
    const Pose* T_world_body = PoseNearestInTime(truth_body, row.stamp_ns, association);
    if (T_world_body0 == nullptr || T_world_body == nullptr) {
      stats.message = "no body truth at t = " + io::FormatNsAsSeconds(row.stamp_ns) + " s";
      return stats;
    }
    const Pose T_map_body = T_world_body0->inverse() * *T_world_body;
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = row.state.head<3>() - T_map_body.translation();
    error.tail<3>() = row.state.segment<3>(3) - RollPitchYaw(T_map_body.linear());
    for (int i = 3; i < 6; ++i) error[i] = Wrap(error[i]);
    nees.push_back(Nees(error, row.pose_covariance));
  }
  stats.nees = MeanOf(nees, 6);
  return stats;
}

}  // namespace rgbdlab::eval
