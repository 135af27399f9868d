// Tests of evaluation/evaluate on hand-written folders: frames.csv parsing and its statistics,
// ghost points, the map-frame rule, a TUM-like dataset without truth files, errors, and
// map_error.ply.

#include "evaluation/evaluate/evaluate.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/frames_csv.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kPctTol = 1e-12;
constexpr const char* kHeader =
    "timestamp,decision,fitness,iterations,points_in,points_used,time_ms\n";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_evaluate_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// a message of the exception `f` throws, or "" when it throws none
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// a camera moving along x at 1 m/s, 10 poses at 10 Hz, the first at `start`
Trajectory Line(const Pose& start) {
  Trajectory t;
  for (int i = 0; i < 10; ++i) {
    Pose T = start;
    T.translation() += Eigen::Vector3d(0.1 * i, 0, 0);
    t.Append(1'000'000'000LL + 100'000'000LL * i, T);
  }
  return t;
}

std::string FramesCsvOf(int n, const char* decision, double time_ms) {
  std::string text = kHeader;
  for (int i = 0; i < n; ++i) {
    char line[128];
    std::snprintf(line,
                  sizeof(line),
                  "%s,%s,0.001,5,1000,500,%.3f\n",
                  io::FormatNsAsSeconds(1'000'000'000LL + 100'000'000LL * i).c_str(),
                  decision,
                  time_ms);
    text += line;
  }
  return text;
}

TEST(EvaluateConfig, DefaultsAreValid) {
  EXPECT_EQ(EvaluateConfig{}.Validate(), std::nullopt);
}

TEST(EvaluateConfig, RejectsInvalid) {
  EvaluateConfig c;
  c.tau_m = 0;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("EvaluateConfig::tau_m"));
  c = {};
  c.sample_spacing_m = -1;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("EvaluateConfig::sample_spacing_m"));
  c = {};
  c.max_truth_frames = 0;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("EvaluateConfig::max_truth_frames"));
  c = {};
  c.map_frame = "camera";
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("EvaluateConfig::map_frame"));
  c = {};
  c.ate.alignment = "affine";
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("EvaluateConfig::ate"));
}

TEST(FramesCsv, DecisionPercentagesOfAHandWrittenFileAreExact) {
  // 8 frames: 4 accepted, 2 rejected, 1 forced, 1 dropped (3DLM Tables 5.4/5.5 style)
  const std::string text = std::string(kHeader) +
                           "0.000000,accepted,0.001,10,300000,20000,12.5\n"
                           "0.033333,accepted,0.002,11,300000,20000,13.5\n"
                           "0.066667,rejected,0.04,30,300000,20000,20\n"
                           "0.100000,dropped,-1,-1,-1,-1,-1\n"
                           "0.133333,rejected,0.05,30,300000,20000,21\n"
                           "0.166667,forced,-1,-1,300000,20000,2\n"
                           "0.200000,accepted,0.001,9,300000,20000,11\n"
                           "0.233333,accepted,0.001,8,300000,20000,10\n";
  const std::vector<FrameRow> rows = ParseFramesCsv(text, "frames.csv");
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[1].stamp_ns, 33'333'000);
  EXPECT_EQ(rows[2].decision, "rejected");
  EXPECT_EQ(rows[2].iterations, 30);
  const DecisionStats d = ComputeDecisionStats(rows);
  EXPECT_EQ(d.frames, 8);
  EXPECT_NEAR(d.accepted_pct, 50.0, kPctTol);
  EXPECT_NEAR(d.rejected_pct, 25.0, kPctTol);
  EXPECT_NEAR(d.forced_pct, 12.5, kPctTol);
  EXPECT_NEAR(d.skipped_pct, 0.0, kPctTol);
  EXPECT_NEAR(d.dropped_pct, 12.5, kPctTol);
}

