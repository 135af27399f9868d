// End-to-end tests of `rgbdlab run`: simulate + slam + evaluate in one process, with the real
// binary on a short turntable scenario and the rgbd_icp pipeline.

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kFrames = 10;
constexpr const char* kScenario = "scenes/scenarios/lab_turntable_45.yaml";
constexpr const char* kPipeline = "slam/configs/rgbd_icp_raw.yaml";

using test::CommandResult;
using test::RunRgbdlab;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_run_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string RunCommand(const fs::path& out, const std::string& extra = "") {
  return std::string("run ") + kScenario + " -c " + kPipeline + " -o " + out.string() +
         " --frames " + std::to_string(kFrames) + " " + extra;
}

// frames.csv without its seventh column (time_ms), which is measured and so differs between runs
std::string WithoutTimes(const std::string& csv) {
  std::string out;
  size_t start = 0;
  while (start < csv.size()) {
    size_t end = csv.find('\n', start);
    if (end == std::string::npos) end = csv.size();
    const std::string line = csv.substr(start, end - start);
    size_t time_start = 0;
    for (int comma = 0; comma < 6 && time_start != std::string::npos; ++comma) {
      time_start = line.find(',', time_start == 0 ? 0 : time_start + 1);
    }
    const size_t time_end =
        time_start == std::string::npos ? time_start : line.find(',', time_start + 1);
    out += (time_start == std::string::npos
                ? line
                : line.substr(0, time_start) +
                      (time_end == std::string::npos ? "" : line.substr(time_end))) +
           "\n";
    start = end + 1;
  }
  return out;
}

std::vector<std::string> Decisions(const std::string& csv) {
  std::vector<std::string> decisions;
  size_t start = csv.find('\n') + 1;
  while (start < csv.size()) {
    const size_t comma = csv.find(',', start);
    const size_t next = csv.find(',', comma + 1);
    decisions.push_back(csv.substr(comma + 1, next - comma - 1));
    start = csv.find('\n', start) + 1;
    if (start == 0) break;
  }
  return decisions;
}

class Run : public ::testing::Test {};

