// End-to-end tests of `rgbdlab simulate`: the real binary on the shipped scenarios.

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab {
namespace {

namespace fs = std::filesystem;

using test::CommandResult;
using test::RunRgbdlab;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_simulate_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// every file of a folder by relative path, with its bytes
std::map<std::string, std::string> ReadTree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file()) {
      files[fs::relative(e.path(), root).string()] = io::ReadTextFile(e.path().string());
    }
  }
  return files;
}

TEST(Simulate, WritesTheDatasetLayoutOfTheInterface) {
  const fs::path out = TempDir("layout") / "pair";
  const CommandResult r =
      RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"rgb.txt",
                        "depth.txt",
                        "groundtruth.txt",
                        "groundtruth_base.txt",
                        "calibration.yaml",
                        "scene.ply",
                        "objects.yaml",
                        "scenario.yaml",
                        "meta.json",
                        "preview.png",
                        "accelerometer.txt"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // the dataset reads back as two registered 640x480 frames with their truth
  io::DatasetReader reader(out.string());
  ASSERT_EQ(reader.size_hint(), 2u);
  EXPECT_TRUE(reader.calibration().depth_registered);
  const auto frame = reader.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->depth.width, 640);
  EXPECT_EQ(frame->rgb.height, 480);
  const Trajectory truth = io::ReadTumTrajectory((out / "groundtruth.txt").string());
  ASSERT_EQ(truth.size(), 2u);
  // the two poses are 8 degrees apart in yaw, as the scenario says
  const Pose relative = truth.T_parent_body[0].inverse() * truth.T_parent_body[1];
  EXPECT_NEAR(Eigen::AngleAxisd(relative.linear()).angle() * 180.0 / 3.14159265358979, 8.0, 1e-6);
  // the scene surface holds the static triangles with their ids
  const io::PlyMesh scene = io::ReadPly((out / "scene.ply").string());
  EXPECT_GT(scene.triangles.size(), 100u);
  EXPECT_EQ(scene.face_ids.size(), scene.triangles.size());
  const auto meta = nlohmann::json::parse(io::ReadTextFile((out / "meta.json").string()));
  EXPECT_EQ(meta["frames"], 2);
  EXPECT_EQ(meta["seed"], 1);
}

TEST(Simulate, IsByteIdenticalAtOneAndTwoThreadsAndRerunsFromItsScenarioCopy) {
  const fs::path dir = TempDir("determinism");
  const std::string args = "simulate scenes/scenarios/lab_turntable_45.yaml --frames 6 -o ";
  ASSERT_EQ(RunRgbdlab(args + (dir / "t1").string() + " --threads 1").exit_code, 0);
  ASSERT_EQ(RunRgbdlab(args + (dir / "t2").string() + " --threads 2").exit_code, 0);
  // scenario.yaml has every default filled in: re-running it gives the same bytes
  ASSERT_EQ(RunRgbdlab("simulate " + (dir / "t1/scenario.yaml").string() + " -o " +
                       (dir / "again").string())
                .exit_code,
            0);
  auto a = ReadTree(dir / "t1");
  auto b = ReadTree(dir / "t2");
  auto c = ReadTree(dir / "again");
  ASSERT_GT(a.size(), 20u);
  // meta.json records the wall time, and the re-run names its own scenario path
  for (auto* tree : {&a, &b, &c}) {
    tree->erase("meta.json");
  }
  c.erase("scenario.yaml");
  a.erase("scenario.yaml");
  b.erase("scenario.yaml");
  EXPECT_TRUE(a == b) << "datasets differ between 1 and 2 threads";
  EXPECT_TRUE(a == c) << "re-running scenario.yaml gives different bytes";
}