TEST(FramesCsv, TimingIsTakenOverProcessedFramesOnly) {
  // 5 processed frames of 10, 20, 30, 40, 100 ms and a dropped one, at 10 Hz
  std::string text = kHeader;
  const double times[] = {10, 20, 30, 40, 100};
  for (int i = 0; i < 5; ++i) {
    text += io::FormatNsAsSeconds(100'000'000LL * i) + ",accepted,0,1,1,1," +
            std::to_string(times[i]) + "\n";
  }
  text += "0.500000,dropped,-1,-1,-1,-1,-1\n";
  const TimingStats t = ComputeTimingStats(ParseFramesCsv(text, "frames.csv"));
  EXPECT_EQ(t.processed, 5);
  EXPECT_NEAR(t.frame_ms_mean, 40.0, 1e-9);
  EXPECT_NEAR(t.frame_ms_std, std::sqrt((900 + 400 + 100 + 0 + 3600) / 5.0), 1e-9);
  EXPECT_NEAR(t.frame_ms_p95, 40 + 0.8 * 60, 1e-9);  // numpy.percentile(.., 95)
  EXPECT_NEAR(t.frame_ms_max, 100.0, 1e-12);
  // 6 rows at 10 Hz cover 0.6 s; 0.2 s of processing, and the dropped frame at the 40 ms mean
  EXPECT_NEAR(t.sensor_s, 0.6, 1e-12);
  EXPECT_NEAR(t.processing_s, 0.24, 1e-12);
  EXPECT_NEAR(t.realtime_factor, 0.6 / 0.24, 1e-9);
}

TEST(FramesCsv, NoRowsGivesNaNs) {
  const std::vector<FrameRow> rows = ParseFramesCsv(kHeader, "frames.csv");
  EXPECT_TRUE(rows.empty());
  EXPECT_TRUE(std::isnan(ComputeDecisionStats(rows).accepted_pct));
  EXPECT_TRUE(std::isnan(ComputeTimingStats(rows).frame_ms_mean));
  EXPECT_TRUE(std::isnan(ComputeTimingStats(rows).realtime_factor));
}

TEST(FramesCsv, MalformedFilesNameTheFileAndLine) {
  EXPECT_THAT(ErrorOf([] { ParseFramesCsv("", "R/frames.csv"); }), HasSubstr("R/frames.csv"));
  EXPECT_THAT(ErrorOf([] { ParseFramesCsv("time,decision\n", "R/frames.csv"); }),
              HasSubstr("R/frames.csv:1: expected the header"));
  EXPECT_THAT(
      ErrorOf([] { ParseFramesCsv(std::string(kHeader) + "0.1,accepted,0,1\n", "R/frames.csv"); }),
      HasSubstr("R/frames.csv:2: expected 7 comma-separated fields, got 4"));
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(std::string(kHeader) + "0.1,maybe,0,1,1,1,1\n", "R/frames.csv");
              }),
              HasSubstr("R/frames.csv:2: decision \"maybe\""));
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(std::string(kHeader) + "0.1,accepted,x,1,1,1,1\n", "R/frames.csv");
              }),
              HasSubstr("R/frames.csv:2: fitness \"x\" is not a number"));
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(std::string(kHeader) + "0.1,accepted,0,1.5,1,1,1\n", "R/frames.csv");
              }),
              HasSubstr("iterations \"1.5\""));
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(std::string(kHeader) +
                                   "0.2,accepted,0,1,1,1,1\n"
                                   "0.1,accepted,0,1,1,1,1\n",
                               "R/frames.csv");
              }),
              HasSubstr("R/frames.csv:3: timestamp goes backwards"));
  EXPECT_THAT(ErrorOf([] { ReadFramesCsv("/nonexistent/frames.csv"); }),
              HasSubstr("/nonexistent/frames.csv: no such file"));
}

