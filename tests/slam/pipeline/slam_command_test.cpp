// End-to-end tests of `rgbdlab slam`: the real binary on simulated datasets. The truth files are
// read here, by the test, never by SLAM.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/random.hpp"
#include "slam/pipeline/pipeline.hpp"
#include "slam/registration/feature_alignment.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kPairTransTolM = 0.01;     // 1 cm on the desk pair
constexpr double kPairRotTolDeg = 0.5;      // ... and 0.5 degrees
constexpr double kWalkPositionTolM = 0.15;  // 3DLM on the corridor walk (see the test)

using test::CommandResult;
using test::RunRgbdlab;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_slam_command_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// simulates a scenario into `dir`/dataset and returns that folder
fs::path Simulate(const fs::path& dir, const std::string& scenario, const std::string& extra = "") {
  const fs::path dataset = dir / "dataset";
  const CommandResult r = RunRgbdlab("simulate " + scenario + " -o " + dataset.string() +
                                     " --preview-frames 0 " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dataset;
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(io::ReadTextFile(path.string()));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

struct PoseError {
  double trans_m = 0.0;
  double rot_deg = 0.0;
};

PoseError Difference(const Pose& a, const Pose& b) {
  const Pose d = a.inverse() * b;
  return {d.translation().norm(), Eigen::AngleAxisd(d.linear()).angle() * 180.0 / std::numbers::pi};
}

// the pose of frame 1 in the camera of frame 0
Pose Relative(const Trajectory& t) {
  return t.T_parent_body[0].inverse() * t.T_parent_body[1];
}

TEST(SlamCommand, RecoversTheDeskPairWithEachRgbdIcpConfig) {
  const fs::path dir = TempDir("desk_pair");
  const fs::path dataset = Simulate(dir, "scenes/scenarios/lab_desk_pair.yaml");
  const Trajectory truth = io::ReadTumTrajectory((dataset / "groundtruth.txt").string());
  ASSERT_EQ(truth.size(), 2u);

  for (const std::string name : {"rgbd_icp_raw", "rgbd_icp_random", "rgbd_icp_bionic"}) {
    SCOPED_TRACE(name);
    const fs::path result = dir / name;
    const CommandResult r = RunRgbdlab("slam " + dataset.string() + " -c slam/configs/" + name +
                                       ".yaml -o " + result.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;

    // the relative pose of the two frames against the truth
    const Trajectory estimate = io::ReadTumTrajectory((result / "trajectory.txt").string());
    ASSERT_EQ(estimate.size(), 2u);
    EXPECT_EQ(estimate.stamps_ns, truth.stamps_ns);
    const PoseError e = Difference(Relative(truth), Relative(estimate));
    const double true_angle_deg =
        Difference(truth.T_parent_body[0], truth.T_parent_body[1]).rot_deg;
    std::printf("[ measured ] %s: relative pose error %.2f mm, %.3f deg (true rotation %.2f deg)\n",
                name.c_str(),
                1000.0 * e.trans_m,
                e.rot_deg,
                true_angle_deg);
    EXPECT_LT(e.trans_m, kPairTransTolM);
    EXPECT_LT(e.rot_deg, kPairRotTolDeg);

    // frames.csv: the header and one accepted row per frame
    const auto rows = ReadCsv(result / "frames.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0],
              (std::vector<std::string>{"timestamp",
                                        "decision",
                                        "fitness",
                                        "iterations",
                                        "points_in",
                                        "points_used",
                                        "time_ms",
                                        "loop_closures"}));
    for (size_t i = 1; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].size(), 8u);
      EXPECT_EQ(rows[i][1], "accepted");
      EXPECT_GT(std::stoi(rows[i][4]), 100000);  // a 640 x 480 frame
      std::printf("[ measured ] %s: frame %zu time %s ms, %s of %s points, %s iterations\n",
                  name.c_str(),
                  i - 1,
                  rows[i][6].c_str(),
                  rows[i][5].c_str(),
                  rows[i][4].c_str(),
                  rows[i][3].c_str());
    }
    EXPECT_GE(std::stoi(rows[2][3]), 1);

    // the map is a coloured binary PLY; pipeline.yaml reads back as the config that ran
    const io::PlyMesh map = io::ReadPly((result / "map.ply").string());
    EXPECT_GT(map.vertices.size(), 10000u);
    EXPECT_EQ(map.colors.size(), map.vertices.size());
    const auto config = LoadYaml<slam::PipelineConfig>((result / "pipeline.yaml").string());
    EXPECT_EQ(SaveYaml(config),
              SaveYaml(LoadYaml<slam::PipelineConfig>("slam/configs/" + name + ".yaml")));
  }
}

TEST(SlamCommand, AFailedRunLeavesTheOlderResultIntact) {
  const fs::path dir = TempDir("atomic");
  const fs::path dataset = Simulate(dir, "scenes/scenarios/lab_desk_pair.yaml");
  const fs::path result = dir / "result";
  ASSERT_EQ(RunRgbdlab("slam " + dataset.string() + " -c slam/configs/rgbd_icp_bionic.yaml -o " +
                       result.string())
                .exit_code,
            0);
  const std::string before = io::ReadTextFile((result / "trajectory.txt").string());

  // the desk pair has no localizer and no odometry: 3dlm fails on its first frame
  const CommandResult r = RunRgbdlab("slam " + dataset.string() +
                                     " -c slam/configs/3dlm_icp.yaml -o " + result.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("localizer"));
  EXPECT_EQ(io::ReadTextFile((result / "trajectory.txt").string()), before);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".partial")));
  }
}

