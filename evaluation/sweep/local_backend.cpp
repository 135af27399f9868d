#include "evaluation/sweep/local_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/check.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Running {
  size_t index = 0;
  pid_t pid = -1;
  Clock::time_point start;
  bool timed_out = false;
  bool term_sent = false;
  Clock::time_point term_time;
};

double Seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

void WriteHeader(const ProcessJob& job) {
  std::error_code ec;
  fs::create_directories(fs::path(job.log_path).parent_path(), ec);
  std::FILE* f = std::fopen(job.log_path.c_str(), "w");
  if (f == nullptr) {
    throw std::runtime_error(job.log_path + ": cannot create log file: " + std::strerror(errno));
  }
  if (!job.log_header.empty()) std::fputs(job.log_header.c_str(), f);
  std::fclose(f);
}

// fork + exec in a new process group, output appended to the log
pid_t Start(const ProcessJob& job) {
  WriteHeader(job);
  // everything the child needs is prepared before fork: after it only async-signal-safe calls
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);  // the parent died before prctl took effect
    const int log = ::open(job.log_path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (log < 0 || null_in < 0) ::_exit(126);
    ::dup2(null_in, STDIN_FILENO);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    ::close(log);
    ::close(null_in);
    ::execvp(argv[0], argv.data());
    const char* what = "cannot execute the program: ";
    (void)!::write(STDERR_FILENO, what, std::strlen(what));
    (void)!::write(STDERR_FILENO, argv[0], std::strlen(argv[0]));
    (void)!::write(STDERR_FILENO, "\n", 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that kill(-pid) works before the child runs
  return pid;
}

void KillGroup(pid_t pid, int sig) {
  ::kill(-pid, sig);
}

}  // namespace

std::optional<std::string> LocalBackendConfig::Validate() const {
  if (jobs < 1) return "LocalBackendConfig::jobs must be >= 1";
  if (!(kill_grace_s >= 0.0)) return "LocalBackendConfig::kill_grace_s must be >= 0";
  if (!(poll_interval_s > 0.0)) return "LocalBackendConfig::poll_interval_s must be > 0";
  return std::nullopt;
}

bool RunLocal(const std::vector<ProcessJob>& jobs,
              const LocalBackendConfig& config,
              const std::function<void(size_t index, const ProcessOutcome& outcome)>& on_done) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const auto grace = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config.kill_grace_s));
  const auto poll = std::chrono::duration<double>(config.poll_interval_s);

  for (size_t j = 0; j < jobs.size(); ++j) {
    RGBDLAB_CHECK(!jobs[j].after || *jobs[j].after < j,
                  "RunLocal: a job waits for a job that is not before it");
  }

  std::vector<Running> running;
  std::vector<size_t> waiting(jobs.size());  // not started yet, in order
  std::iota(waiting.begin(), waiting.end(), size_t{0});
  std::vector<bool> ended(jobs.size(), false);
  bool stopping = false;
  while (!waiting.empty() || !running.empty()) {
    // stop: terminate everything that runs, start nothing new
    if (!stopping && config.stop_requested != nullptr && *config.stop_requested != 0) {
      stopping = true;
      for (auto& r : running) {
        KillGroup(r.pid, SIGTERM);
        r.term_sent = true;
        r.term_time = Clock::now();
      }
    }
    if (stopping && running.empty()) return false;

    // start jobs up to the limit: the first that waits for nothing unfinished
    while (!stopping && static_cast<int>(running.size()) < config.jobs) {
      const auto startable = std::find_if(waiting.begin(), waiting.end(), [&](size_t j) {
        return !jobs[j].after || ended[*jobs[j].after];
      });
      if (startable == waiting.end()) break;
      Running r;
      r.index = *startable;
      r.start = Clock::now();
      r.pid = Start(jobs[r.index]);
      running.push_back(r);
      waiting.erase(startable);
    }

    // reap the ones that ended, enforce the limits on the others
    for (size_t i = 0; i < running.size();) {
      Running& r = running[i];
      int wstatus = 0;
      const pid_t got = ::waitpid(r.pid, &wstatus, WNOHANG);
      const auto now = Clock::now();
      if (got == r.pid) {
        KillGroup(r.pid, SIGKILL);  // whatever the job left running in its group
        ProcessOutcome outcome;
        outcome.wall_s = Seconds(now - r.start);
        if (r.timed_out) {
          outcome.status = ProcessStatus::kTimedOut;
        } else if (WIFSIGNALED(wstatus)) {
          outcome.status = ProcessStatus::kSignaled;
          outcome.signal = WTERMSIG(wstatus);
        } else {
          outcome.status = ProcessStatus::kExited;
          outcome.exit_code = WEXITSTATUS(wstatus);
        }
        const size_t index = r.index;
        ended[index] = true;
        running.erase(running.begin() + static_cast<long>(i));
        if (!stopping) on_done(index, outcome);
        continue;
      }
      const double limit_s = jobs[r.index].timeout_s;
      if (!r.term_sent && limit_s > 0 && Seconds(now - r.start) > limit_s) {
        r.timed_out = true;
        r.term_sent = true;
        r.term_time = now;
        KillGroup(r.pid, SIGTERM);
      } else if (r.term_sent && now - r.term_time >= grace) {
        KillGroup(r.pid, SIGKILL);
      }
      ++i;
    }
    std::this_thread::sleep_for(poll);
  }
  return true;
}

std::string DescribeOutcome(const ProcessOutcome& outcome, double timeout_s) {
  char text[160];
  switch (outcome.status) {
    case ProcessStatus::kExited:
      std::snprintf(text, sizeof(text), "exit code %d", outcome.exit_code);
      break;
    case ProcessStatus::kSignaled:
      std::snprintf(text,
                    sizeof(text),
                    "killed by signal %d (%s)",
                    outcome.signal,
                    ::strsignal(outcome.signal));
      break;
    case ProcessStatus::kTimedOut:
      std::snprintf(text, sizeof(text), "timed out after %g s", timeout_s);
      break;
  }
  return text;
}

}  // namespace rgbdlab::eval
