#include "evaluation/sweep/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/io/file_io.hpp"
#include "evaluation/sweep/local_backend.hpp"
#include "evaluation/sweep/results_store.hpp"
#include "evaluation/sweep/sweep_lock.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

constexpr size_t kLogTailBytes = 4096;

std::string ShellQuote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                            "0123456789_-./=:+,@") == std::string::npos) {
    return arg;
  }
  std::string out = "'";
  for (char c : arg) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string JoinCommand(const std::vector<std::string>& argv) {
  std::string line;
  for (size_t i = 0; i < argv.size(); ++i) {
    if (i > 0) line += ' ';
    line += ShellQuote(argv[i]);
  }
  return line;
}

// the last non-empty line that the process wrote after the header: where a failing command says
// why
std::string LastLogLine(const std::string& path, size_t header_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<size_t>(in.tellg());
  const size_t from = std::max(header_bytes, size > kLogTailBytes ? size - kLogTailBytes : 0);
  if (from >= size) return "";
  in.seekg(static_cast<std::streamoff>(from));
  std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (auto& c : tail) {
    if (c == '\r') c = '\n';
  }
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == ' ')) tail.pop_back();
  const size_t nl = tail.rfind('\n');
  return nl == std::string::npos ? tail : tail.substr(nl + 1);
}

std::string DefaultProgram() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot resolve /proc/self/exe: " + ec.message());
  return self.string();
}

nlohmann::json CommandsJson(const std::vector<SweepPoint>& points,
                            const std::vector<std::vector<std::string>>& argvs) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < points.size(); ++i) {
    // argv[0] (the binary's path) may differ between invocations without changing the run, and
    // so may --reuse-dataset, which changes only how long it takes
    std::vector<std::string> args;
    for (size_t a = 1; a < argvs[i].size(); ++a) {
      if (argvs[i][a] == "--reuse-dataset" && a + 1 < argvs[i].size()) {
        ++a;
        continue;
      }
      args.push_back(argvs[i][a]);
    }
    j[points[i].run_id] = args;
  }
  return j;
}

}  // namespace

std::string RunMetricsPath(const std::string& run_dir) {
  return (fs::path(run_dir) / "result" / "metrics.json").string();
}

std::string RunDir(const std::string& sweep_dir, const std::string& run_id) {
  return (fs::path(sweep_dir) / "runs" / run_id).string();
}

std::vector<std::string> PointCommandLine(const std::vector<SweepPoint>& points,
                                          size_t i,
                                          const std::string& program,
                                          const std::string& sweep_dir) {
  const SweepPoint& p = points.at(i);
  const std::string reuse =
      p.same_dataset_as
          ? (fs::path(
                 RunDir(sweep_dir, points.at(static_cast<size_t>(*p.same_dataset_as)).run_id)) /
             "dataset")
                .string()
          : "";
  return RunCommandLine(p, program, RunDir(sweep_dir, p.run_id), reuse);
}

