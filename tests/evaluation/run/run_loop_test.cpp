// The run loop as a library: RunPipeline over the simulator, a dataset folder and frames with
// made-up stamps; the real-time rule; and the in-memory evaluation against the folder one.

#include "evaluation/run/run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <system_error>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/run/result_folder.hpp"
#include "evaluation/run/simulator_source.hpp"
#include "sim/simulator.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kFrames = 6;
constexpr const char* kScenario = "scenes/scenarios/lab_turntable_45.yaml";
// a pipeline with a back end, so that loops.csv is written and scored too
constexpr const char* kPipeline = "slam/configs/rgbd_slam_raw.yaml";

// one folder per process: ctest runs each test in a process of its own, several at once
fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rgbdlab_run_loop_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

slam::PipelineConfig PipelineConfig() {
  return LoadYaml<slam::PipelineConfig>(kPipeline);
}

// frames handed out from memory, as a device would stream them
class VectorSource final : public io::FrameSource {
 public:
  explicit VectorSource(std::vector<SensorFrame> frames) : frames_(std::move(frames)) {}
  std::optional<SensorFrame> Next() override {
    if (next_ == frames_.size()) return std::nullopt;
    return frames_[next_++];
  }
  std::size_t size_hint() const override { return frames_.size(); }

 private:
  std::vector<SensorFrame> frames_;
  std::size_t next_ = 0;
};

// one simulated run, shared by the tests: the dataset it wrote and what the pipeline made of it
class RunLoop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path root = TempDir("suite");
    dataset_ = new std::string((root / "dataset").string());
    sim::Simulator simulator(sim::LoadScenario(kScenario, {"frames=" + std::to_string(kFrames)}));
    SimulatedDatasetWriter writer(*dataset_, simulator, 0);
    SimulatorSource source(simulator, writer);
    slam::Pipeline pipeline(PipelineConfig());
    simulated_ = new RunResult(RunPipeline(source, pipeline, {}));
    writer.Finish(kScenario, 0.0);
  }
  static void TearDownTestSuite() {
    delete simulated_;
    delete dataset_;
    std::error_code ec;
    fs::remove_all(TempDir("suite").parent_path(), ec);
  }

  // the dataset's frames, from its folder
  static std::vector<SensorFrame> DatasetFrames() {
    io::DatasetReader reader(*dataset_);
    std::vector<SensorFrame> frames;
    while (auto frame = reader.Next()) frames.push_back(std::move(*frame));
    return frames;
  }

  static RunResult Run(io::FrameSource& source, const RunOptions& options) {
    slam::Pipeline pipeline(PipelineConfig());
    return RunPipeline(source, pipeline, options);
  }

  static std::string* dataset_;
  static RunResult* simulated_;
};

std::string* RunLoop::dataset_ = nullptr;
RunResult* RunLoop::simulated_ = nullptr;

TEST(RunOptions, DefaultsAreValid) {
  EXPECT_FALSE(RunOptions().Validate().has_value());
  EXPECT_FALSE(RunOptions().realtime);
  EXPECT_EQ(RunOptions().clock, Clock::kWall);
}

TEST(RunOptions, RejectsInvalid) {
  for (const double slowdown : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    RunOptions options;
    options.slowdown = slowdown;
    EXPECT_THAT(options.Validate().value_or(""), HasSubstr("RunOptions::slowdown")) << slowdown;
    VectorSource empty({});
    slam::Pipeline pipeline(PipelineConfig());
    EXPECT_THROW(RunPipeline(empty, pipeline, options), std::invalid_argument);
  }
}

TEST_F(RunLoop, GivesOneFrameStatsPerInputFrameInOrder) {
  const std::vector<SensorFrame> frames = DatasetFrames();
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
  ASSERT_EQ(simulated_->frames.size(), frames.size());
  size_t processed = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(simulated_->frames[i].index, frames[i].index);
    EXPECT_EQ(simulated_->frames[i].stamp_ns, frames[i].stamp_ns);
    EXPECT_NE(simulated_->frames[i].decision, slam::FrameDecision::kDropped);
    if (simulated_->frames[i].decision != slam::FrameDecision::kSkipped) ++processed;
  }
  EXPECT_GT(processed, 0u);
  EXPECT_EQ(simulated_->estimate.trajectory.size(), processed);
  EXPECT_FALSE(simulated_->estimate.map.points.empty());
}