TEST(SlamCommand, RejectsBadArgumentsAndKeysByName) {
  const fs::path dir = TempDir("arguments");
  const fs::path dataset = dir / "dataset";  // the result goes beside it, not into it
  fs::create_directories(dataset);
  EXPECT_EQ(RunRgbdlab("slam --help").exit_code, 0);
  EXPECT_THAT(RunRgbdlab("slam --help").output, HasSubstr("frames.csv"));
  const CommandResult no_config =
      RunRgbdlab("slam " + dataset.string() + " -o " + (dir / "r").string());
  EXPECT_NE(no_config.exit_code, 0);
  EXPECT_THAT(no_config.output, HasSubstr("-c"));
  const CommandResult typo =
      RunRgbdlab("slam " + dataset.string() + " -c slam/configs/3dlm_icp.yaml -o " +
                 (dir / "r").string() + " --set mapper_3dlm.icp.max_iteration=3");
  EXPECT_NE(typo.exit_code, 0);
  EXPECT_THAT(typo.output, HasSubstr("mapper_3dlm.icp.max_iteration"));
  const CommandResult bad_value =
      RunRgbdlab("slam " + dataset.string() + " -c slam/configs/rgbd_icp_raw.yaml -o " +
                 (dir / "r").string() + " --set rgbd_icp.input_filter=median");
  EXPECT_NE(bad_value.exit_code, 0);
  EXPECT_THAT(bad_value.output, HasSubstr("input_filter"));
  EXPECT_FALSE(fs::exists(dir / "r"));
}

// counts of each decision in a frames.csv
std::map<std::string, int> Decisions(const std::vector<std::vector<std::string>>& rows) {
  std::map<std::string, int> counts;
  for (size_t i = 1; i < rows.size(); ++i) ++counts[rows[i].at(1)];
  return counts;
}

