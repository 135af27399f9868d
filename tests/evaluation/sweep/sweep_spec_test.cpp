#include "evaluation/sweep/sweep_spec.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Params = std::vector<std::pair<std::string, std::string>>;

constexpr const char* kSweep = R"(
name: speeds
scenarios: [a.yaml]
pipelines: [p1.yaml, p2.yaml]
matrix:
  robot.max_linear_mps: [0.1, 0.2, 0.3]
  pipeline.icp.max_iterations: [50, 500]
seeds: [7, 8]
set: [sensor.acquisition_hz=2]
timeout_s: 60
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseSweepSpec(text, "study.yaml", "");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpec, ExpansionIsTheOrderedProductOfPipelinesMatrixAndSeeds) {
  const SweepSpec spec = ParseSweepSpec(kSweep, "study.yaml", "/base");
  EXPECT_EQ(spec.name, "speeds");
  EXPECT_EQ(spec.scenarios, std::vector<std::string>{"/base/a.yaml"});
  ASSERT_EQ(spec.matrix.size(), 2u);
  EXPECT_EQ(spec.matrix[0].key, "robot.max_linear_mps");  // file order, not alphabetical
  EXPECT_EQ(CountPoints(spec), 1 * 2 * 3 * 2 * 2);

  const auto points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 24u);
  // pipelines outermost, then the matrix in file order (last key fastest), seeds innermost
  size_t i = 0;
  for (const char* pipeline : {"/base/p1.yaml", "/base/p2.yaml"}) {
    for (const char* speed : {"0.1", "0.2", "0.3"}) {
      for (const char* iterations : {"50", "500"}) {
        for (long long seed : {7LL, 8LL}) {
          const SweepPoint& p = points[i];
          EXPECT_EQ(p.index, static_cast<int>(i));
          EXPECT_EQ(p.pipeline, pipeline) << i;
          EXPECT_EQ(p.params,
                    (Params{{"robot.max_linear_mps", speed},
                            {"pipeline.icp.max_iterations", iterations}}))
              << i;
          EXPECT_EQ(p.seed, seed) << i;
          EXPECT_EQ(p.timeout_s, 60.0);
          ++i;
        }
      }
    }
  }
  std::set<std::string> ids;
  for (const auto& p : points) ids.insert(p.run_id);
  EXPECT_EQ(ids.size(), points.size());
}

TEST(SweepSpec, PointsThatNeedTheSameDatasetNameTheFirstThatMakesIt) {
  const auto points = ExpandSweep(ParseSweepSpec(kSweep, "study.yaml", "/base"));
  int firsts = 0;
  for (const SweepPoint& p : points) {
    // the scenario side is speed x seed: the 6 points of p1 at 50 iterations make the datasets
    const bool makes_it = p.pipeline == "/base/p1.yaml" && p.params[1].second == "50";
    EXPECT_EQ(!p.same_dataset_as.has_value(), makes_it) << p.run_id;
    if (!p.same_dataset_as) {
      ++firsts;
      continue;
    }
    const SweepPoint& first = points.at(static_cast<size_t>(*p.same_dataset_as));
    EXPECT_LT(first.index, p.index);
    EXPECT_FALSE(first.same_dataset_as.has_value());
    EXPECT_EQ(first.scenario_overrides, p.scenario_overrides) << p.run_id;
  }
  EXPECT_EQ(firsts, 6);
  const auto argv = RunCommandLine(points[1], "/bin/rgbdlab", "/out/b", "/out/a/dataset");
  ASSERT_GE(argv.size(), 2u);
  EXPECT_EQ(argv[argv.size() - 2], "--reuse-dataset");
  EXPECT_EQ(argv.back(), "/out/a/dataset");
  EXPECT_EQ(RunCommandLine(points[1], "/bin/rgbdlab", "/out/b").size(), argv.size() - 2);
}

TEST(SweepSpec, RunIdsAreStableAndReadable) {
  const auto a = ExpandSweep(ParseSweepSpec(kSweep, "study.yaml", "/base"));
  const auto b = ExpandSweep(ParseSweepSpec(kSweep, "study.yaml", "/base"));
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].run_id, b[i].run_id);
  EXPECT_EQ(a[0].run_id, "0000_a_p1_max_linear_mps0.1_max_iterations50_s7");
  EXPECT_EQ(a[23].run_id, "0023_a_p2_max_linear_mps0.3_max_iterations500_s8");
}

TEST(SweepSpec, KeysGoToTheScenarioOrThePipeline) {
  const SweepSpec spec = ParseSweepSpec(R"(
scenarios: [s.yaml]
pipelines: [p.yaml]
matrix:
  scenario.frames: [5]
  pipeline.voxel_m: [0.02]
  realtime: [true]
  sensor.acquisition_hz: [1]
set: [sensor.acquisition_hz=2, pipeline.voxel_m=0.05]
)",
                                        "study.yaml",
                                        "/base");
  const auto points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 1u);
  const SweepPoint& p = points[0];
  // fixed overrides first, so a swept value applied later wins
  EXPECT_THAT(p.scenario_overrides,
              ElementsAre("sensor.acquisition_hz=2", "frames=5", "sensor.acquisition_hz=1"));
  EXPECT_THAT(p.pipeline_overrides, ElementsAre("voxel_m=0.05", "voxel_m=0.02"));
  EXPECT_TRUE(p.realtime);
  EXPECT_FALSE(p.seed.has_value());
  EXPECT_THAT(RunCommandLine(p, "/bin/rgbdlab", "/out/run"),
              ElementsAre("/bin/rgbdlab",
                          "run",
                          "/base/s.yaml",
                          "-c",
                          "/base/p.yaml",
                          "-o",
                          "/out/run",
                          "--realtime",
                          "--set",
                          "sensor.acquisition_hz=2",
                          "--set",
                          "frames=5",
                          "--set",
                          "sensor.acquisition_hz=1",
                          "--pipeline-set",
                          "voxel_m=0.05",
                          "--pipeline-set",
                          "voxel_m=0.02"));
}