TEST_F(RunLoop, TheSimulatorGivesWhatItsDatasetFolderGives) {
  io::DatasetReader reader(*dataset_);
  const RunResult from_folder = Run(reader, {});
  EXPECT_EQ(io::FormatTumTrajectory(from_folder.estimate.trajectory),
            io::FormatTumTrajectory(simulated_->estimate.trajectory));
  EXPECT_EQ(from_folder.estimate.map.points, simulated_->estimate.map.points);
  ASSERT_EQ(from_folder.frames.size(), simulated_->frames.size());
  for (size_t i = 0; i < from_folder.frames.size(); ++i) {
    EXPECT_EQ(from_folder.frames[i].decision, simulated_->frames[i].decision) << i;
    EXPECT_EQ(from_folder.frames[i].points_used, simulated_->frames[i].points_used) << i;
  }
}

TEST_F(RunLoop, ReportsProgressBeforeAndAfterEveryFrame) {
  VectorSource source(DatasetFrames());
  std::vector<std::pair<long, long>> calls;
  RunOptions options;
  options.progress = [&](long done, long expected) {
    calls.emplace_back(done, expected);
  };
  Run(source, options);
  ASSERT_EQ(calls.size(), static_cast<size_t>(kFrames + 1));
  for (long i = 0; i <= kFrames; ++i) {
    EXPECT_EQ(calls[i], std::make_pair(i, static_cast<long>(kFrames)));
  }
}

TEST_F(RunLoop, RealtimeDropsTheFramesThatArriveWhileThePipelineIsBusy) {
  std::vector<SensorFrame> frames = DatasetFrames();
  RunOptions realtime;
  realtime.realtime = true;

  // a nanosecond apart: every frame after the first arrives while the first is processed
  for (size_t i = 0; i < frames.size(); ++i) frames[i].stamp_ns = static_cast<TimestampNs>(i);
  VectorSource close(frames);
  const RunResult dropped = Run(close, realtime);
  ASSERT_EQ(dropped.frames.size(), frames.size());
  EXPECT_NE(dropped.frames[0].decision, slam::FrameDecision::kDropped);
  for (size_t i = 1; i < frames.size(); ++i) {
    const slam::FrameStats& f = dropped.frames[i];
    EXPECT_EQ(f.decision, slam::FrameDecision::kDropped) << i;
    EXPECT_EQ(f.index, frames[i].index);
    EXPECT_EQ(f.stamp_ns, frames[i].stamp_ns);
    EXPECT_EQ(f.time_ms, -1.0);
    EXPECT_EQ(f.points_in, -1);
  }
  EXPECT_LE(dropped.estimate.trajectory.size(), 1u);

  // without the real-time rule the same frames are all processed
  VectorSource close_again(frames);
  const RunResult all = Run(close_again, {});
  EXPECT_EQ(std::count_if(all.frames.begin(),
                          all.frames.end(),
                          [](const slam::FrameStats& f) {
                            return f.decision == slam::FrameDecision::kDropped;
                          }),
            0);

  // a thousand seconds apart: the pipeline is always idle when a frame arrives
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].stamp_ns = static_cast<TimestampNs>(i) * 1'000'000'000'000LL;
  }
  VectorSource far(frames);
  for (const slam::FrameStats& f : Run(far, realtime).frames) {
    EXPECT_NE(f.decision, slam::FrameDecision::kDropped);
  }
}

TEST_F(RunLoop, RealtimeRuleHoldsFrameByFrameWithTheSlowedDownTimes) {
  // 30 Hz stamps and a slowdown that makes a frame take about as long as one to three intervals
  RunOptions options;
  options.realtime = true;
  options.slowdown = 3.0;
  VectorSource source(DatasetFrames());
  const RunResult run = Run(source, options);
  ASSERT_EQ(run.frames.size(), static_cast<size_t>(kFrames));
  std::optional<TimestampNs> busy_until_ns;
  for (const slam::FrameStats& f : run.frames) {
    const bool busy = busy_until_ns && f.stamp_ns < *busy_until_ns;
    EXPECT_EQ(f.decision == slam::FrameDecision::kDropped, busy) << f.index;
    if (!busy) {
      EXPECT_GT(f.time_ms, 0.0);
      busy_until_ns = f.stamp_ns + static_cast<TimestampNs>(f.time_ms * 1e6);
    }
  }
}