TEST(SlamCommand, Runs3dlmOnAWalkWithAPerturbedLocalizer) {
  // a kinematic walk has no localizer: the test writes one, the true base pose plus noise
  const fs::path dir = TempDir("walk_3dlm");
  const int kFrames = 8;
  const fs::path dataset =
      Simulate(dir,
               "scenes/scenarios/corridor_walk.yaml",
               "--frames " + std::to_string(kFrames) + " --set sensor.acquisition_hz=5");
  const Trajectory truth_base = io::ReadTumTrajectory((dataset / "groundtruth_base.txt").string());
  const Trajectory truth_camera = io::ReadTumTrajectory((dataset / "groundtruth.txt").string());
  ASSERT_EQ(truth_base.size(), static_cast<size_t>(kFrames));
  Trajectory localizer = truth_base;
  localizer.parent_frame = "map";
  Rng rng(42);
  for (Pose& T : localizer.T_parent_body) {
    Pose noise = Pose::Identity();
    noise.translation() = Eigen::Vector3d(0.015 * rng.Gaussian(), 0.015 * rng.Gaussian(), 0.0);
    noise.linear() =
        Eigen::AngleAxisd(0.5 * std::numbers::pi / 180.0 * rng.Gaussian(), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    T = T * noise;
  }
  io::WriteTumTrajectory((dataset / "localizer.txt").string(), localizer, "test localizer");

  const fs::path result = dir / "result";
  const CommandResult r = RunRgbdlab("slam " + dataset.string() +
                                     " -c slam/configs/3dlm_icp.yaml -o " + result.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("[ measured ] %s", r.output.c_str());

  // every frame has a row and a pose; the first starts the map
  const auto rows = ReadCsv(result / "frames.csv");
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames) + 1);
  EXPECT_EQ(rows[1][1], "accepted");
  EXPECT_EQ(rows[1][2], "-1");
  const auto counts = Decisions(rows);
  EXPECT_GE(counts.count("accepted") ? counts.at("accepted") : 0, kFrames / 2);
  EXPECT_EQ(counts.count("skipped"), 0u);
  for (size_t i = 2; i < rows.size(); ++i) {
    EXPECT_THAT(rows[i][1], ::testing::AnyOf("accepted", "rejected", "forced"));
    if (rows[i][1] == "accepted") {
      EXPECT_LT(std::stod(rows[i][2]), 0.01);
    }
    std::printf("[ measured ] 3dlm frame %zu: %s fitness %s, %s iterations, %s ms\n",
                i - 1,
                rows[i][1].c_str(),
                rows[i][2].c_str(),
                rows[i][3].c_str(),
                rows[i][6].c_str());
  }

  // poses stay near the truth. The prior is off by about 2 cm; registering each cloud to the last
  // one chains ICP's errors, and a corridor leaves ICP little hold along its axis, so the bound
  // is loose: it catches a broken pose chain, not a few centimetres
  const Trajectory estimate = io::ReadTumTrajectory((result / "trajectory.txt").string());
  ASSERT_EQ(estimate.size(), static_cast<size_t>(kFrames));
  double worst_m = 0.0;
  double worst_prior_m = 0.0;
  for (int i = 0; i < kFrames; ++i) {
    const Pose& T_true = truth_camera.T_parent_body[i];
    const Pose T_prior =
        localizer.T_parent_body[i] * (truth_base.T_parent_body[i].inverse() * T_true);
    worst_m = std::max(worst_m, Difference(estimate.T_parent_body[i], T_true).trans_m);
    worst_prior_m = std::max(worst_prior_m, Difference(T_prior, T_true).trans_m);
  }
  std::printf("[ measured ] 3dlm worst camera position error %.1f mm (prior %.1f mm)\n",
              1000.0 * worst_m,
              1000.0 * worst_prior_m);
  EXPECT_LT(worst_m, kWalkPositionTolM);
  EXPECT_GT(io::ReadPly((result / "map.ply").string()).vertices.size(), 10000u);

  // with the back end over 3DLM's clouds: no loop in 8 frames, so the same poses, and the back
  // end's files
  const fs::path with_backend = dir / "with_backend";
  const CommandResult b = RunRgbdlab(
      "slam " + dataset.string() + " -c slam/configs/3dlm_icp.yaml --set backend.enabled=true -o " +
      with_backend.string());
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const Trajectory chained = io::ReadTumTrajectory((with_backend / "trajectory.txt").string());
  ASSERT_EQ(chained.size(), estimate.size());
  for (size_t i = 0; i < chained.size(); ++i) {
    EXPECT_EQ(chained.stamps_ns[i], estimate.stamps_ns[i]);
    EXPECT_LT(Difference(chained.T_parent_body[i], estimate.T_parent_body[i]).trans_m, 1e-6) << i;
  }
  EXPECT_TRUE(fs::exists(with_backend / "loops.csv"));
  EXPECT_GT(fs::file_size(with_backend / "map.bt"), 1000u);
  EXPECT_EQ(ReadCsv(with_backend / "frames.csv").size(), rows.size());
}

