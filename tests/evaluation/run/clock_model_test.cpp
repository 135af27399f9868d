// The modelled clock: the clock model file, its fit, the work the pipeline counts, and real-time
// runs that drop the same frames whatever else loads the machine.

#include "evaluation/run/clock_model.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <system_error>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "evaluation/run/run_loop.hpp"
#include "evaluation/run/simulator_source.hpp"
#include "sim/simulator.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

ClockModel SomeCosts() {
  ClockModel m;
  m.name = "test";
  m.frame_ns = 1e6;
  m.pixel_ns = 2.0;
  m.filter_point_ns = 3.0;
  m.neighbour_search_ns = 50.0;
  m.projective_pair_ns = 7.0;
  m.searched_pair_ns = 300.0;
  m.keypoint_ns = 900.0;
  m.descriptor_comparison_ns = 11.0;
  m.ransac_test_ns = 13.0;
  m.map_point_ns = 17.0;
  m.loop_candidate_ns = 19.0;
  return m;
}

TEST(ClockModel, DefaultsAreValid) {
  EXPECT_FALSE(ClockModel().Validate().has_value());
}

TEST(ClockModel, RejectsInvalid) {
  ClockModel m = SomeCosts();
  m.searched_pair_ns = -1.0;
  EXPECT_THAT(m.Validate().value_or(""), HasSubstr("ClockModel::searched_pair_ns"));
  m = SomeCosts();
  m.keypoint_ns = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(m.Validate().value_or(""), HasSubstr("ClockModel::keypoint_ns"));
  m = SomeCosts();
  m.name = "";
  EXPECT_THAT(m.Validate().value_or(""), HasSubstr("ClockModel::name"));
}

TEST(ClockModel, YamlRoundTrip) {
  ClockModel m = SomeCosts();
  m.fit.frames = 12;
  m.fit.r2 = 0.75;
  const std::string yaml = SaveYaml(m);
  ClockModel back;
  ReadConfig(ParseYaml(yaml, "model.yaml"), "model.yaml", &back);
  EXPECT_EQ(SaveYaml(back), yaml);
}

TEST(ClockModel, ChargesEachCountItsUnitCost) {
  slam::WorkCounts w;
  w.pixels = 307200;
  w.filter_points = 1000;
  w.neighbour_searches = 10;
  w.projective_pairs = 20000;
  w.searched_pairs = 30;
  w.keypoints = 400;
  w.descriptor_comparisons = 160000;
  w.ransac_tests = 5000;
  w.map_points = 700;
  w.loop_candidates = 2;
  const double ns = 1e6 + 2.0 * 307200 + 3.0 * 1000 + 50.0 * 10 + 7.0 * 20000 + 300.0 * 30 +
                    900.0 * 400 + 11.0 * 160000 + 13.0 * 5000 + 17.0 * 700 + 19.0 * 2;
  EXPECT_NEAR(ModelledFrameMs(SomeCosts(), w), ns * 1e-6, 1e-12);
  EXPECT_NEAR(ModelledFrameMs(SomeCosts(), {}), 1.0, 1e-12);  // an idle frame: frame_ns alone
}

// frames whose counts vary independently (seeded draws), timed by `truth`
std::vector<ClockSample> SamplesOf(const ClockModel& truth, int n) {
  std::mt19937_64 rng(7);
  const auto draw = [&](std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
  };
  std::vector<ClockSample> samples;
  for (int i = 0; i < n; ++i) {
    slam::WorkCounts w;
    w.pixels = draw(300000, 700000);
    w.filter_points = draw(50000, 300000);
    w.neighbour_searches = draw(0, 40000);
    w.projective_pairs = draw(20000, 200000);
    w.searched_pairs = draw(0, 10000);
    w.keypoints = draw(200, 500);
    w.descriptor_comparisons = draw(40000, 250000);
    w.ransac_tests = draw(0, 300000);
    w.map_points = draw(0, 80000);
    samples.push_back({w, ModelledFrameMs(truth, w)});
  }
  return samples;
}

TEST(FitClockModel, RecoversTheCostsThatMadeTheTimes) {
  const ClockModel truth = SomeCosts();
  const ClockModel fit = FitClockModel(SamplesOf(truth, 60));
  EXPECT_NEAR(fit.frame_ns, truth.frame_ns, 1e-3 * truth.frame_ns);
  EXPECT_NEAR(fit.filter_point_ns, truth.filter_point_ns, 1e-3 * truth.filter_point_ns);
  EXPECT_NEAR(fit.projective_pair_ns, truth.projective_pair_ns, 1e-3 * truth.projective_pair_ns);
  EXPECT_NEAR(fit.searched_pair_ns, truth.searched_pair_ns, 1e-3 * truth.searched_pair_ns);
  EXPECT_NEAR(fit.keypoint_ns, truth.keypoint_ns, 1e-3 * truth.keypoint_ns);
  EXPECT_NEAR(fit.ransac_test_ns, truth.ransac_test_ns, 1e-3 * truth.ransac_test_ns);
  EXPECT_NEAR(fit.map_point_ns, truth.map_point_ns, 1e-3 * truth.map_point_ns);
  EXPECT_EQ(fit.loop_candidate_ns, 0.0);  // no sample tried a loop candidate
  EXPECT_EQ(fit.fit.frames, 60);
  EXPECT_LT(fit.fit.rms_residual_ms, 1e-6);
  EXPECT_NEAR(fit.fit.r2, 1.0, 1e-9);
}

