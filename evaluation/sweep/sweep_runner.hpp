#pragma once

/// Runs a sweep: expands the spec, runs every point as one `rgbdlab run` process (local backend),
/// and records each finished run in SWEEP_DIR/results.sqlite and results.csv.
///
/// Layout (INTERFACE.md):
/// ```
/// SWEEP_DIR/
///   sweep.yaml          the sweep file as given (a copy)
///   results.sqlite      table runs (one row per finished run) and table sweep (study metadata)
///   results.csv         the runs table, rewritten atomically after every finished run
///   commands.json       run_id -> the argument list of its process (checked on --resume)
///   sweep.lock          the folder's exclusive lock (SweepLock), with its holder's pid
///   runs/<run_id>/      the `rgbdlab run -o` folder: dataset/, result/ (with metrics.json),
///                       run.json, and log.txt: the command line, then its stdout and stderr
/// ```

#include <csignal>
#include <functional>
#include <string>
#include <vector>

#include "evaluation/sweep/sweep_spec.hpp"

namespace rgbdlab::eval {

/// Where a run's metrics.json lies in its `rgbdlab run -o` folder (RUN/result/metrics.json): the
/// one place that knows it.
std::string RunMetricsPath(const std::string& run_dir);
/// SWEEP_DIR/runs/<run_id>: the folder passed to `rgbdlab run -o`.
std::string RunDir(const std::string& sweep_dir, const std::string& run_id);

/// The `rgbdlab run` argument list of points[i] with its output in SWEEP_DIR/runs/<run_id>:
/// RunCommandLine(), plus --reuse-dataset SWEEP_DIR/runs/<first>/dataset when an earlier point
/// makes its dataset (SweepPoint::same_dataset_as). @pre points is ExpandSweep()'s, i < size.
std::vector<std::string> PointCommandLine(const std::vector<SweepPoint>& points,
                                          size_t i,
                                          const std::string& program,
                                          const std::string& sweep_dir);

/// Progress of a sweep, reported after each finished run.
struct SweepProgress {
  int done = 0;    ///< Runs finished in this invocation.
  int total = 0;   ///< Runs to do in this invocation (skipped ones excluded).
  int failed = 0;  ///< Of `done`, those that failed or timed out.
  std::string last_run_id;
  std::string last_status;
  std::string last_message;  ///< Why the last run failed ("" when ok).
};

/// Options of RunSweep().
struct SweepOptions {
  std::string sweep_dir;  ///< Output folder. @pre non-empty.
  int jobs = 1;           ///< Runs at a time. @pre >= 1.
  /// Skip runs that already have a row. Without it, a folder that has rows is an error.
  bool resume = false;
  bool retry_failed = false;  ///< With resume: run failed and timed-out rows again.
  /// The rgbdlab binary; default "/proc/self/exe" resolved (the running binary).
  std::string program;
  /// The argument list of a point's process, given its output folder. Default: RunCommandLine()
  /// with `program`. Tests replace it with small shell scripts.
  std::function<std::vector<std::string>(const SweepPoint&, const std::string& output_dir)> command;
  double kill_grace_s = 2.0;  ///< SIGTERM to SIGKILL on timeout [s].
  /// Set to non-zero (from a signal handler) to stop: running processes are killed, finished
  /// rows stay, and a later --resume run does the rest.
  const volatile std::sig_atomic_t* stop_requested = nullptr;
  std::function<void(const SweepProgress&)> on_progress;  ///< Called after each finished run.
};

/// What a sweep invocation did.
struct SweepSummary {
  int points = 0;   ///< Points in the spec.
  int skipped = 0;  ///< Already recorded (resume).
  int ok = 0;
  int failed = 0;
  int timeout = 0;
  bool interrupted = false;  ///< Stopped through SweepOptions::stop_requested.
  double wall_s = 0.0;
};

/// Runs the sweep into options.sweep_dir. A run's row is written once its process has ended: ok
/// when it exited 0 and its metrics.json parses, otherwise failed (or timeout) with a message.
/// Takes the folder's SweepLock first, and checks the recorded rows read-only before it writes
/// anything, so a refused sweep leaves the folder as it was.
/// @throws std::exception for an invalid spec or options, a folder that another sweep holds, a
/// folder with rows but no resume, a resume of a changed study, or errors of the database.
SweepSummary RunSweep(const SweepSpec& spec, const SweepOptions& options);

}  // namespace rgbdlab::eval