TEST(FramesCsv, ReadsTheEightColumnHeaderAndTheSevenColumnOne) {
  // the current header: loop_closures in the 8th column
  const std::string eight = std::string(kFramesCsvHeader) +
                            "\n"
                            "0.000000,accepted,0.001,10,300000,20000,12.5,0\n"
                            "0.033333,accepted,0.002,11,300000,20000,13.5,2\n"
                            "0.066667,rejected,0.04,30,300000,20000,20,1\n";
  const std::vector<FrameRow> rows = ParseFramesCsv(eight, "R/frames.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].loop_closures, 0);
  EXPECT_EQ(rows[1].loop_closures, 2);
  EXPECT_EQ(rows[2].loop_closures, 1);
  EXPECT_EQ(rows[2].decision, "rejected");
  EXPECT_EQ(rows[2].time_ms, 20.0);

  // results written before it: 7 columns, no closures
  const std::string seven = std::string(kFramesCsvHeaderWithoutLoops) +
                            "\n"
                            "0.000000,accepted,0.001,10,300000,20000,12.5\n"
                            "0.033333,rejected,0.002,11,300000,20000,13.5\n";
  const std::vector<FrameRow> old_rows = ParseFramesCsv(seven, "R/frames.csv");
  ASSERT_EQ(old_rows.size(), 2u);
  EXPECT_EQ(old_rows[0].loop_closures, 0);
  EXPECT_EQ(old_rows[1].loop_closures, 0);
  EXPECT_EQ(old_rows[1].decision, "rejected");
  EXPECT_EQ(old_rows[1].time_ms, 13.5);

  // each header holds its rows to its own field count
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(std::string(kFramesCsvHeader) + "\n0.1,accepted,0,1,1,1,1\n",
                               "R/frames.csv");
              }),
              HasSubstr("R/frames.csv:2: expected 8 comma-separated fields, got 7"));
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(
                    std::string(kFramesCsvHeaderWithoutLoops) + "\n0.1,accepted,0,1,1,1,1,0\n",
                    "R/frames.csv");
              }),
              HasSubstr("R/frames.csv:2: expected 7 comma-separated fields, got 8"));
  EXPECT_THAT(ErrorOf([] {
                ParseFramesCsv(std::string(kFramesCsvHeader) + "\n0.1,accepted,0,1,1,1,1,x\n",
                               "R/frames.csv");
              }),
              HasSubstr("R/frames.csv:2: loop_closures \"x\" is not an integer"));
}

TEST(CountGhostPoints, CountsPointsOffTheStaticSurfaceNearADynamicObject) {
  const PointCloud map = {{0, 0, 0}, {1, 0, 0}, {1.02, 0, 0}, {5, 5, 5}};
  const std::vector<float> static_distances = {0.0f, 0.3f, 0.01f, 0.4f};
  const PointCloud person = {{1.03, 0.0, 0.0}, {1.0, 0.04, 0.0}};
  // point 0 is on the static surface, 2 is within tau of it, 3 is far from the person
  EXPECT_EQ(CountGhostPoints(map, static_distances, person, 0.05), 1);
  EXPECT_EQ(CountGhostPoints(map, static_distances, {}, 0.05), 0);
  EXPECT_EQ(CountGhostPoints(map, {0.3f, 0.3f, 0.3f, 0.3f}, person, 0.05), 2);
}

TEST(ResolveMapFrame, FollowsTheStartOfTheEstimate) {
  const Pose T_world_start = Pose(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitX())) *
                             Eigen::Translation3d(0.75, 0.0, 0.95);
  const Trajectory truth = Line(T_world_start);
  // an estimate starting at the identity is in its own map frame
  EXPECT_EQ(ResolveMapFrame("auto", truth, Line(Pose::Identity())), "map");
  // one that starts where the truth does is in the world
  EXPECT_EQ(ResolveMapFrame("auto", truth, truth), "world");
  Pose near = T_world_start;
  near.translation() += Eigen::Vector3d(0.1, -0.1, 0.05);
  EXPECT_EQ(ResolveMapFrame("auto", truth, Line(near)), "world");
  // one that starts far from it is not
  Pose far = T_world_start;
  far.translation() += Eigen::Vector3d(2, 0, 0);
  EXPECT_EQ(ResolveMapFrame("auto", truth, Line(far)), "map");
  // both starting at the identity: the world
  EXPECT_EQ(ResolveMapFrame("auto", Line(Pose::Identity()), Line(Pose::Identity())), "world");
  // an explicit frame wins
  EXPECT_EQ(ResolveMapFrame("world", truth, Line(Pose::Identity())), "world");
  EXPECT_EQ(ResolveMapFrame("map", truth, truth), "map");
}