TEST_F(Run, WritesDatasetAndResultWithMetricsDeterministically) {
  const fs::path root = TempDir("layout");
  const fs::path out = root / "a";
  const CommandResult r = RunRgbdlab(RunCommand(out, "--threads 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // the dataset, as `rgbdlab simulate` writes it
  for (const char* f : {"rgb.txt",
                        "depth.txt",
                        "groundtruth.txt",
                        "calibration.yaml",
                        "scene.ply",
                        "objects.yaml",
                        "scenario.yaml",
                        "meta.json"}) {
    EXPECT_TRUE(fs::exists(out / "dataset" / f)) << f;
  }
  // the result, as `rgbdlab slam` writes it, plus the one metrics.json
  for (const char* f :
       {"trajectory.txt", "map.ply", "frames.csv", "pipeline.yaml", "metrics.json"}) {
    EXPECT_TRUE(fs::exists(out / "result" / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  EXPECT_TRUE(fs::exists(out / "run.json"));

  const nlohmann::json j =
      nlohmann::json::parse(io::ReadTextFile((out / "result" / "metrics.json").string()));
  EXPECT_EQ(j.size(), 10u);  // INTERFACE.md's six, overlap, loop_closures, fusion, dynamic
  EXPECT_TRUE(j["loop_closures"].is_null());  // no back end
  EXPECT_TRUE(j["fusion"].is_null());         // no EKF
  EXPECT_TRUE(j["dynamic"].is_null());        // no elimination
  EXPECT_EQ(j["overlap"]["pairs"], kFrames - 1);
  EXPECT_TRUE(fs::exists(out / "result" / "map_error.ply"));
  EXPECT_EQ(j["decisions"]["frames"], kFrames);
  EXPECT_EQ(j["decisions"]["dropped_pct"], 0.0);
  EXPECT_EQ(j["ate"]["pairs"], kFrames);
  EXPECT_LT(j["ate"]["rmse_m"].get<double>(), 0.05);
  EXPECT_GT(j["map"]["precision"].get<double>(), 0.5);
  EXPECT_GT(j["integrity"].get<double>(), 0.3);
  EXPECT_TRUE(j["timing"]["realtime_factor"].is_number());

  // `rgbdlab evaluate` on the same folders gives the same metrics
  const fs::path again = root / "again.json";
  const CommandResult e = RunRgbdlab("evaluate " + (out / "dataset").string() + " " +
                                     (out / "result").string() + " -o " + again.string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_EQ(nlohmann::json::parse(io::ReadTextFile(again.string())), j);

  // the same run with another thread count gives the same bytes, except the measured times
  const CommandResult b = RunRgbdlab(RunCommand(root / "b", "--threads 2"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  for (const char* f : {"trajectory.txt", "map.ply"}) {
    EXPECT_EQ(io::ReadTextFile((out / "result" / f).string()),
              io::ReadTextFile((root / "b" / "result" / f).string()))
        << f;
  }
  EXPECT_EQ(WithoutTimes(io::ReadTextFile((out / "result" / "frames.csv").string())),
            WithoutTimes(io::ReadTextFile((root / "b" / "result" / "frames.csv").string())));
}

// the corridor robot: odometry and localizer poses, and the 3DLM mapper that uses them
std::string CorridorRun(const fs::path& out, const std::string& extra = "") {
  return "run scenes/scenarios/corridor_3dlm.yaml -c slam/configs/3dlm_icp.yaml -o " +
         out.string() + " --frames 6 --set robot.max_linear_mps=0.2 " + extra;
}

TEST_F(Run, GivesWhatSlamGivesOnItsDatasetAndReusingTheDatasetChangesNothing) {
  const fs::path root = TempDir("reuse");
  const CommandResult a = RunRgbdlab(CorridorRun(root / "a"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const fs::path dataset = root / "a" / "dataset";

  // `rgbdlab slam` on the run's dataset: the pipeline saw each frame as the dataset holds it
  const CommandResult s = RunRgbdlab("slam " + dataset.string() +
                                     " -c slam/configs/3dlm_icp.yaml -o " + (root / "s").string());
  ASSERT_EQ(s.exit_code, 0) << s.output;
  // the same run on the same dataset, hard-linked instead of simulated again
  const CommandResult r =
      RunRgbdlab(CorridorRun(root / "r", "--reuse-dataset " + dataset.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("simulating")));
  for (const char* f : {"trajectory.txt", "map.ply"}) {
    const std::string expected = io::ReadTextFile((root / "a" / "result" / f).string());
    EXPECT_EQ(io::ReadTextFile((root / "s" / f).string()), expected) << f;
    EXPECT_EQ(io::ReadTextFile((root / "r" / "result" / f).string()), expected) << f;
  }
  const std::string frames = io::ReadTextFile((root / "a" / "result" / "frames.csv").string());
  EXPECT_EQ(WithoutTimes(io::ReadTextFile((root / "s" / "frames.csv").string())),
            WithoutTimes(frames));
  EXPECT_EQ(WithoutTimes(io::ReadTextFile((root / "r" / "result" / "frames.csv").string())),
            WithoutTimes(frames));
  for (const char* f : {"depth.txt", "odometry.txt", "localizer.txt", "scene.ply"}) {
    EXPECT_TRUE(fs::equivalent(dataset / f, root / "r" / "dataset" / f)) << f;  // linked
  }

  // a dataset of other overrides is no stand-in: the run says so and simulates its own
  const CommandResult other = RunRgbdlab(CorridorRun(
      root / "o", "--set robot.max_angular_dps=40 --reuse-dataset " + dataset.string()));
  ASSERT_EQ(other.exit_code, 0) << other.output;
  EXPECT_THAT(other.output,
              HasSubstr("simulating, as " + dataset.string() +
                        " was made by another scenario or other overrides"));
  EXPECT_FALSE(fs::equivalent(dataset / "depth.txt", root / "o" / "dataset" / "depth.txt"));
  EXPECT_NE(io::ReadTextFile((root / "o" / "dataset" / "scenario.yaml").string()),
            io::ReadTextFile((dataset / "scenario.yaml").string()));
}

TEST_F(Run, RealtimeWithALargeSlowdownDropsFrames) {
  const fs::path out = TempDir("realtime") / "run";
  const CommandResult r = RunRgbdlab(RunCommand(out, "--realtime --slowdown 1000"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = io::ReadTextFile((out / "result" / "frames.csv").string());
  const std::vector<std::string> decisions = Decisions(csv);
  ASSERT_EQ(decisions.size(), static_cast<size_t>(kFrames));
  // the first frame is processed; a frame takes far longer than the whole sweep, so the rest drop
  EXPECT_NE(decisions.front(), "dropped");
  EXPECT_EQ(std::count(decisions.begin(), decisions.end(), "dropped"), kFrames - 1) << csv;
  const Trajectory estimate = io::ReadTumTrajectory((out / "result" / "trajectory.txt").string());
  EXPECT_LE(estimate.size(), 1u);
  // the dataset still holds every frame the sensor recorded
  const Trajectory truth = io::ReadTumTrajectory((out / "dataset" / "groundtruth.txt").string());
  EXPECT_EQ(truth.size(), static_cast<size_t>(kFrames));

  const nlohmann::json j =
      nlohmann::json::parse(io::ReadTextFile((out / "result" / "metrics.json").string()));
  EXPECT_NEAR(j["decisions"]["dropped_pct"].get<double>(), 100.0 * (kFrames - 1) / kFrames, 1e-9);
  EXPECT_TRUE(j["ate"]["rmse_m"].is_null());
  EXPECT_LT(j["timing"]["realtime_factor"].get<double>(), 1.0);
}

TEST_F(Run, BadArgumentsAreOneLineErrors) {
  const fs::path out = TempDir("errors") / "run";
  CommandResult r = RunRgbdlab(RunCommand(out, "--slowdown 0"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--slowdown"));
  r = RunRgbdlab(std::string("run ") + kScenario + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("-c PIPELINE.yaml is required"));
  r = RunRgbdlab(RunCommand(out, "--pipeline-set rgbd_icp.no_such_key=1"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("no_such_key"));
  EXPECT_FALSE(fs::exists(out / "result"));
}

}  // namespace
}  // namespace rgbdlab
