// The sweep runner driven by small /bin/sh workloads in place of `rgbdlab run`: the runner (process
// management, time limits, results store, resume) is the unit under test.

#include "evaluation/sweep/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "core/io/file_io.hpp"
#include "evaluation/sweep/results_store.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// $1 = output folder, $2 = mode, $3 = seed, $4 = a file that logs every start
constexpr const char* kWorkload = R"(
out=$1; mode=$2; seed=$3
echo "$mode $seed" >> "$4"
case $mode in
  crash) echo "rgbdlab run: error: simulated failure" >&2; exit 1 ;;
  segv) kill -SEGV $$ ;;
  hang) sleep 30 ;;
  slow) sleep 0.4 ;;
  nometrics) exit 0 ;;
esac
mkdir -p "$out/result"
cat > "$out/result/metrics.json" <<JSON
{"ate": {"rmse_m": 0.0$seed, "pairs": 1$seed, "alignment": "se3"},
 "map": {"fscore": null, "precision": 0.5},
 "integrity": 0.25,
 "decisions": {"frames": 10, "accepted_pct": 90.0},
 "timing": {"frame_ms_mean": 12.5, "realtime_factor": 2.0}}
JSON
echo "run: done"
)";

class SweepRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / "sweep_runner_test" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    starts_ = (dir_ / "starts.txt").string();
  }

  SweepSpec Spec(const std::string& modes, const std::string& seeds, double timeout_s = 20) const {
    return ParseSweepSpec("{scenarios: [s.yaml], pipelines: [p.yaml], matrix: {mode: [" + modes +
                              "]}, seeds: [" + seeds +
                              "], timeout_s: " + std::to_string(timeout_s) + "}",
                          "test.yaml",
                          "");
  }

  SweepOptions Options(int jobs = 2) const {
    SweepOptions o;
    o.sweep_dir = (dir_ / "sweep").string();
    o.jobs = jobs;
    o.program = "/bin/sh";
    o.kill_grace_s = 0.2;
    const std::string starts = starts_;
    o.command = [starts](const SweepPoint& p, const std::string& out) {
      return std::vector<std::string>{"/bin/sh",
                                      "-c",
                                      kWorkload,
                                      "sh",
                                      out,
                                      p.params.at(0).second,
                                      std::to_string(*p.seed),
                                      starts};
    };
    return o;
  }

  std::vector<std::string> Starts() const {
    std::ifstream in(starts_);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

  // run_id -> column -> cell
  std::map<std::string, std::map<std::string, CellValue>> Table() const {
    ResultsStore store((dir_ / "sweep" / "results.sqlite").string(), {});
    const auto columns = store.Columns();
    std::map<std::string, std::map<std::string, CellValue>> table;
    for (const auto& row : store.Rows()) {
      auto& cells = table[std::get<std::string>(row[0])];
      for (size_t i = 0; i < columns.size(); ++i) cells[columns[i]] = row[i];
    }
    return table;
  }

  fs::path dir_;
  std::string starts_;
};

TEST_F(SweepRunnerTest, CrashAndTimeoutBecomeFailedRowsWhileOthersComplete) {
  const SweepSpec spec = Spec("ok, crash, hang, segv, nometrics", "1, 2", 1.0);
  const SweepSummary summary = RunSweep(spec, Options(3));
  EXPECT_EQ(summary.points, 10);
  EXPECT_EQ(summary.ok, 2);
  EXPECT_EQ(summary.failed, 6);
  EXPECT_EQ(summary.timeout, 2);
  EXPECT_FALSE(summary.interrupted);

  const auto table = Table();
  ASSERT_EQ(table.size(), 10u);
  for (const auto& p : ExpandSweep(spec)) {
    const auto& row = table.at(p.run_id);
    const std::string mode = p.params[0].second;
    const auto status = std::get<std::string>(row.at("status"));
    const auto message = std::get<std::string>(row.at("message"));
    EXPECT_EQ(std::get<std::string>(row.at("mode")), mode);
    EXPECT_EQ(std::get<long long>(row.at("seed")), *p.seed);
    if (mode == "ok") {
      EXPECT_EQ(status, "ok");
      EXPECT_EQ(message, "");
    } else if (mode == "hang") {
      EXPECT_EQ(status, "timeout");
      EXPECT_THAT(message, HasSubstr("timed out after 1 s"));
      EXPECT_LT(std::get<double>(row.at("wall_s")), 10.0);  // killed, not waited for
    } else {
      EXPECT_EQ(status, "failed") << mode;
      if (mode == "crash") {
        EXPECT_EQ(message, "exit code 1: rgbdlab run: error: simulated failure");
      } else if (mode == "segv") {
        EXPECT_EQ(message, "killed by signal 11 (Segmentation fault)");
      } else if (mode == "nometrics") {
        EXPECT_THAT(message, HasSubstr("exit code 0, but no "));
      }
      EXPECT_TRUE(std::holds_alternative<std::monostate>(row.at("ate_rmse_m"))) << mode;
    }
    EXPECT_TRUE(fs::exists(fs::path(RunDir(Options().sweep_dir, p.run_id)) / "log.txt"));
  }

  // results.csv: the same rows and columns
  std::ifstream csv(fs::path(Options().sweep_dir) / "results.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header,
              HasSubstr("run_id,run_index,scenario,pipeline,seed,mode,status,message,wall_s"));
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 10);
}

