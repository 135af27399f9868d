#include "evaluation/evaluate/frames_csv.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/csv_fields.hpp"

namespace rgbdlab::eval {
namespace {

using csv::Fail;
using csv::ParseDouble;
using csv::ParseInt;
using csv::SplitFields;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kDecisions[] = {"accepted", "rejected", "forced", "skipped", "dropped"};

double Percent(int count, int total) {
  return total > 0 ? 100.0 * count / total : kNan;
}

// numpy.percentile with linear interpolation between the closest ranks
double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double rank = q / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(rank));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace

std::vector<FrameRow> ParseFramesCsv(const std::string& text, const std::string& where) {
  std::vector<FrameRow> rows;
  bool header_seen = false;
  size_t columns = 8;
  csv::ForEachLine(text, [&](int line_number, const std::string& line) {
    // the header names the columns in INTERFACE.md's order
    if (!header_seen) {
      if (line == kFramesCsvHeaderWithoutLoops) {
        columns = 7;
      } else if (line != kFramesCsvHeader) {
        Fail(where, line_number, std::string("expected the header \"") + kFramesCsvHeader + "\"");
      }
      header_seen = true;
      return;
    }

    // one frame per row
    const std::vector<std::string> fields = csv::SplitRecord(line, columns, where, line_number);
    FrameRow row;
    if (!io::ParseSecondsToNs(fields[0], &row.stamp_ns)) {
      Fail(
          where, line_number, "timestamp \"" + fields[0] + "\" is not a decimal number of seconds");
    }
    if (std::find(std::begin(kDecisions), std::end(kDecisions), fields[1]) ==
        std::end(kDecisions)) {
      Fail(where,
           line_number,
           "decision \"" + fields[1] +
               "\" is not one of accepted, rejected, forced, skipped, dropped");
    }
    row.decision = fields[1];
    row.fitness = ParseDouble(fields[2], "fitness", where, line_number);
    row.iterations = ParseInt(fields[3], "iterations", where, line_number);
    row.points_in = ParseInt(fields[4], "points_in", where, line_number);
    row.points_used = ParseInt(fields[5], "points_used", where, line_number);
    row.time_ms = ParseDouble(fields[6], "time_ms", where, line_number);
    if (columns == 8) {
      row.loop_closures = ParseInt(fields[7], "loop_closures", where, line_number);
    }
    if (!rows.empty() && row.stamp_ns < rows.back().stamp_ns) {
      Fail(where, line_number, "timestamp goes backwards");
    }
    rows.push_back(std::move(row));
  });
  if (!header_seen) throw std::invalid_argument(where + ": empty file, expected a header line");
  return rows;
}

std::vector<FrameRow> ReadFramesCsv(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  return ParseFramesCsv(io::ReadTextFile(path), path);
}

DecisionStats ComputeDecisionStats(const std::vector<FrameRow>& rows) {
  int counts[5] = {0, 0, 0, 0, 0};
  for (const FrameRow& row : rows) {
    const auto it = std::find(std::begin(kDecisions), std::end(kDecisions), row.decision);
    if (it != std::end(kDecisions)) ++counts[it - std::begin(kDecisions)];
  }
  const int n = static_cast<int>(rows.size());
  DecisionStats stats;
  stats.frames = n;
  stats.accepted_pct = Percent(counts[0], n);
  stats.rejected_pct = Percent(counts[1], n);
  stats.forced_pct = Percent(counts[2], n);
  stats.skipped_pct = Percent(counts[3], n);
  stats.dropped_pct = Percent(counts[4], n);
  return stats;
}

TimingStats ComputeTimingStats(const std::vector<FrameRow>& rows) {
  TimingStats stats;
  std::vector<double> times_ms;
  for (const FrameRow& row : rows) {
    if (row.decision != "dropped" && row.time_ms >= 0.0) times_ms.push_back(row.time_ms);
  }
  stats.processed = static_cast<int>(times_ms.size());

  // per-frame statistics (population std, as numpy)
  if (times_ms.empty()) {
    stats.frame_ms_mean = stats.frame_ms_std = stats.frame_ms_p95 = stats.frame_ms_max = kNan;
    stats.processing_s = 0.0;
  } else {
    double sum = 0.0;
    for (const double t : times_ms) sum += t;
    stats.frame_ms_mean = sum / static_cast<double>(times_ms.size());
    double var = 0.0;
    for (const double t : times_ms) var += (t - stats.frame_ms_mean) * (t - stats.frame_ms_mean);
    stats.frame_ms_std = std::sqrt(var / static_cast<double>(times_ms.size()));
    stats.frame_ms_p95 = Percentile(times_ms, 95.0);
    stats.frame_ms_max = *std::max_element(times_ms.begin(), times_ms.end());
    // each dropped frame would have cost the mean of those processed
    const auto dropped = std::count_if(
        rows.begin(), rows.end(), [](const FrameRow& row) { return row.decision == "dropped"; });
    stats.processing_s = (sum + static_cast<double>(dropped) * stats.frame_ms_mean) / 1000.0;
  }

  // sensor time covered: the stamps' span plus one median interval
  if (rows.size() < 2) {
    stats.sensor_s = kNan;
  } else {
    std::vector<double> intervals_s;
    for (size_t i = 1; i < rows.size(); ++i) {
      intervals_s.push_back(static_cast<double>(rows[i].stamp_ns - rows[i - 1].stamp_ns) * 1e-9);
    }
    std::sort(intervals_s.begin(), intervals_s.end());
    const size_t mid = intervals_s.size() / 2;
    const double median_s = intervals_s.size() % 2 == 1
                                ? intervals_s[mid]
                                : 0.5 * (intervals_s[mid - 1] + intervals_s[mid]);
    stats.sensor_s =
        static_cast<double>(rows.back().stamp_ns - rows.front().stamp_ns) * 1e-9 + median_s;
  }
  stats.realtime_factor = stats.processing_s > 0.0 ? stats.sensor_s / stats.processing_s : kNan;
  return stats;
}

}  // namespace rgbdlab::eval