TEST(FitMapAlignment, RecoversTheMapFrameOfACameraThatOnlyTurns) {
  // a turntable: the camera turns about its own centre, so its positions say nothing of rotation
  const Pose T_world_map = Pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())) *
                           Eigen::Translation3d(0.75, -0.2, 0.95);
  Trajectory truth;
  Trajectory estimate;
  for (int i = 0; i < 10; ++i) {
    const Pose T_map_camera(Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitY()));
    estimate.Append(100'000'000LL * i, T_map_camera);
    truth.Append(100'000'000LL * i, T_world_map * T_map_camera);
  }
  const AteConfig config;
  const AteResult ate = ComputeAte(truth, estimate, config);
  const MapAlignment a = FitMapAlignment(truth, estimate, config, ate);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_NEAR((a.T_world_map.matrix() - T_world_map.matrix()).norm(), 0.0, 1e-9);
  EXPECT_EQ(a.scale, 1.0);

  // one pair is enough
  Trajectory one_truth;
  Trajectory one_estimate;
  one_truth.Append(0, truth.T_parent_body[3]);
  one_estimate.Append(0, estimate.T_parent_body[3]);
  const MapAlignment b =
      FitMapAlignment(one_truth, one_estimate, config, ComputeAte(one_truth, one_estimate, config));
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_NEAR((b.T_world_map.matrix() - T_world_map.matrix()).norm(), 0.0, 1e-9);

  // no pairs: no alignment
  Trajectory late = estimate;
  for (TimestampNs& t : late.stamps_ns) t += 50'000'000'000LL;
  EXPECT_FALSE(FitMapAlignment(truth, late, config, ComputeAte(truth, late, config)).ok());
}

// a TUM-like dataset: groundtruth and images lists only, no truth files or scene.ply
struct TumLikeFolders {
  fs::path dataset;
  fs::path result;
};

TumLikeFolders WriteTumLike(const std::string& name) {
  const fs::path root = TempDir(name);
  TumLikeFolders f{root / "dataset", root / "result"};
  fs::create_directories(f.dataset);
  fs::create_directories(f.result);
  const Pose T_world_start(Eigen::Translation3d(1.0, 2.0, 1.5));
  io::WriteTumTrajectory((f.dataset / "groundtruth.txt").string(), Line(T_world_start));
  io::WriteFileAtomic((f.dataset / "depth.txt").string(), "# depth maps\n");
  // the estimate: the truth in a map frame starting at the identity, offset by 1 cm
  Trajectory estimate = Line(Pose::Identity());
  estimate.T_parent_body[5].translation().y() += 0.01;
  io::WriteTumTrajectory((f.result / "trajectory.txt").string(), estimate);
  io::WriteFileAtomic((f.result / "frames.csv").string(), FramesCsvOf(10, "accepted", 25.0));
  return f;
}