TEST(PointCommandLine, ReusesTheDatasetOfTheFirstPointThatMakesIt) {
  const auto points = ExpandSweep(ParseSweepSpec(
      "{scenarios: [s.yaml], pipelines: [p1.yaml, p2.yaml], seeds: [1]}", "test.yaml", "/base"));
  ASSERT_EQ(points.size(), 2u);
  const auto first = PointCommandLine(points, 0, "rgbdlab", "/out");
  const auto second = PointCommandLine(points, 1, "rgbdlab", "/out");
  EXPECT_EQ(first, RunCommandLine(points[0], "rgbdlab", RunDir("/out", points[0].run_id)));
  ASSERT_EQ(second.size(), first.size() + 2);
  EXPECT_EQ(second[second.size() - 2], "--reuse-dataset");
  EXPECT_EQ(second.back(), RunDir("/out", points[0].run_id) + "/dataset");
}

TEST_F(SweepRunnerTest, ARunStartsOnlyOnceTheRunThatMakesItsDatasetHasEnded) {
  // two pipelines x two seeds: points 2 and 3 (p2) need the datasets of points 0 and 1 (p1).
  // With 3 slots, point 2 waits for point 0, which ends only once point 3 (after point 1) has
  // started (or after 10 s, and then the test fails)
  const SweepSpec spec = ParseSweepSpec(
      "{scenarios: [s.yaml], pipelines: [p1.yaml, p2.yaml], matrix: {mode: [x]}, seeds: [1, 2]}",
      "test.yaml",
      "");
  SweepOptions options = Options(3);
  const std::string log = (dir_ / "order.txt").string();
  options.command = [log](const SweepPoint& p, const std::string& out) {
    const std::string id = std::to_string(p.index);
    const std::string wait = p.index == 0 ? "for i in $(seq 200); do grep -q 'start 3' " + log +
                                                " && break; sleep 0.05; done; "
                                          : "";
    return std::vector<std::string>{"/bin/sh",
                                    "-c",
                                    "echo start " + id + " >> " + log + "; " + wait + "mkdir -p " +
                                        out + "/result; echo '{}' > " + out +
                                        "/result/metrics.json; echo end " + id + " >> " + log};
  };
  const auto points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 4u);
  ASSERT_EQ(points[2].same_dataset_as, 0);
  ASSERT_EQ(points[3].same_dataset_as, 1);
  const SweepSummary summary = RunSweep(spec, options);
  EXPECT_EQ(summary.ok, 4);
  std::vector<std::string> order;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) order.push_back(line);
  const auto at = [&](const std::string& event) {
    return std::find(order.begin(), order.end(), event) - order.begin();
  };
  ASSERT_EQ(order.size(), 8u);
  EXPECT_LT(at("end 0"), at("start 2")) << ::testing::PrintToString(order);
  EXPECT_LT(at("start 3"), at("end 0")) << ::testing::PrintToString(order);
}

