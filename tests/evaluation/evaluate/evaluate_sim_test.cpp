// Tests of `rgbdlab evaluate` on a simulated turntable dataset (lab_turntable_45): results made
// from the truth itself (the test may read truth), a shifted map, half a sweep, the overlap of
// consecutive frames, map_error.ply, and errors.

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/evaluate.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int kFrames = 36;      // the first 1.2 s of the sweep at 30 Hz
constexpr int kPixelStride = 5;  // of the back-projected truth depth in the test's maps
constexpr double kTauM = 0.05;   // INTERFACE.md's default
constexpr double kIntegrityTol = 0.05;
constexpr double kPerfectRecall = 0.95;  // of a map of every 5th truth-depth pixel

using test::CommandResult;
using test::RunRgbdlab;

// lines of `output` that report an error: one per failure
int ErrorLines(const std::string& output) {
  int lines = 0;
  for (size_t at = output.find("error:"); at != std::string::npos;
       at = output.find("error:", at + 1)) {
    ++lines;
  }
  return lines;
}

// the folders this process made, removed when the suite ends
std::vector<fs::path>& TempDirs() {
  static std::vector<fs::path> dirs;
  return dirs;
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_evaluate_sim_test" /
                       (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  TempDirs().push_back(dir);
  return dir;
}

// a result made from the truth: groundtruth.txt as the trajectory, and as the map the truth depth
// of frames [first, last) back-projected at the true poses and moved by `shift_world`
void WriteTruthResult(const fs::path& dataset,
                      const fs::path& result,
                      size_t first,
                      size_t last,
                      const Eigen::Vector3d& shift_world) {
  fs::create_directories(result);
  const io::DatasetCalibration calibration = io::DatasetReader(dataset.string()).calibration();
  const CameraIntrinsics& K = calibration.depth_intrinsics();
  const Trajectory truth = io::ReadTumTrajectory((dataset / "groundtruth.txt").string());
  const std::vector<io::ImageEntry> entries = io::ReadImageList((dataset / "depth.txt").string());
  ASSERT_EQ(entries.size(), truth.size());

  std::vector<Eigen::Vector3d> map;
  for (size_t i = first; i < last; ++i) {
    const DepthImage depth =
        io::ReadDepthPng((dataset / "truth" / entries[i].file).string(), calibration.depth_scale);
    for (int v = 0; v < depth.height; v += kPixelStride) {
      for (int u = 0; u < depth.width; u += kPixelStride) {
        const double z = depth.at(u, v);
        if (z <= 0.0) continue;
        const Eigen::Vector3d p_camera((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
        map.push_back(truth.T_parent_body[i] * p_camera + shift_world);
      }
    }
  }
  io::WritePlyPoints((result / "map.ply").string(), map);
  fs::copy_file(
      dataset / "groundtruth.txt", result / "trajectory.txt", fs::copy_options::overwrite_existing);
  std::string csv = "timestamp,decision,fitness,iterations,points_in,points_used,time_ms\n";
  for (const io::ImageEntry& e : entries) {
    csv += io::FormatNsAsSeconds(e.stamp_ns) + ",accepted,0.0001,5,300000,20000,20.000\n";
  }
  io::WriteFileAtomic((result / "frames.csv").string(), csv);
}

// the share of the surface seen by all frames that frames [0, half) saw
double ObservedShare(const fs::path& dataset, size_t half) {
  const io::PlyMesh ply = io::ReadPly((dataset / "scene.ply").string());
  SurfaceMesh mesh;
  mesh.vertices = ply.vertices;
  mesh.triangles = ply.triangles;
  const SurfaceSamples samples = SampleSurface(mesh);
  const io::DatasetCalibration calibration = io::DatasetReader(dataset.string()).calibration();
  const Trajectory truth = io::ReadTumTrajectory((dataset / "groundtruth.txt").string());
  const std::vector<io::ImageEntry> entries = io::ReadImageList((dataset / "depth.txt").string());
  std::vector<std::uint8_t> seen_all;
  std::vector<std::uint8_t> seen_half;
  for (size_t i = 0; i < entries.size(); ++i) {
    const DepthImage depth =
        io::ReadDepthPng((dataset / "truth" / entries[i].file).string(), calibration.depth_scale);
    const Pose& T = truth.T_parent_body[i];
    MarkObservedInView(
        samples.points_world, depth, calibration.depth_intrinsics(), T, {}, &seen_all);
    if (i < half) {
      MarkObservedInView(
          samples.points_world, depth, calibration.depth_intrinsics(), T, {}, &seen_half);
    }
  }
  double all = 0;
  double part = 0;
  for (size_t s = 0; s < seen_all.size(); ++s) {
    all += seen_all[s];
    part += seen_half[s];
  }
  return part / all;
}

// The simulated dataset, shared by the test processes that ctest runs in parallel: simulated once
// per build of the binary into a folder of this process, then renamed into place (atomically;
// a process that loses the race uses the winner's). Older builds' datasets are removed.
fs::path SharedDataset() {
  const fs::path root = fs::temp_directory_path() / "rgbdlab_evaluate_sim_test";
  fs::create_directories(root);
  const std::string name = "turntable_" + std::to_string(kFrames) + "_" +
                           std::to_string(static_cast<unsigned long long>(
                               fs::last_write_time(RGBDLAB_BINARY).time_since_epoch().count()));
  const fs::path shared = root / name;
  if (fs::exists(shared / "meta.json")) return shared;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string other = e.path().filename().string();
    if (other.rfind("turntable_", 0) == 0 && other != name) fs::remove_all(e.path(), ec);
  }
  const fs::path mine = root / ("partial_" + std::to_string(::getpid()));
  fs::remove_all(mine, ec);
  const CommandResult r =
      RunRgbdlab("simulate scenes/scenarios/lab_turntable_45.yaml -o " + mine.string() +
                 " --frames " + std::to_string(kFrames) + " --preview-frames 0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  fs::rename(mine, shared, ec);
  if (ec) fs::remove_all(mine, ec);
  return shared;
}

class EvaluateSimulated : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dataset_ = new fs::path(SharedDataset()); }
  static void TearDownTestSuite() {
    std::error_code ec;
    for (const fs::path& dir : TempDirs()) fs::remove_all(dir, ec);
    delete dataset_;
    dataset_ = nullptr;
  }
  static fs::path* dataset_;
};

fs::path* EvaluateSimulated::dataset_ = nullptr;

TEST_F(EvaluateSimulated, PerfectResultScoresZeroErrorAndFullPrecisionAndRecall) {
  const fs::path result = TempDir("perfect") / "result";
  WriteTruthResult(*dataset_, result, 0, kFrames, Eigen::Vector3d::Zero());
  const CommandResult r = RunRgbdlab("evaluate " + dataset_->string() + " " + result.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j =
      nlohmann::json::parse(io::ReadTextFile((result / "metrics.json").string()));
  EXPECT_EQ(j["ate"]["pairs"], kFrames);
  EXPECT_LT(j["ate"]["rmse_m"].get<double>(), 1e-9);
  EXPECT_GT(j["rpe"]["pairs"].get<int>(), 0);
  EXPECT_LT(j["rpe"]["trans_rmse_m"].get<double>(), 1e-6);
  EXPECT_LT(j["rpe"]["rot_rmse_deg"].get<double>(), 1e-4);
  EXPECT_EQ(j["map"]["tau_m"], kTauM);
  EXPECT_GT(j["map"]["precision"].get<double>(), 0.99);
  // every 5th pixel leaves gaps wider than tau on far, grazing surfaces: a few samples miss
  EXPECT_GT(j["map"]["recall"].get<double>(), kPerfectRecall);
  EXPECT_GT(j["map"]["fscore"].get<double>(), 0.97);
  EXPECT_LT(j["map"]["accuracy_mean_m"].get<double>(), 0.002);
  EXPECT_EQ(j["map"]["ghost_points"], 0);
  EXPECT_EQ(j["integrity"], j["map"]["recall"]);
  EXPECT_EQ(j["decisions"]["frames"], kFrames);
  EXPECT_EQ(j["decisions"]["accepted_pct"], 100.0);
  EXPECT_NEAR(j["timing"]["frame_ms_mean"].get<double>(), 20.0, 1e-9);
}

TEST_F(EvaluateSimulated, MapMovedByTenCentimetresHasNoPrecisionAtFiveCentimetres) {
  const fs::path result = TempDir("moved") / "result";
  WriteTruthResult(*dataset_, result, 0, kFrames, Eigen::Vector3d(1, 1, 1).normalized() * 0.10);
  const Evaluation e = EvaluateFolders(dataset_->string(), result.string());
  ASSERT_TRUE(e.map.has_value()) << e.map_message;
  EXPECT_EQ(e.map_frame, "world");
  // 10 cm along the diagonal puts every axis-aligned surface 5.8 cm off; only points near edges
  // and corners, where another surface is close, still count
  EXPECT_LT(e.map->precision, 0.2);
  EXPECT_GT(e.map->accuracy_mean_m, 0.05);
}

TEST_F(EvaluateSimulated, HalfASweepHasTheIntegrityOfTheObservedHalf) {
  const fs::path result = TempDir("half") / "result";
  const size_t half = kFrames / 2;
  WriteTruthResult(*dataset_, result, 0, half, Eigen::Vector3d::Zero());
  const Evaluation e = EvaluateFolders(dataset_->string(), result.string());
  ASSERT_TRUE(e.map.has_value()) << e.map_message;
  const double expected = ObservedShare(*dataset_, half);
  EXPECT_GT(expected, 0.3);  // the test means something: each half sees its own part
  EXPECT_LT(expected, 0.9);
  EXPECT_NEAR(e.map->recall, expected, kIntegrityTol);
  EXPECT_GT(e.map->precision, 0.99);
}

TEST_F(EvaluateSimulated, MapInTheFirstCameraFrameIsMovedByTheAteAlignment) {
  // the perfect result expressed in the first camera's frame: trajectory and map
  const fs::path result = TempDir("map_frame") / "result";
  WriteTruthResult(*dataset_, result, 0, kFrames, Eigen::Vector3d::Zero());
  const Trajectory truth = io::ReadTumTrajectory((*dataset_ / "groundtruth.txt").string());
  const Pose T_map_world = truth.T_parent_body.front().inverse();
  Trajectory estimate = truth;
  for (Pose& T : estimate.T_parent_body) T = T_map_world * T;
  io::WriteTumTrajectory((result / "trajectory.txt").string(), estimate);
  io::PlyMesh map = io::ReadPly((result / "map.ply").string());
  for (Eigen::Vector3f& p : map.vertices) p = (T_map_world * p.cast<double>()).cast<float>();
  io::WritePlyPoints((result / "map.ply").string(), map.vertices);

  const Evaluation e = EvaluateFolders(dataset_->string(), result.string());
  ASSERT_TRUE(e.map.has_value()) << e.map_message;
  EXPECT_EQ(e.map_frame, "map");
  EXPECT_LT(e.ate.error_m.rmse, 1e-4);
  EXPECT_GT(e.map->precision, 0.99);
  EXPECT_GT(e.map->recall, kPerfectRecall);
}

TEST_F(EvaluateSimulated, OverlapIsTakenOverProcessedFramesFromTruth) {
  const fs::path result = TempDir("overlap") / "result";
  WriteTruthResult(*dataset_, result, 0, kFrames, Eigen::Vector3d::Zero());
  const Evaluation all = EvaluateFolders(dataset_->string(), result.string());
  EXPECT_EQ(all.overlap.pairs, kFrames - 1);
  // the turntable turns 1.5 deg between frames at 30 Hz: nearly everything is seen again
  EXPECT_GT(all.overlap.min, 0.9);
  EXPECT_LE(all.overlap.max, 1.0);
  EXPECT_LE(all.overlap.min, all.overlap.median);
  EXPECT_LE(all.overlap.median, all.overlap.max);

  // every other frame skipped: pairs of processed frames twice as far apart, less overlap
  const std::vector<io::ImageEntry> entries = io::ReadImageList((*dataset_ / "depth.txt").string());
  std::string csv = "timestamp,decision,fitness,iterations,points_in,points_used,time_ms\n";
  for (size_t i = 0; i < entries.size(); ++i) {
    csv += io::FormatNsAsSeconds(entries[i].stamp_ns) +
           (i % 2 == 0 ? ",accepted,0.0001,5,300000,20000,20.000\n" : ",skipped,-1,-1,-1,-1,-1\n");
  }
  io::WriteFileAtomic((result / "frames.csv").string(), csv);
  const Evaluation half = EvaluateFolders(dataset_->string(), result.string());
  EXPECT_EQ(half.overlap.pairs, kFrames / 2 - 1);
  EXPECT_LT(half.overlap.mean, all.overlap.mean);
  EXPECT_GT(half.overlap.mean, 0.8);
  const nlohmann::json j = EvaluationToJson(half);
  EXPECT_EQ(j["overlap"]["pairs"], kFrames / 2 - 1);
  EXPECT_DOUBLE_EQ(j["overlap"]["mean"].get<double>(), half.overlap.mean);
}

TEST_F(EvaluateSimulated, MapErrorPlyHoldsTheScoredPointsAndTheirDistances) {
  // the map moved by 2 cm along z: the floor and ceiling points are 2 cm off, walls nearly 0
  const fs::path result = TempDir("map_error") / "result";
  WriteTruthResult(*dataset_, result, 0, kFrames, Eigen::Vector3d(0, 0, 0.02));
  const CommandResult r = RunRgbdlab("evaluate " + dataset_->string() + " " + result.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j =
      nlohmann::json::parse(io::ReadTextFile((result / "metrics.json").string()));
  const int points = j["map"]["points"].get<int>();
  ASSERT_GT(points, static_cast<int>(kMapErrorMaxPoints));  // so that it is subsampled

  const std::string bytes = io::ReadTextFile((result / "map_error.ply").string());
  const std::string end = "end_header\n";
  const size_t body = bytes.find(end) + end.size();
  EXPECT_THAT(bytes.substr(0, body),
              HasSubstr("element vertex " + std::to_string(kMapErrorMaxPoints) + "\n"));
  ASSERT_EQ(bytes.size() - body, kMapErrorMaxPoints * 4 * sizeof(float));
  std::vector<std::array<float, 4>> records(kMapErrorMaxPoints);
  std::memcpy(records.data(), bytes.data() + body, bytes.size() - body);

  // world-frame points (inside the lab) whose distances average as the map score's do
  const io::PlyMesh scene = io::ReadPly((*dataset_ / "scene.ply").string());
  Eigen::Vector3f lo = scene.vertices.front();
  Eigen::Vector3f hi = lo;
  for (const Eigen::Vector3f& v : scene.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  double sum = 0;
  for (const auto& rec : records) {
    const Eigen::Vector3f p(rec[0], rec[1], rec[2]);
    ASSERT_TRUE((p.array() >= lo.array() - 0.05f).all() && (p.array() <= hi.array() + 0.05f).all())
        << p.transpose();
    ASSERT_GE(rec[3], 0.0f);
    ASSERT_LT(rec[3], 0.03f);
    sum += rec[3];
  }
  EXPECT_NEAR(sum / records.size(), j["map"]["accuracy_mean_m"].get<double>(), 5e-4);
  EXPECT_GT(sum / records.size(), 0.002);
}

TEST_F(EvaluateSimulated, CommandErrorsAreOneLineNamingTheFile) {
  const fs::path result = TempDir("errors") / "result";
  WriteTruthResult(*dataset_, result, 0, 2, Eigen::Vector3d::Zero());
  fs::remove(result / "map.ply");
  CommandResult r = RunRgbdlab("evaluate " + dataset_->string() + " " + result.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((result / "map.ply").string() + ": no such file"));
  EXPECT_EQ(ErrorLines(r.output), 1) << r.output;

  io::WriteFileAtomic((result / "frames.csv").string(), "timestamp,decision\n");
  r = RunRgbdlab("evaluate " + dataset_->string() + " " + result.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr((result / "frames.csv").string() + ":1: expected the header"));
  EXPECT_EQ(ErrorLines(r.output), 1) << r.output;

  r = RunRgbdlab("evaluate " + dataset_->string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_FALSE(fs::exists(result / "metrics.json"));
}

TEST_F(EvaluateSimulated, WritesWhereMinusOSays) {
  const fs::path root = TempDir("minus_o");
  WriteTruthResult(*dataset_, root / "result", 0, 2, Eigen::Vector3d::Zero());
  const CommandResult r =
      RunRgbdlab("evaluate " + dataset_->string() + " " + (root / "result").string() + " -o " +
                 (root / "m.json").string() + " --tau 0.02");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(root / "result" / "metrics.json"));
  const nlohmann::json j = nlohmann::json::parse(io::ReadTextFile((root / "m.json").string()));
  EXPECT_EQ(j["map"]["tau_m"], 0.02);
}

}  // namespace
}  // namespace rgbdlab::eval
