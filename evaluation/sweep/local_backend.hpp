#pragma once

/// The local backend of the sweep runner: every job is its own process (fork/exec), N at a time,
/// each in its own process group with a wall-clock limit. A job that crashes, hangs or is killed
/// cannot take the others down.

#include <csignal>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace rgbdlab::eval {

/// One process to run.
struct ProcessJob {
  std::vector<std::string> argv;  ///< argv[0] is the program (searched in PATH if it has no '/').
  std::string log_path;    ///< stdout and stderr go here (truncated first; its folder is created).
  std::string log_header;  ///< Written to the log before the process starts ("" = none).
  double timeout_s = 0.0;  ///< Wall-clock limit [s]; <= 0 = none.
  /// Index of an earlier job that must have ended before this one starts (its output is this
  /// one's input); later jobs may start first meanwhile. @pre < this job's own index.
  std::optional<size_t> after;
};

/// How a process ended.
enum class ProcessStatus {
  kExited,    ///< It exited by itself; see exit_code.
  kSignaled,  ///< A signal killed it (a crash); see signal.
  kTimedOut,  ///< It ran past its limit and its process group was killed.
};

/// What became of one ProcessJob.
struct ProcessOutcome {
  ProcessStatus status = ProcessStatus::kExited;
  int exit_code = -1;  ///< For kExited; 127 when the program could not be started.
  int signal = 0;      ///< For kSignaled.
  double wall_s = 0;   ///< Start to end [s].
};

/// Parameters of RunLocal().
struct LocalBackendConfig {
  int jobs = 1;                   ///< Processes at a time. @pre >= 1.
  double kill_grace_s = 2.0;      ///< SIGTERM to SIGKILL on timeout or stop [s]. @pre >= 0.
  double poll_interval_s = 0.02;  ///< How often running processes are checked [s]. @pre > 0.
  /// When non-null and set to non-zero (e.g. by a SIGINT handler), running processes are killed
  /// and RunLocal() returns without reporting them.
  const volatile std::sig_atomic_t* stop_requested = nullptr;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
};

/// Runs `jobs` in order (a job with `after` once that job has ended), at most config.jobs at a
/// time, and calls `on_done(index, outcome)` in the calling thread as each one ends (in
/// completion order). Children get SIGKILL if this process dies (PR_SET_PDEATHSIG), so a killed
/// sweep leaves no orphans behind. Call from the main thread.
/// @returns false if stopped through config.stop_requested before every job ended.
/// @throws std::exception if the config is invalid or fork() fails.
bool RunLocal(const std::vector<ProcessJob>& jobs,
              const LocalBackendConfig& config,
              const std::function<void(size_t index, const ProcessOutcome& outcome)>& on_done);

/// One line describing an outcome: "exit code 1", "killed by signal 11 (Segmentation fault)",
/// "timed out after 5 s".
std::string DescribeOutcome(const ProcessOutcome& outcome, double timeout_s);

}  // namespace rgbdlab::eval