TEST_F(SweepRunnerTest, SqliteRowsEqualTheMetricsJsonFiles) {
  const SweepSpec spec = Spec("ok", "1, 2, 3");
  RunSweep(spec, Options());
  const auto table = Table();
  ASSERT_EQ(table.size(), 3u);
  for (const auto& p : ExpandSweep(spec)) {
    const std::string metrics = RunMetricsPath(RunDir(Options().sweep_dir, p.run_id));
    const auto flat = FlattenMetrics(nlohmann::json::parse(io::ReadTextFile(metrics)));
    ASSERT_EQ(flat.size(), 10u);
    const auto& row = table.at(p.run_id);
    EXPECT_EQ(std::get<std::string>(row.at("status")), "ok");
    for (const auto& [key, value] : flat) EXPECT_EQ(row.at(key), value) << p.run_id << " " << key;
  }
  // the values themselves, and null staying NULL
  const auto& first = table.at(ExpandSweep(spec)[0].run_id);
  EXPECT_EQ(std::get<double>(first.at("ate_rmse_m")), 0.01);
  EXPECT_EQ(std::get<long long>(first.at("ate_pairs")), 11);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(first.at("map_fscore")));
  EXPECT_EQ(std::get<double>(first.at("timing_frame_ms_mean")), 12.5);
  EXPECT_EQ(std::get<double>(first.at("decisions_accepted_pct")), 90.0);
}

TEST_F(SweepRunnerTest, AFolderWithRowsNeedsResume) {
  const SweepSpec spec = Spec("ok", "1");
  RunSweep(spec, Options());
  EXPECT_THROW(RunSweep(spec, Options()), std::exception);
  SweepOptions resume = Options();
  resume.resume = true;
  const SweepSummary again = RunSweep(spec, resume);
  EXPECT_EQ(again.skipped, 1);
  EXPECT_EQ(again.ok, 0);
  EXPECT_EQ(Starts().size(), 1u);
}

TEST_F(SweepRunnerTest, ResumeAfterAKillFinishesOnlyTheMissingRuns) {
  const SweepSpec spec = Spec("slow", "1, 2, 3, 4, 5, 6, 7, 8");
  const std::string db = (fs::path(Options().sweep_dir) / "results.sqlite").string();

  // the sweep in a child process, killed with SIGKILL once some rows are in
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    RunSweep(spec, Options(1));
    ::_exit(0);
  }
  size_t rows_before = 0;
  for (int i = 0; i < 2400 && rows_before < 2; ++i) {  // up to 60 s on a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (fs::exists(db)) rows_before = ResultsStore(db, {}).RecordedRuns().size();
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const auto recorded = ResultsStore(db, {}).RecordedRuns();
  ASSERT_GE(recorded.size(), 2u);
  ASSERT_LT(recorded.size(), 8u);
  const size_t started_before = Starts().size();

  SweepOptions resume = Options(2);
  resume.resume = true;
  const SweepSummary summary = RunSweep(spec, resume);
  EXPECT_EQ(summary.skipped, static_cast<int>(recorded.size()));
  EXPECT_EQ(summary.ok, 8 - static_cast<int>(recorded.size()));
  const auto table = Table();
  ASSERT_EQ(table.size(), 8u);
  for (const auto& [id, row] : table)
    EXPECT_EQ(std::get<std::string>(row.at("status")), "ok") << id;

  // the resumed invocation started exactly the runs that had no row
  EXPECT_EQ(Starts().size() - started_before, 8 - recorded.size());
  for (const auto& [id, s] : recorded) {
    const std::string seed = id.substr(id.rfind("_s") + 2);
    const auto starts = Starts();
    EXPECT_EQ(std::count(starts.begin(), starts.end(), "slow " + seed), 1) << id;
  }
}

TEST_F(SweepRunnerTest, RetryFailedRunsThemAgain) {
  const SweepSpec spec = Spec("crash, ok", "1");
  RunSweep(spec, Options());
  SweepOptions retry = Options();
  retry.resume = true;
  retry.retry_failed = true;
  const SweepSummary summary = RunSweep(spec, retry);
  EXPECT_EQ(summary.skipped, 1);
  EXPECT_EQ(summary.failed, 1);
}

TEST_F(SweepRunnerTest, ResumeRefusesAChangedCommandLine) {
  RunSweep(Spec("ok", "1"), Options());
  SweepSpec changed = Spec("ok", "1");
  changed.fixed.push_back("frames=3");
  SweepOptions resume = Options();
  resume.resume = true;
  resume.command = nullptr;  // the real command line, which carries the new --set
  EXPECT_THROW(RunSweep(changed, resume), std::exception);
}