TEST(FitClockModel, KeepsEveryCostNonNegative) {
  // times that fall as map points rise: unconstrained least squares would price them below 0
  std::vector<ClockSample> samples;
  for (int i = 0; i < 20; ++i) {
    slam::WorkCounts w;
    w.pixels = 1000 * (i + 1);
    w.map_points = 100 * (i % 5);
    samples.push_back({w, 1e-3 * w.pixels - 1e-3 * w.map_points + 5.0});
  }
  const ClockModel fit = FitClockModel(samples);
  EXPECT_FALSE(fit.Validate().has_value());
  EXPECT_EQ(fit.map_point_ns, 0.0);
  EXPECT_GT(fit.pixel_ns, 0.0);
  EXPECT_GT(fit.fit.rms_residual_ms, 0.0);
}

TEST(FitClockModel, RefusesFewerFramesThanCosts) {
  EXPECT_THROW(FitClockModel(SamplesOf(SomeCosts(), 3)), std::invalid_argument);
}

// a few frames of the turntable through the bionic front end
class ModelledClock : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dataset_ = new std::string(
        (fs::temp_directory_path() / ("rgbdlab_clock_model_test_" + std::to_string(::getpid())))
            .string());
    const char* scenario = "scenes/scenarios/lab_turntable_45.yaml";
    sim::Simulator simulator(sim::LoadScenario(scenario, {"frames=10"}));
    SimulatedDatasetWriter writer(*dataset_, simulator, 0);
    SimulatorSource source(simulator, writer);
    while (source.Next()) {
    }
    writer.Finish(scenario, 0.0);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*dataset_, ec);
    delete dataset_;
  }
  static RunResult Run(const RunOptions& options) {
    io::DatasetReader reader(*dataset_);
    slam::Pipeline pipeline(LoadYaml<slam::PipelineConfig>("slam/configs/rgbd_icp_bionic.yaml"));
    return RunPipeline(reader, pipeline, options);
  }
  static std::string* dataset_;
};

std::string* ModelledClock::dataset_ = nullptr;

TEST_F(ModelledClock, CountsThePixelsOfEachCloudItMakes) {
  const RunResult run = Run({});
  ASSERT_FALSE(run.frames.empty());
  // the first frame: its cloud, and as the first keyframe its organised cloud and its map cloud
  // of every 2nd pixel, 640 x 480
  const slam::WorkCounts& first = run.frames[0].work;
  EXPECT_EQ(first.pixels, 640 * 480 + 640 * 480 + 320 * 240);
  EXPECT_GT(first.map_points, 0);
  EXPECT_GT(first.keypoints, 0);
  // later frames are aligned: pairs were tried, at least every point once per level's step
  for (size_t i = 1; i < run.frames.size(); ++i) {
    const slam::FrameStats& f = run.frames[i];
    EXPECT_GE(f.work.pixels, 640 * 480) << i;
    EXPECT_GE(f.work.projective_pairs, f.points_used) << i;
    EXPECT_GT(f.work.descriptor_comparisons, 0) << i;
  }
}

TEST_F(ModelledClock, DropsTheSameFramesUnderAnyLoad) {
  // unit costs that make a frame last about two sensor intervals
  ClockModel model;
  model.name = "slow";
  model.pixel_ns = 100.0;  // 640 x 480 pixels: 31 ms and more per frame
  model.projective_pair_ns = 200.0;
  RunOptions options;
  options.realtime = true;
  options.clock = Clock::kModelled;
  options.clock_model = model;
  const RunResult idle = Run(options);

  // the same run while two threads spin beside it
  std::atomic<bool> stop{false};
  std::vector<std::thread> load;
  for (int t = 0; t < 2; ++t) {
    load.emplace_back([&] {
      volatile double x = 0.0;
      while (!stop.load()) x = x + 1.0;
    });
  }
  const RunResult loaded = Run(options);
  stop = true;
  for (std::thread& t : load) t.join();

  ASSERT_EQ(idle.frames.size(), loaded.frames.size());
  int dropped = 0;
  std::optional<TimestampNs> busy_until_ns;
  for (size_t i = 0; i < idle.frames.size(); ++i) {
    const slam::FrameStats& a = idle.frames[i];
    const slam::FrameStats& b = loaded.frames[i];
    EXPECT_EQ(a.decision, b.decision) << i;
    EXPECT_EQ(a.time_ms, b.time_ms) << i;
    // the real-time rule on the modelled times
    const bool busy = busy_until_ns && a.stamp_ns < *busy_until_ns;
    EXPECT_EQ(a.decision == slam::FrameDecision::kDropped, busy) << i;
    if (busy) {
      ++dropped;
    } else {
      EXPECT_DOUBLE_EQ(a.time_ms, ModelledFrameMs(model, a.work)) << i;
      busy_until_ns = a.stamp_ns + static_cast<TimestampNs>(a.time_ms * 1e6);
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, static_cast<int>(idle.frames.size()) - 1);
  EXPECT_EQ(idle.clock, Clock::kModelled);
  EXPECT_EQ(idle.clock_model, "slow");
}

TEST(Clock, ParsesItsNames) {
  EXPECT_EQ(ParseClock("wall", "--clock"), Clock::kWall);
  EXPECT_EQ(ParseClock("modelled", "--clock"), Clock::kModelled);
  EXPECT_STREQ(ToString(Clock::kModelled), "modelled");
  EXPECT_THROW(ParseClock("modeled", "--clock"), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::eval