TEST(EvaluateFolders, TumLikeDatasetGetsTrajectoryMetricsAndNullMapFields) {
  const TumLikeFolders f = WriteTumLike("tum_like");
  const Evaluation e = EvaluateFolders(f.dataset.string(), f.result.string());
  EXPECT_TRUE(e.ate.ok()) << e.ate.message;
  EXPECT_EQ(e.ate.pairs(), 10);
  EXPECT_LT(e.ate.error_m.rmse, 0.01);
  EXPECT_FALSE(e.map.has_value());
  EXPECT_THAT(e.map_message, HasSubstr("scene.ply"));

  const nlohmann::json j = nlohmann::json::parse(EvaluationToJson(e).dump());
  for (const char* key : {"ate",
                          "rpe",
                          "map",
                          "integrity",
                          "decisions",
                          "timing",
                          "overlap",
                          "loop_closures",
                          "fusion",
                          "dynamic"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j.size(), 10u);
  // no loops.csv: no back end, no loop closures; no covariance.csv: no EKF
  EXPECT_TRUE(j["loop_closures"].is_null());
  EXPECT_TRUE(j["fusion"].is_null());
  EXPECT_TRUE(j["dynamic"].is_null());  // no dynamic.csv: no elimination
  // no truth depth: no overlap
  EXPECT_THAT(e.overlap_message, HasSubstr("truth/depth"));
  EXPECT_EQ(j["overlap"]["pairs"], 0);
  for (const char* key : {"mean", "min", "median", "max"}) {
    ASSERT_TRUE(j["overlap"].contains(key)) << key;
    EXPECT_TRUE(j["overlap"][key].is_null()) << key;
  }
  for (const char* key : {"tau_m",
                          "accuracy_mean_m",
                          "accuracy_median_m",
                          "precision",
                          "recall",
                          "fscore",
                          "points"}) {
    ASSERT_TRUE(j["map"].contains(key)) << key;
    EXPECT_TRUE(j["map"][key].is_null()) << key;
  }
  EXPECT_TRUE(j["integrity"].is_null());
  EXPECT_EQ(j["ate"]["pairs"], 10);
  EXPECT_EQ(j["ate"]["alignment"], "se3");
  EXPECT_TRUE(j["ate"]["rmse_m"].is_number());
  EXPECT_EQ(j["rpe"]["delta"], 1.0);
  EXPECT_EQ(j["rpe"]["unit"], "s");
  EXPECT_EQ(j["decisions"]["frames"], 10);
  EXPECT_EQ(j["decisions"]["accepted_pct"], 100.0);
  EXPECT_EQ(j["decisions"]["dropped_pct"], 0.0);
  EXPECT_NEAR(j["timing"]["frame_ms_mean"].get<double>(), 25.0, 1e-9);
  EXPECT_NEAR(j["timing"]["realtime_factor"].get<double>(), 1.0 / 0.25, 1e-9);
  EXPECT_EQ(j["timing"]["clock"], "wall");
  EXPECT_TRUE(j["timing"]["clock_model"].is_null());
}

TEST(EvaluateFolders, AResultWithItsClockModelSaysTheModelledClock) {
  const TumLikeFolders f = WriteTumLike("modelled_clock");
  io::WriteFileAtomic((f.result / "clock_model.yaml").string(), "name: paper_laptop\n");
  const nlohmann::json j = nlohmann::json::parse(
      EvaluationToJson(EvaluateFolders(f.dataset.string(), f.result.string())).dump());
  EXPECT_EQ(j["timing"]["clock"], "modelled");
  EXPECT_EQ(j["timing"]["clock_model"], "paper_laptop");
}

TEST(EvaluateFolders, ValuesThatCannotBeComputedAreNull) {
  const TumLikeFolders f = WriteTumLike("nulls");
  // one estimate pose: no ATE, no RPE; no frames: no decisions, no timing
  Trajectory one;
  one.Append(1'000'000'000LL, Pose::Identity());
  io::WriteTumTrajectory((f.result / "trajectory.txt").string(), one);
  io::WriteFileAtomic((f.result / "frames.csv").string(), kHeader);
  const nlohmann::json j = nlohmann::json::parse(
      EvaluationToJson(EvaluateFolders(f.dataset.string(), f.result.string())).dump());
  EXPECT_TRUE(j["ate"]["rmse_m"].is_null());
  EXPECT_TRUE(j["rpe"]["trans_rmse_m"].is_null());
  EXPECT_EQ(j["decisions"]["frames"], 0);
  EXPECT_TRUE(j["decisions"]["accepted_pct"].is_null());
  EXPECT_TRUE(j["timing"]["frame_ms_mean"].is_null());
  EXPECT_TRUE(j["timing"]["realtime_factor"].is_null());
}

TEST(EvaluateFolders, MissingFilesAreNamed) {
  const TumLikeFolders f = WriteTumLike("missing");
  fs::remove(f.result / "frames.csv");
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders(f.dataset.string(), f.result.string()); }),
              HasSubstr((f.result / "frames.csv").string() + ": no such file"));
  fs::remove(f.result / "trajectory.txt");
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders(f.dataset.string(), f.result.string()); }),
              HasSubstr((f.result / "trajectory.txt").string() + ": no such file"));
  fs::remove(f.dataset / "groundtruth.txt");
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders(f.dataset.string(), f.result.string()); }),
              HasSubstr((f.dataset / "groundtruth.txt").string() + ": no such file"));
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders("/nonexistent/dataset", f.result.string()); }),
              HasSubstr("/nonexistent/dataset: no such folder"));
}

TEST(EvaluateFolders, MalformedFramesCsvIsNamed) {
  const TumLikeFolders f = WriteTumLike("malformed");
  io::WriteFileAtomic((f.result / "frames.csv").string(),
                      std::string(kHeader) + "1.0,accepted,0.1,3\n");
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders(f.dataset.string(), f.result.string()); }),
              HasSubstr((f.result / "frames.csv").string() + ":2: expected 7"));
}