namespace {

// the argument list of every point's process, in point order
std::vector<std::vector<std::string>> PointCommands(const std::vector<SweepPoint>& points,
                                                    const SweepOptions& options) {
  const std::string program = options.program.empty() ? DefaultProgram() : options.program;
  auto command = options.command;
  if (!command) {
    command = [&](const SweepPoint& p, const std::string&) {
      return PointCommandLine(points, static_cast<size_t>(p.index), program, options.sweep_dir);
    };
  }
  std::vector<std::vector<std::string>> argvs;
  for (const auto& p : points) {
    argvs.push_back(command(p, RunDir(options.sweep_dir, p.run_id)));
    if (argvs.back().empty()) throw std::invalid_argument("SweepOptions::command returned no argv");
  }
  return argvs;
}

// the rows already in the folder, read without writing anything, and refused unless a resume
// may keep every one of them: each recorded run is still a point, with the same command line
std::map<std::string, std::string> CheckRecordedRuns(const SweepOptions& options,
                                                     const std::string& db_path,
                                                     const nlohmann::json& commands) {
  const auto recorded = ResultsStore::ReadRecordedRuns(db_path);
  if (!recorded.empty() && !options.resume) {
    throw std::invalid_argument(db_path + " already holds " + std::to_string(recorded.size()) +
                                " runs: pass --resume to finish the sweep, or use a new folder");
  }
  const std::string meta_path = (fs::path(options.sweep_dir) / "commands.json").string();
  if (!options.resume || !fs::exists(meta_path)) return recorded;
  nlohmann::json old;
  try {
    old = nlohmann::json::parse(io::ReadTextFile(meta_path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(meta_path + ": " + e.what());
  }
  for (const auto& [id, status] : recorded) {
    if (!commands.contains(id)) {
      throw std::invalid_argument(options.sweep_dir + ": run " + id +
                                  " is recorded but not in this sweep (the sweep file changed); "
                                  "use a new folder");
    }
    if (old.is_object() && old.contains(id) && old[id] != commands[id]) {
      throw std::invalid_argument(options.sweep_dir + ": run " + id +
                                  " was recorded with a different command line (the sweep file "
                                  "changed); use a new folder");
    }
  }
  return recorded;
}

// commands.json, the copy of the sweep file and the study's metadata in the database
void WriteStudyFiles(const SweepSpec& spec,
                     const SweepOptions& options,
                     const nlohmann::json& commands,
                     const std::vector<std::string>& param_keys,
                     size_t point_count,
                     ResultsStore* store) {
  io::WriteFileAtomic((fs::path(options.sweep_dir) / "commands.json").string(),
                      commands.dump(1) + "\n");
  if (!spec.source_path.empty()) {
    io::WriteFileAtomic((fs::path(options.sweep_dir) / "sweep.yaml").string(),
                        io::ReadTextFile(spec.source_path));
  }
  store->SetMeta("name", spec.name);
  store->SetMeta("source", spec.source_path);
  store->SetMeta("matrix_keys", nlohmann::json(param_keys).dump());
  store->SetMeta("points", std::to_string(point_count));
}

// the jobs of this invocation: points without a row (or with a failed one, when retrying), with
// the folder an interrupted run left removed; todo[j] is job j's point
std::vector<ProcessJob> PlanJobs(const std::vector<SweepPoint>& points,
                                 const std::vector<std::vector<std::string>>& argvs,
                                 const std::map<std::string, std::string>& recorded,
                                 const SweepOptions& options,
                                 std::vector<size_t>* todo,
                                 SweepSummary* summary) {
  std::vector<ProcessJob> jobs;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto it = recorded.find(points[i].run_id);
    const bool redo = it != recorded.end() && options.retry_failed && it->second != kStatusOk;
    if (it != recorded.end() && !redo) {
      ++summary->skipped;
      continue;
    }
    // a run folder without a row is what an interrupted run left: start it afresh (the backend
    // creates the folder when the run starts)
    const fs::path run_dir = RunDir(options.sweep_dir, points[i].run_id);
    std::error_code ec;
    fs::remove_all(run_dir, ec);
    if (ec) throw std::runtime_error(run_dir.string() + ": cannot remove: " + ec.message());
    ProcessJob job;
    job.argv = argvs[i];
    job.log_path = (run_dir / "log.txt").string();
    job.log_header = "# " + JoinCommand(argvs[i]) + "\n";
    job.timeout_s = points[i].timeout_s;
    // the run that makes this one's dataset goes first, when it runs in this invocation
    if (const auto source = points[i].same_dataset_as) {
      const auto it = std::find(todo->begin(), todo->end(), static_cast<size_t>(*source));
      if (it != todo->end()) job.after = static_cast<size_t>(it - todo->begin());
    }
    jobs.push_back(std::move(job));
    todo->push_back(i);
  }
  return jobs;
}

// the row of a finished run: ok when it exited 0 and its metrics.json parses, otherwise failed
// (or timeout) with why
RunRecord MakeRecord(const SweepPoint& p,
                     const ProcessJob& job,
                     const ProcessOutcome& outcome,
                     const std::string& sweep_dir) {
  RunRecord record;
  record.run_id = p.run_id;
  record.run_index = p.index;
  record.scenario = p.scenario;
  record.pipeline = p.pipeline;
  record.seed = p.seed;
  record.params = p.params;
  record.wall_s = outcome.wall_s;

  // metrics.json, when the run wrote one
  const std::string metrics_path = RunMetricsPath(RunDir(sweep_dir, p.run_id));
  std::string metrics_error;
  if (fs::exists(metrics_path)) {
    try {
      record.metrics = FlattenMetrics(nlohmann::json::parse(io::ReadTextFile(metrics_path)));
    } catch (const std::exception& e) {
      metrics_error = metrics_path + " does not parse: " + e.what();
    }
  } else {
    metrics_error = "no " + metrics_path;
  }

  const std::string reason = LastLogLine(job.log_path, job.log_header.size());
  if (outcome.status == ProcessStatus::kTimedOut) {
    record.status = kStatusTimeout;
    record.message = DescribeOutcome(outcome, p.timeout_s);
  } else if (outcome.status == ProcessStatus::kExited && outcome.exit_code == 0 &&
             metrics_error.empty()) {
    record.status = kStatusOk;
  } else {
    record.status = kStatusFailed;
    record.message = DescribeOutcome(outcome, p.timeout_s);
    if (outcome.status == ProcessStatus::kExited && outcome.exit_code == 0) {
      record.message += ", but " + metrics_error;
    } else if (!reason.empty()) {
      record.message += ": " + reason;
    }
  }
  return record;
}

// the summary's and the progress's counts after one more finished run
void Count(const RunRecord& record, SweepSummary* summary, SweepProgress* progress) {
  if (record.status == kStatusOk) ++summary->ok;
  if (record.status == kStatusFailed) ++summary->failed;
  if (record.status == kStatusTimeout) ++summary->timeout;
  ++progress->done;
  if (record.status != kStatusOk) ++progress->failed;
  progress->last_run_id = record.run_id;
  progress->last_status = record.status;
  progress->last_message = record.message;
}

}  // namespace

SweepSummary RunSweep(const SweepSpec& spec, const SweepOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.sweep_dir.empty()) throw std::invalid_argument("SweepOptions::sweep_dir is empty");
  if (options.jobs < 1) throw std::invalid_argument("SweepOptions::jobs must be >= 1");
  const std::vector<SweepPoint> points = ExpandSweep(spec);
  const std::vector<std::vector<std::string>> argvs = PointCommands(points, options);