TEST_F(RunLoop, SlowdownMultipliesTheReportedTimes) {
  RunOptions options;
  options.slowdown = 1e6;  // every frame takes seconds of the emulated computer's time
  VectorSource source(DatasetFrames());
  for (const slam::FrameStats& f : Run(source, options).frames) {
    EXPECT_GT(f.time_ms, 1000.0) << f.index;
  }
}

TEST_F(RunLoop, AnEmptySourceGivesNoFrames) {
  VectorSource empty({});
  const RunResult run = Run(empty, {});
  EXPECT_TRUE(run.frames.empty());
  EXPECT_TRUE(run.estimate.trajectory.empty());
}

TEST_F(RunLoop, ResultAsWrittenIsWhatTheResultFilesReadBackAs) {
  const fs::path result_dir = TempDir("as_written") / "result";
  StagedFolder folder(result_dir.string());
  WriteResultFiles(folder, simulated_->estimate, simulated_->frames, PipelineConfig(), kPipeline);
  folder.Commit();

  const ResultContents memory = ResultAsWritten(simulated_->estimate, simulated_->frames);
  const Trajectory file_trajectory =
      io::ReadTumTrajectory((result_dir / "trajectory.txt").string());
  EXPECT_EQ(memory.trajectory.stamps_ns, file_trajectory.stamps_ns);
  ASSERT_EQ(memory.trajectory.size(), file_trajectory.size());
  for (size_t i = 0; i < file_trajectory.size(); ++i) {
    // exactly, not approximately: the in-memory poses are rounded as the file prints them
    EXPECT_EQ(memory.trajectory.T_parent_body[i].matrix(),
              file_trajectory.T_parent_body[i].matrix())
        << i;
  }
  ASSERT_TRUE(memory.map_points.has_value());
  EXPECT_EQ(*memory.map_points, io::ReadPly((result_dir / "map.ply").string()).vertices);
  const std::vector<FrameRow> rows = ReadFramesCsv((result_dir / "frames.csv").string());
  ASSERT_EQ(memory.frames.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(memory.frames[i].time_ms, rows[i].time_ms) << i;
    EXPECT_EQ(memory.frames[i].fitness, rows[i].fitness) << i;
    EXPECT_EQ(memory.frames[i].decision, rows[i].decision) << i;
  }
  ASSERT_TRUE(simulated_->estimate.has_backend);
  ASSERT_TRUE(memory.loops.has_value());
  EXPECT_EQ(memory.loops->size(), ReadLoopsCsv((result_dir / "loops.csv").string()).size());
  EXPECT_EQ(memory.map_frame, "");
}

TEST_F(RunLoop, EvaluateRunEqualsEvaluateFoldersOnTheWrittenResult) {
  const fs::path root = TempDir("evaluate");
  const fs::path result_dir = root / "result";
  StagedFolder folder(result_dir.string());
  WriteResultFiles(folder, simulated_->estimate, simulated_->frames, PipelineConfig(), kPipeline);
  folder.Commit();

  const Evaluation from_folder = EvaluateFolders(*dataset_, result_dir.string());
  const Evaluation in_memory = EvaluateRun(*dataset_, *simulated_);
  ASSERT_TRUE(in_memory.map.has_value()) << in_memory.map_message;
  EXPECT_GT(in_memory.map->points, 0);
  // every field, timing included: frames.csv's times are rounded in memory as the file prints them
  EXPECT_EQ(EvaluationToJson(in_memory).dump(2), EvaluationToJson(from_folder).dump(2));
  WriteMapErrorPly((root / "memory.ply").string(), in_memory);
  WriteMapErrorPly((root / "folder.ply").string(), from_folder);
  EXPECT_EQ(io::ReadTextFile((root / "memory.ply").string()),
            io::ReadTextFile((root / "folder.ply").string()));
}

TEST_F(RunLoop, EvaluateNamesWhatAnInMemoryResultLacks) {
  ResultContents result = ResultAsWritten(simulated_->estimate, simulated_->frames);
  result.map_points.reset();
  try {
    Evaluate(*dataset_, result);
    FAIL() << "a dataset with scene.ply needs the result's map";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("the result has no map"));
  }
  EXPECT_THROW(Evaluate("/nonexistent/dataset", result), std::exception);
}

}  // namespace
}  // namespace rgbdlab::eval