TEST(SweepSpec, SeedsBecomeTheScenarioSeed) {
  const auto points = ExpandSweep(
      ParseSweepSpec("{scenarios: [s.yaml], pipelines: [p.yaml], seeds: [3, 4]}", "x", ""));
  ASSERT_EQ(points.size(), 2u);
  EXPECT_THAT(points[1].scenario_overrides, ElementsAre("seed=4"));
}

TEST(SweepSpec, ListValuesAreFlowYaml) {
  const auto points = ExpandSweep(ParseSweepSpec(
      "{scenarios: [s.yaml], pipelines: [p.yaml], matrix: {rig.offset: [[1, 2, 3]]}}", "x", ""));
  EXPECT_THAT(points[0].scenario_overrides, ElementsAre("rig.offset=[1, 2, 3]"));
}

TEST(SweepSpec, RejectsUnknownTopLevelKeysNamingFileAndKey) {
  const std::string error = ErrorOf("{scenarios: [s.yaml], pipelines: [p.yaml], seed: [1]}");
  EXPECT_THAT(error, HasSubstr("study.yaml"));
  EXPECT_THAT(error, HasSubstr("seed"));
  EXPECT_THAT(error, HasSubstr("unknown key"));
}

TEST(SweepSpec, RejectsInvalid) {
  EXPECT_THAT(ErrorOf("{pipelines: [p.yaml]}"), HasSubstr("scenarios"));
  EXPECT_THAT(ErrorOf("{scenarios: [s.yaml]}"), HasSubstr("pipelines"));
  EXPECT_THAT(ErrorOf("{scenarios: [], pipelines: [p.yaml]}"), HasSubstr("scenarios"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], matrix: {a: []}}"), HasSubstr("matrix.a"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], matrix: {a: 1}}"), HasSubstr("matrix.a"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], matrix: [a]}"), HasSubstr("matrix"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], timeout_s: 0}"), HasSubstr("timeout_s"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], matrix: {seed: [1]}}"), HasSubstr("seeds"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], timeout_s: x}"), HasSubstr("timeout_s"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], seeds: [-1]}"), HasSubstr("seeds"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], set: [novalue]}"), HasSubstr("novalue"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], realtime: maybe}"), HasSubstr("realtime"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], matrix: {realtime: [maybe]}}"),
              HasSubstr("realtime"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], clock: modeled}"), HasSubstr("clock"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], matrix: {clock: [wall, cpu]}}"),
              HasSubstr("matrix.clock"));
  EXPECT_THAT(ErrorOf("{scenarios: [s], pipelines: [p], clock: modelled}"),
              HasSubstr("clock_model"));
}

TEST(SweepSpec, TheClockAndItsModelGoOnEveryRunsCommandLine) {
  const SweepSpec spec = ParseSweepSpec(
      "{scenarios: [s.yaml], pipelines: [p.yaml], realtime: true, clock: modelled, "
      "clock_model: models/laptop.yaml, matrix: {clock: [modelled, wall]}}",
      "study.yaml",
      "/studies");
  EXPECT_EQ(spec.clock_model, "/studies/models/laptop.yaml");
  const std::vector<SweepPoint> points = ExpandSweep(spec);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_THAT(RunCommandLine(points[0], "rgbdlab", "out"),
              ElementsAre("rgbdlab",
                          "run",
                          "/studies/s.yaml",
                          "-c",
                          "/studies/p.yaml",
                          "-o",
                          "out",
                          "--realtime",
                          "--clock",
                          "modelled",
                          "--clock-model",
                          "/studies/models/laptop.yaml"));
  // the wall clock needs no model on the command line; both points share one dataset
  EXPECT_EQ(points[1].clock, "wall");
  EXPECT_EQ(RunCommandLine(points[1], "rgbdlab", "out").size(), 8u);
  EXPECT_EQ(points[1].same_dataset_as, 0);
}

TEST(SweepSpec, LoadResolvesPathsAgainstTheSweepFile) {
  const fs::path dir = fs::path(::testing::TempDir()) / "sweep_spec_test";
  fs::create_directories(dir);
  const fs::path file = dir / "my_study.yaml";
  std::ofstream(file) << "scenarios: [../s.yaml, /abs/s.yaml]\npipelines: [p.yaml]\n";
  const SweepSpec spec = LoadSweepSpec(file.string());
  EXPECT_EQ(spec.name, "my_study");
  EXPECT_EQ(spec.source_path, file.string());
  EXPECT_THAT(spec.scenarios,
              ElementsAre(fs::absolute(dir.parent_path() / "s.yaml").string(), "/abs/s.yaml"));
  EXPECT_THAT(spec.pipelines, ElementsAre(fs::absolute(dir / "p.yaml").string()));
  EXPECT_THROW(LoadSweepSpec((dir / "missing.yaml").string()), std::exception);
}

}  // namespace
}  // namespace rgbdlab::eval
