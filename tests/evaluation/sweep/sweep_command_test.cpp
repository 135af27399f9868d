// End to end through the real binary: `rgbdlab sweep` runs `rgbdlab run` processes and
// `rgbdlab report` writes the report. Skipped while `rgbdlab run` is not in the binary.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "core/io/file_io.hpp"
#include "evaluation/sweep/results_store.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr const char* kBinary = RGBDLAB_BINARY;

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SweepCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / "sweep_command_test" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // a sweep file beside the output; scenario and pipeline paths are absolute (tests run in the
  // source tree)
  std::string WriteSweep(const std::string& matrix, const std::string& seeds = "[1]") const {
    const std::string path = (dir_ / "study.yaml").string();
    std::ofstream(path) << "name: e2e\n"
                        << "scenarios: ["
                        << (fs::current_path() / "scenes/scenarios/lab_desk_pair.yaml").string()
                        << "]\n"
                        << "pipelines: ["
                        << (fs::current_path() / "slam/configs/rgbd_icp_raw.yaml").string() << "]\n"
                        << "matrix: " << matrix << "\n"
                        << "seeds: " << seeds << "\n"
                        << "timeout_s: 300\n";
    return path;
  }

  fs::path dir_;
};

TEST_F(SweepCommandTest, SweepRunsEveryPointAndReportWritesTheReport) {
  const std::string sweep = WriteSweep("{pipeline.rgbd_icp.icp.max_correspondence_m: [0.05, 0.1]}");
  const std::string out = (dir_ / "out").string();
  ASSERT_EQ(Shell(std::string(kBinary) + " sweep " + sweep + " -o " + out + " -j 2 > " +
                  (dir_ / "sweep_log.txt").string() + " 2>&1"),
            0)
      << io::ReadTextFile((dir_ / "sweep_log.txt").string());

  ResultsStore store(out + "/results.sqlite", {});
  const auto runs = store.RecordedRuns();
  ASSERT_EQ(runs.size(), 2u);
  const auto columns = store.Columns();
  const auto ate = std::find(columns.begin(), columns.end(), "ate_rmse_m") - columns.begin();
  for (const auto& row : store.Rows()) {
    const std::string id = std::get<std::string>(row[0]);
    EXPECT_EQ(runs.at(id), "ok") << io::ReadTextFile(out + "/runs/" + id + "/log.txt");
    EXPECT_TRUE(std::holds_alternative<double>(row[static_cast<size_t>(ate)])) << id;
    EXPECT_TRUE(fs::exists(out + "/runs/" + id + "/result/metrics.json"));
    EXPECT_TRUE(fs::exists(out + "/runs/" + id + "/dataset/groundtruth.txt"));
  }

  // the two points differ only in the pipeline: the second reuses the first's dataset
  const auto ids = [&] {
    std::vector<std::string> v;
    for (const auto& [id, status] : runs) v.push_back(id);
    std::sort(v.begin(), v.end());
    return v;
  }();
  EXPECT_TRUE(fs::equivalent(out + "/runs/" + ids[0] + "/dataset/depth.txt",
                             out + "/runs/" + ids[1] + "/dataset/depth.txt"));
  EXPECT_THAT(io::ReadTextFile(out + "/runs/" + ids[1] + "/log.txt"),
              HasSubstr("--reuse-dataset " + out + "/runs/" + ids[0] + "/dataset"));

  // resuming a finished sweep runs nothing
  EXPECT_EQ(Shell(std::string(kBinary) + " sweep " + sweep + " -o " + out + " --resume > " +
                  (dir_ / "resume_log.txt").string() + " 2>&1"),
            0);
  EXPECT_THAT(io::ReadTextFile((dir_ / "resume_log.txt").string()), HasSubstr("2 already done"));

  // the report (python3-matplotlib, which ci/setup.sh installs)
  const std::string report = (dir_ / "report").string();
  ASSERT_EQ(Shell(std::string(kBinary) + " report " + out + " -o " + report), 0);
  const std::string md = io::ReadTextFile(report + "/report.md");
  EXPECT_THAT(md, HasSubstr("## Findings"));
  EXPECT_THAT(md, HasSubstr("2 runs: 2 ok"));
  EXPECT_TRUE(fs::exists(report + "/trajectories.png"));
  EXPECT_TRUE(fs::exists(report + "/param_pipeline.rgbd_icp.icp.max_correspondence_m.png"));
}

TEST_F(SweepCommandTest, AnUnknownKeyStopsTheSweepBeforeAnyRun) {
  const std::string sweep = WriteSweep("{robot.no_such_key: [1]}");
  const std::string out = (dir_ / "out").string();
  const std::string log = (dir_ / "log.txt").string();
  EXPECT_NE(Shell(std::string(kBinary) + " sweep " + sweep + " -o " + out + " > " + log + " 2>&1"),
            0);
  EXPECT_THAT(io::ReadTextFile(log), HasSubstr("no_such_key"));
  EXPECT_FALSE(fs::exists(out + "/runs"));
}

}  // namespace
}  // namespace rgbdlab::eval