  // the folder, locked against a second sweep into it for as long as this one runs
  const SweepLock lock(options.sweep_dir);

  // every check before anything is written: a refused sweep leaves the folder as it was
  const std::string db_path = (fs::path(options.sweep_dir) / "results.sqlite").string();
  const std::string csv_path = (fs::path(options.sweep_dir) / "results.csv").string();
  const nlohmann::json commands = CommandsJson(points, argvs);
  const auto recorded = CheckRecordedRuns(options, db_path, commands);

  // the database's schema, the study's files and the jobs, now that the checks have passed
  std::error_code ec;
  fs::create_directories(fs::path(options.sweep_dir) / "runs", ec);
  if (ec) throw std::runtime_error(options.sweep_dir + ": cannot create folder: " + ec.message());
  std::vector<std::string> param_keys;
  for (const auto& axis : spec.matrix) param_keys.push_back(axis.key);
  ResultsStore store(db_path, param_keys);
  WriteStudyFiles(spec, options, commands, param_keys, points.size(), &store);
  SweepSummary summary;
  summary.points = static_cast<int>(points.size());
  std::vector<size_t> todo;
  const std::vector<ProcessJob> jobs = PlanJobs(points, argvs, recorded, options, &todo, &summary);

  // run them; each finished one becomes a row, and the csv follows the database
  io::WriteFileAtomic(csv_path, store.ToCsv());
  SweepProgress progress;
  progress.total = static_cast<int>(jobs.size());
  LocalBackendConfig backend;
  backend.jobs = options.jobs;
  backend.kill_grace_s = options.kill_grace_s;
  backend.stop_requested = options.stop_requested;
  const bool finished = RunLocal(jobs, backend, [&](size_t j, const ProcessOutcome& outcome) {
    const RunRecord record = MakeRecord(points[todo[j]], jobs[j], outcome, options.sweep_dir);
    store.Record(record);
    io::WriteFileAtomic(csv_path, store.ToCsv());
    Count(record, &summary, &progress);
    if (options.on_progress) options.on_progress(progress);
  });
  summary.interrupted = !finished;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace rgbdlab::eval