TEST_F(SweepRunnerTest, ResumeRefusesRowsThatAreNotInTheSweep) {
  RunSweep(Spec("ok", "1, 2"), Options());
  SweepOptions resume = Options();
  resume.resume = true;
  // one more seed is fine: every recorded id is still a point
  EXPECT_EQ(RunSweep(Spec("ok", "1, 2, 3"), resume).skipped, 2);
  // a seed fewer leaves a row that no point matches
  EXPECT_THROW(RunSweep(Spec("ok", "1"), resume), std::exception);
}

TEST_F(SweepRunnerTest, StopRequestKillsRunningJobsAndRecordsNothingForThem) {
  static volatile std::sig_atomic_t stop = 0;
  stop = 0;
  SweepOptions options = Options(2);
  options.stop_requested = &stop;
  options.on_progress = [](const SweepProgress& p) {
    if (p.done == 1) stop = 1;
  };
  const SweepSpec spec = Spec("ok, hang, hang", "1");
  const SweepSummary summary = RunSweep(spec, options);
  EXPECT_TRUE(summary.interrupted);
  EXPECT_EQ(summary.ok, 1);
  EXPECT_EQ(Table().size(), 1u);
}

// the bytes of every file under `dir`, by path relative to it
std::map<std::string, std::string> FolderBytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(entry.path(), dir).string();
    files[rel] = entry.is_regular_file() ? io::ReadTextFile(entry.path().string()) : "<folder>";
  }
  return files;
}

TEST_F(SweepRunnerTest, ASecondSweepIntoTheFolderIsRefusedWithTheHoldersPid) {
  const SweepSpec spec = Spec("slow", "1, 2, 3, 4, 5, 6");
  const fs::path lock_file = fs::path(Options().sweep_dir) / "sweep.lock";

  // the first sweep in a child process, which holds the folder's lock while its runs go on
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      RunSweep(spec, Options(1));
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  const std::string holder = std::to_string(child);
  for (int i = 0; i < 2400; ++i) {  // up to 60 s on a loaded machine
    if (fs::exists(lock_file) && io::ReadTextFile(lock_file.string()) == holder + "\n") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_EQ(io::ReadTextFile(lock_file.string()), holder + "\n");

  // a second sweep, resume or not, is refused while the first runs, and names the holder
  SweepOptions resume = Options(2);
  resume.resume = true;
  for (const SweepOptions& second : {Options(2), resume}) {
    try {
      RunSweep(spec, second);
      ADD_FAILURE() << "a second sweep into a locked folder ran";
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), HasSubstr("another sweep (pid " + holder + ") is writing this folder"));
    }
  }

  // the first sweep finished every run, each started once, with nothing removed under it
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(Starts().size(), 6u);
  const auto table = Table();
  ASSERT_EQ(table.size(), 6u);
  for (const auto& [id, row] : table) {
    EXPECT_EQ(std::get<std::string>(row.at("status")), "ok") << id;
    EXPECT_TRUE(fs::exists(RunMetricsPath(RunDir(Options().sweep_dir, id)))) << id;
  }

  // the lock died with its holder: a resume now runs, and has nothing left to do
  EXPECT_EQ(RunSweep(spec, resume).skipped, 6);
}

TEST_F(SweepRunnerTest, ARefusedSweepChangesNothingInTheFolder) {
  RunSweep(Spec("ok", "1"), Options());
  const fs::path sweep_dir = Options().sweep_dir;
  const auto before = FolderBytes(sweep_dir);
  ASSERT_TRUE(before.count("results.sqlite"));

  // without --resume; and a resume whose new matrix key would add a column and renames the runs
  EXPECT_THROW(RunSweep(Spec("ok", "1"), Options()), std::exception);
  SweepOptions resume = Options();
  resume.resume = true;
  const SweepSpec changed = ParseSweepSpec(
      "{scenarios: [s.yaml], pipelines: [p.yaml], matrix: {mode: [ok], extra: [a]}, seeds: [1]}",
      "test.yaml",
      "");
  try {
    RunSweep(changed, resume);
    ADD_FAILURE() << "a resume of a changed study ran";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("is recorded but not in this sweep"));
  }
  // every file has the same bytes, results.sqlite included; sweep.lock aside, which names the
  // last sweep that held the folder
  auto after = FolderBytes(sweep_dir);
  after.erase("sweep.lock");
  auto expected = before;
  expected.erase("sweep.lock");
  EXPECT_EQ(after, expected);
  EXPECT_EQ(Starts().size(), 1u);
}

}  // namespace
}  // namespace rgbdlab::eval