TEST(SlamCommand, Runs3dlmSacIaOnTheRobotScenario) {
  const std::string scenario = "scenes/scenarios/corridor_3dlm.yaml";
  const fs::path dir = TempDir("robot_3dlm");
  const int kFrames = 6;
  const fs::path dataset = Simulate(dir, scenario, "--frames " + std::to_string(kFrames));
  ASSERT_TRUE(fs::exists(dataset / "localizer.txt"));

  const fs::path result = dir / "result";
  const CommandResult r = RunRgbdlab("slam " + dataset.string() +
                                     " -c slam/configs/3dlm_sacia_icp.yaml -o " + result.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::printf("[ measured ] %s", r.output.c_str());
  const auto rows = ReadCsv(result / "frames.csv");
  ASSERT_EQ(rows.size(), static_cast<size_t>(kFrames) + 1);
  const auto counts = Decisions(rows);
  EXPECT_GE(counts.count("accepted") ? counts.at("accepted") : 0, kFrames / 2);
  EXPECT_EQ(io::ReadTumTrajectory((result / "trajectory.txt").string()).size(),
            static_cast<size_t>(kFrames));
}

TEST(SlamCommand, RunsTheFusedEkfOnTheRobotScenarioAndEvaluatesItsConsistency) {
  const fs::path dir = TempDir("robot_ekf");
  const int kFrames = 8;
  const fs::path dataset =
      Simulate(dir, "scenes/scenarios/corridor_3dlm.yaml", "--frames " + std::to_string(kFrames));
  ASSERT_TRUE(fs::exists(dataset / "odometry.txt"));
  ASSERT_TRUE(fs::exists(dataset / "groundtruth_base.txt"));

  const fs::path result = dir / "result";
  const CommandResult r =
      RunRgbdlab("slam " + dataset.string() + " -c slam/configs/ekf_fused.yaml -o " +
                 result.string() + " --set fusion.accelerometer=true");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto covariance = ReadCsv(result / "covariance.csv");
  ASSERT_EQ(covariance.size(), static_cast<size_t>(kFrames) + 1);  // the header and a row each
  EXPECT_EQ(covariance[0].size(), 41u);
  EXPECT_EQ(io::ReadTumTrajectory((result / "trajectory.txt").string()).size(),
            static_cast<size_t>(kFrames));
  // every update applied after the first frame (row 1): odometry and the accelerometer; vision
  // from the third, as the second frame's is the first match with the features of the first and
  // starts the chain of visual measurements
  for (size_t i = 2; i < covariance.size(); ++i) {
    EXPECT_GE(std::stod(covariance[i][38]), 0.0) << "nis_odometry, row " << i;
    EXPECT_EQ(std::stod(covariance[i][39]) >= 0.0, i >= 3) << "nis_visual, row " << i;
    EXPECT_GE(std::stod(covariance[i][40]), 0.0) << "nis_accelerometer, row " << i;
  }

  const CommandResult e = RunRgbdlab("evaluate " + dataset.string() + " " + result.string());
  ASSERT_EQ(e.exit_code, 0) << e.output;
  const auto metrics = nlohmann::json::parse(io::ReadTextFile((result / "metrics.json").string()));
  const auto& fusion = metrics.at("fusion");
  std::printf("[ measured ] fusion %s\n", fusion.dump().c_str());
  EXPECT_EQ(fusion.at("frames"), kFrames);
  ASSERT_TRUE(fusion.at("nees_mean").is_number());
  EXPECT_GE(fusion.at("nees_mean").get<double>(), 0.0);
  EXPECT_EQ(fusion.at("nees").at("samples"), kFrames);
  EXPECT_EQ(fusion.at("nis").at("visual").at("samples"), kFrames - 2);
  EXPECT_DOUBLE_EQ(fusion.at("visual_share").get<double>(), (kFrames - 2.0) / (kFrames - 1.0));
  EXPECT_LT(metrics.at("ate").at("rmse_m").get<double>(), 0.05);

  // a pipeline without the EKF writes no covariance.csv, and its fusion metrics are null
  const fs::path plain = dir / "plain";
  ASSERT_EQ(RunRgbdlab("slam " + dataset.string() + " -c slam/configs/rgbd_icp_raw.yaml -o " +
                       plain.string())
                .exit_code,
            0);
  EXPECT_FALSE(fs::exists(plain / "covariance.csv"));
  ASSERT_EQ(RunRgbdlab("evaluate " + dataset.string() + " " + plain.string()).exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(io::ReadTextFile((plain / "metrics.json").string()))
                  .at("fusion")
                  .is_null());
}

TEST(SlamCommand, TheBlankCorridorGivesTheCameraNoFeaturesWhereTheCorridorHasMany) {
  // paper 003's scarce landmarks: the Kinect of the P3-DX at x = 13 m (inside the blank stretch
  // 9..17 m of corridor_blank.yaml), looking at the left wall, the right wall and down the
  // corridor towards the start; the same poses in corridor.yaml
  const fs::path dir = TempDir("blank_corridor");
  std::map<std::string, std::vector<int>> keypoints;
  for (const std::string scene : {"corridor", "corridor_blank"}) {
    const fs::path scenario = dir / (scene + ".yaml");
    io::WriteFileAtomic(scenario.string(),
                        "scene: " + fs::absolute("scenes/" + scene + ".yaml").string() +
                            "\nseed: 1\nrig:\n  type: static\n  poses:\n"
                            "    - {xyz: [13, 0, 0.3], rpy_deg: [0, 0, 90]}\n"
                            "    - {xyz: [13, 0, 0.3], rpy_deg: [0, 0, -90]}\n"
                            "    - {xyz: [13, 0, 0.3], rpy_deg: [0, 0, 180]}\n");
    const fs::path dataset = Simulate(dir / scene, scenario.string());
    io::DatasetReader reader(dataset.string());
    while (auto frame = reader.Next()) {
      keypoints[scene].push_back(static_cast<int>(slam::DetectFeatures(*frame).points.size()));
    }
    ASSERT_EQ(keypoints[scene].size(), 3u) << scene;
  }
  for (size_t i = 0; i < 3; ++i) {
    std::printf(
        "[ measured ] view %zu: %d ORB keypoints with depth in corridor, %d in "
        "corridor_blank\n",
        i,
        keypoints["corridor"][i],
        keypoints["corridor_blank"][i]);
    EXPECT_GT(keypoints["corridor"][i], 50) << i;
  }
  // the walls beside the camera are blank; down the corridor only the far end (beyond 4 m) has
  // anything to detect
  EXPECT_LT(keypoints["corridor_blank"][0], 20);
  EXPECT_LT(keypoints["corridor_blank"][1], 20);
  EXPECT_LT(keypoints["corridor_blank"][2], keypoints["corridor"][2] / 4);
}

}  // namespace
}  // namespace rgbdlab