TEST(EvaluateFolders, ResultJsonNamesTheMapFrame) {
  const TumLikeFolders f = WriteTumLike("result_json");
  io::WriteFileAtomic((f.result / "result.json").string(), R"({"map_frame": "world"})");
  EXPECT_EQ(EvaluateFolders(f.dataset.string(), f.result.string()).map_frame, "world");
  io::WriteFileAtomic((f.result / "result.json").string(), R"({"map_frame": "camera"})");
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders(f.dataset.string(), f.result.string()); }),
              HasSubstr("result.json"));
  fs::remove(f.result / "result.json");
  EXPECT_EQ(EvaluateFolders(f.dataset.string(), f.result.string()).map_frame, "map");
}

// the vertices and distances of a map_error.ply as WriteMapErrorPly() writes it
struct MapErrorFile {
  std::string header;
  std::vector<std::array<float, 4>> records;
};

MapErrorFile ReadMapError(const fs::path& path) {
  const std::string bytes = io::ReadTextFile(path.string());
  const std::string end = "end_header\n";
  const size_t body = bytes.find(end) + end.size();
  MapErrorFile f;
  f.header = bytes.substr(0, body);
  f.records.resize((bytes.size() - body) / sizeof(std::array<float, 4>));
  std::memcpy(f.records.data(), bytes.data() + body, f.records.size() * sizeof(f.records[0]));
  return f;
}

// an evaluation whose map has `n` points (i, 0, 0) at distance i / 1000 m
Evaluation WithMap(int n) {
  Evaluation e;
  e.map = MapScore{};
  for (int i = 0; i < n; ++i) {
    e.map_points_world.emplace_back(i, 0, 0);
    e.map->distances_m.push_back(static_cast<float>(i) / 1000.0f);
  }
  e.map->points = n;
  return e;
}

TEST(WriteMapErrorPly, WritesEveryPointWithItsDistance) {
  const fs::path path = TempDir("map_error") / "map_error.ply";
  ASSERT_TRUE(WriteMapErrorPly(path.string(), WithMap(5)));
  const MapErrorFile f = ReadMapError(path);
  EXPECT_THAT(f.header, HasSubstr("format binary_little_endian 1.0\n"));
  EXPECT_THAT(f.header, HasSubstr("element vertex 5\n"));
  EXPECT_THAT(f.header,
              HasSubstr("property float x\nproperty float y\nproperty float z\n"
                        "property float distance\nend_header\n"));
  ASSERT_EQ(f.records.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(f.records[i][0], static_cast<float>(i));
    EXPECT_EQ(f.records[i][3], static_cast<float>(i) / 1000.0f);
  }
  // the points are what io::ReadPly reads from it (the extra property skipped)
  EXPECT_EQ(io::ReadPly(path.string()).vertices.size(), 5u);
}

TEST(WriteMapErrorPly, SubsamplesLargeMapsEvenlyAndDeterministically) {
  const fs::path path = TempDir("map_error_sub") / "map_error.ply";
  ASSERT_TRUE(WriteMapErrorPly(path.string(), WithMap(10), 4));
  const MapErrorFile f = ReadMapError(path);
  EXPECT_THAT(f.header, HasSubstr("element vertex 4\n"));
  ASSERT_EQ(f.records.size(), 4u);
  // floor(k 10 / 4) for k = 0..3
  const float expected[] = {0, 2, 5, 7};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(f.records[k][0], expected[k]);
    EXPECT_EQ(f.records[k][3], expected[k] / 1000.0f);
  }
  const std::string first = io::ReadTextFile(path.string());
  ASSERT_TRUE(WriteMapErrorPly(path.string(), WithMap(10), 4));
  EXPECT_EQ(io::ReadTextFile(path.string()), first);
}

TEST(WriteMapErrorPly, UnscoredMapWritesNothingAndRemovesAStaleFile) {
  const fs::path path = TempDir("map_error_none") / "map_error.ply";
  io::WriteFileAtomic(path.string(), "stale");
  EXPECT_FALSE(WriteMapErrorPly(path.string(), Evaluation{}));
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(WriteMapErrorPly(path.string(), WithMap(3), 0), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::eval