TEST(Simulate, BadScenariosAreOneLineErrorsNamingFileAndKey) {
  const fs::path dir = TempDir("bad");
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    io::WriteFileAtomic(path, text);
    return path;
  };
  const std::string scene = fs::absolute("scenes/lab_desk.yaml").string();
  const std::string pose = "rig: {type: static, poses: [{xyz: [0.75, 0, 0.95]}]}\n";
  struct Case {
    std::string file;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {write("unknown.yaml", "scene: " + scene + "\n" + pose + "sensor: {acquisition_hzz: 2}\n"),
       "sensor.acquisition_hzz"},
      {write("nan.yaml", "scene: " + scene + "\n" + pose + "sensor: {max_depth_m: .nan}\n"),
       "sensor.max_depth_m"},
      {write("missing.yaml", "scene: no_such_scene.yaml\n" + pose), "no_such_scene.yaml"},
      {write("rate.yaml", "scene: " + scene + "\n" + pose + "sensor: {acquisition_hz: 7}\n"),
       "acquisition_hz"},
      {write("rig.yaml", "scene: " + scene + "\nrig: {type: crane}\n"), "type"},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / "out";
    const CommandResult r = RunRgbdlab("simulate " + c.file + " -o " + out.string());
    EXPECT_NE(r.exit_code, 0) << c.file;
    EXPECT_THAT(r.output, testing::HasSubstr(c.expected)) << c.file;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a failed run must not leave a dataset";
  }
  // a wrong --set key is reported the same way
  const CommandResult r = RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml -o " +
                                     (dir / "o").string() + " --set sensor.noise.axial_sigma=1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, testing::HasSubstr("sensor.noise.axial_sigma"));
}

TEST(Simulate, RobotRunsGiveByteIdenticalDatasetsWithOdometryAndLocalizer) {
  const fs::path dir = TempDir("robot");
  const std::string args =
      "simulate scenes/scenarios/corridor_3dlm.yaml --frames 4 --set sensor.acquisition_hz=2 "
      "--preview-frames 0 -o ";
  ASSERT_EQ(RunRgbdlab(args + (dir / "a").string()).exit_code, 0);
  ASSERT_EQ(RunRgbdlab(args + (dir / "b").string() + " --threads 1").exit_code, 0);
  auto a = ReadTree(dir / "a");
  auto b = ReadTree(dir / "b");
  for (const char* f : {"odometry.txt", "localizer.txt", "groundtruth_base.txt"}) {
    EXPECT_TRUE(a.count(f)) << f;
  }
  a.erase("meta.json");
  b.erase("meta.json");
  EXPECT_TRUE(a == b) << "two runs of the same robot scenario and seed differ";
  // the robot drives along +x at about its configured speed (0.1 m/s in corridor_3dlm.yaml)
  const Trajectory base = io::ReadTumTrajectory((dir / "a/groundtruth_base.txt").string());
  ASSERT_EQ(base.size(), 4u);
  EXPECT_GT(base.T_parent_body.back().translation().x(),
            base.T_parent_body.front().translation().x());
  const auto meta = nlohmann::json::parse(io::ReadTextFile((dir / "a/meta.json").string()));
  EXPECT_EQ(meta["speed"]["samples"], 4);
  EXPECT_TRUE(meta["speed"]["linear_mean_mps"].is_number());
}

TEST(Simulate, TrajectoryRigFollowsATumFileRelativeToTheScenario) {
  const fs::path dir = TempDir("trajectory");
  // the body moves 0.3 m along x in 1 s, starting at a non-zero stamp
  io::WriteFileAtomic((dir / "path.txt").string(),
                      "100.0 0.8 0 0.95 0 0 0 1\n101.0 1.1 0 0.95 0 0 0 1\n");
  io::WriteFileAtomic(
      (dir / "scenario.yaml").string(),
      "scene: " + fs::absolute("scenes/lab_desk.yaml").string() +
          "\nsensor: {acquisition_hz: 10}\nrig: {type: trajectory, file: path.txt}\n");
  const CommandResult r = RunRgbdlab("simulate " + (dir / "scenario.yaml").string() + " -o " +
                                     (dir / "out").string() + " --preview-frames 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Trajectory base = io::ReadTumTrajectory((dir / "out/groundtruth_base.txt").string());
  ASSERT_EQ(base.size(), 11u);  // 1 s at 10 Hz, both ends
  for (size_t i = 0; i < base.size(); ++i) {
    EXPECT_EQ(base.stamps_ns[i], static_cast<TimestampNs>(i) * 100'000'000);
    EXPECT_NEAR(base.T_parent_body[i].translation().x(), 0.8 + 0.03 * i, 1e-9);
  }
  EXPECT_FALSE(fs::exists(dir / "out/preview.png"));
}

TEST(Simulate, HelpExplainsTheCommand) {
  const CommandResult r = RunRgbdlab("simulate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, testing::HasSubstr("--set"));
  EXPECT_THAT(r.output, testing::HasSubstr("-o"));
}

}  // namespace
}  // namespace rgbdlab
