#pragma once

/// RESULT/frames.csv (INTERFACE.md): one row per input frame with the pipeline's decision and its
/// cost, and the statistics of metrics.json drawn from it: the share of each decision (3DLM Tables
/// 5.4 and 5.5) and the time per frame (3DLM Table 5.14).

#include <string>
#include <vector>

#include "core/types.hpp"

namespace rgbdlab::eval {

/// The header line frames.csv must start with.
inline constexpr const char* kFramesCsvHeader =
    "timestamp,decision,fitness,iterations,points_in,points_used,time_ms,loop_closures";
/// The header of results written before the loop_closures column, still read.
inline constexpr const char* kFramesCsvHeaderWithoutLoops =
    "timestamp,decision,fitness,iterations,points_in,points_used,time_ms";

/// One row of frames.csv. Numbers the pipeline did not compute are -1.
struct FrameRow {
  TimestampNs stamp_ns = 0;  ///< Sensor stamp of the frame [ns].
  std::string decision;      ///< accepted | rejected | forced | skipped | dropped.
  double fitness = -1.0;     ///< Registration fitness [m^2].
  int iterations = -1;       ///< Registration iterations [1].
  int points_in = -1;        ///< Points back-projected from the depth image [1].
  int points_used = -1;      ///< Points given to registration [1].
  double time_ms = -1.0;     ///< Processing time of the frame [ms]; -1 when not processed.
  int loop_closures = 0;     ///< Loop closures the back end accepted at this frame [1].
};

/// Parses the text of a frames.csv; `where` (the path) prefixes every error message.
/// @throws std::exception naming `where` and the line for a wrong header, a row without the
/// header's 8 (or 7) fields,
///         a number that does not parse, an unknown decision or stamps that go backwards.
std::vector<FrameRow> ParseFramesCsv(const std::string& text, const std::string& where);

/// Reads frames.csv. @throws std::exception naming the path when it is missing or malformed.
std::vector<FrameRow> ReadFramesCsv(const std::string& path);

/// Shares of the decisions over all rows [%]; NaN when there are no rows.
struct DecisionStats {
  int frames = 0;  ///< Rows of frames.csv (input frames).
  double accepted_pct = 0;
  double rejected_pct = 0;
  double forced_pct = 0;
  double skipped_pct = 0;
  double dropped_pct = 0;
};

/// Counts the decisions of `rows`.
DecisionStats ComputeDecisionStats(const std::vector<FrameRow>& rows);

/// Processing time per frame over the frames that were processed (time_ms >= 0 and not dropped),
/// and the realtime factor of the whole input: the dropped frames count at the processed frames'
/// mean time, as what they would have cost, so a run that keeps up only by dropping frames reads
/// below 1. Every value is NaN when it cannot be computed.
struct TimingStats {
  int processed = 0;         ///< Frames the statistics are taken over.
  double frame_ms_mean = 0;  ///< Mean [ms].
  double frame_ms_std = 0;   ///< Population standard deviation [ms].
  double frame_ms_p95 = 0;   ///< 95th percentile, linear interpolation (numpy default) [ms].
  double frame_ms_max = 0;   ///< Largest [ms].
  /// Sum of the processed frames' times, plus frame_ms_mean for each dropped frame [s].
  double processing_s = 0;
  double sensor_s = 0;         ///< Sensor time the rows cover [s] (see ComputeTimingStats).
  double realtime_factor = 0;  ///< sensor_s / processing_s; above 1 is faster than real time.
};

/// Timing of `rows`. The sensor time covered is the span of all rows' stamps plus one median
/// frame interval (N frames at 30 Hz cover N / 30 s); it is NaN with fewer than two rows.
TimingStats ComputeTimingStats(const std::vector<FrameRow>& rows);

}  // namespace rgbdlab::eval
