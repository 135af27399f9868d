// The exports read back as their consumers read them: OpenCV FileStorage (ORB-SLAM2's and
// RTAB-Map's settings reader) for the YAML files, the TUM list format for associations.txt, and
// the images byte for byte.

#include "core/io/dataset_export.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/persistence.hpp>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_dataset_export_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

DatasetCalibration Calibration() {
  DatasetCalibration c;
  c.rgb_intrinsics = {4, 3, 529.22, 525.56, 2.25, 1.5};
  c.ir_intrinsics = {4, 3, 594.21, 591.04, 1.75, 1.25};
  c.T_rgb_ir = Pose(Eigen::Translation3d(-0.025, 0.0, 0.0));
  c.T_base_camera = Eigen::Translation3d(0.1, -0.2, 0.9) *
                    Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitX());
  return c;
}

// a three-frame dataset with Unix stamps and accelerometer samples
fs::path WriteDataset(const fs::path& dir, const DatasetCalibration& calibration) {
  DatasetWriter writer(dir.string(), calibration);
  for (int i = 0; i < 3; ++i) {
    Frame f;
    f.sensors.index = static_cast<std::uint64_t>(i);
    f.sensors.stamp_ns = 1'311'868'164'363'181'000LL + i * 33'333'333LL;
    f.sensors.depth = {4, 3, std::vector<float>(12, 0.8f + 0.1f * i)};
    f.sensors.rgb = {4, 3, std::vector<std::uint8_t>(36, static_cast<std::uint8_t>(40 * i))};
    f.sensors.accel_camera_mps2 = Eigen::Vector3d(0.1, 9.7, 0.2 * i);
    f.truth.T_world_camera = Pose(Eigen::Translation3d(0.1 * i, 0.5, 1.0));
    writer.Write(f);
  }
  writer.Finish();
  return dir;
}

std::string Bytes(const fs::path& p) {
  return ReadTextFile(p.string());
}

TEST(ExportFormat, ParsesTheThreeNames) {
  EXPECT_EQ(ParseExportFormat("tum"), ExportFormat::kTum);
  EXPECT_EQ(ParseExportFormat("orbslam2"), ExportFormat::kOrbSlam2);
  EXPECT_EQ(ParseExportFormat("rtabmap"), ExportFormat::kRtabMap);
  EXPECT_THAT([] { ParseExportFormat("kinfu"); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("--to kinfu")));
}

TEST(CalibrationYaml, OpenCvFileStorageReadsItAndSoDoesRgbdlab) {
  const fs::path dir = TempDir("calibration");
  const DatasetCalibration c = Calibration();
  WriteDataset(dir / "data", c);
  const std::string path = (dir / "data/calibration.yaml").string();
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_EQ(static_cast<double>(fs["rgb_intrinsics"]["fx"]), 529.22);
  EXPECT_EQ(static_cast<double>(fs["ir_intrinsics"]["cy"]), 1.25);
  EXPECT_EQ(static_cast<int>(fs["rgb_intrinsics"]["width"]), 4);
  EXPECT_EQ(static_cast<double>(fs["depth_scale"]), 5000.0);
  EXPECT_EQ(static_cast<double>(fs["baseline_m"]), 0.075);
  EXPECT_EQ(static_cast<double>(fs["T_base_camera"]["xyz"][2]), 0.9);
  EXPECT_EQ(static_cast<std::string>(fs["depth_registered"]), "true");

  const DatasetCalibration back = LoadDatasetCalibration(path);
  EXPECT_EQ(back.rgb_intrinsics.fx, c.rgb_intrinsics.fx);
  EXPECT_TRUE(back.T_base_camera.isApprox(c.T_base_camera, 1e-9));
  // a calibration.yaml written before the %YAML line and baseline_m reads as it did
  const std::string text = Bytes(path);
  std::string old = text.substr(text.find("# rgbdlab"));
  old = old.substr(0, old.find("baseline_m:"));
  WriteFileAtomic((dir / "old.yaml").string(), old);
  const DatasetCalibration older = LoadDatasetCalibration((dir / "old.yaml").string());
  EXPECT_EQ(older.ir_intrinsics.fx, c.ir_intrinsics.fx);
  EXPECT_EQ(older.baseline_m, 0.075);
}

TEST(Export, OrbSlam2SettingsAndAssociationsReadBack) {
  const fs::path dir = TempDir("orbslam2");
  const DatasetCalibration c = Calibration();
  const fs::path data = WriteDataset(dir / "data", c);
  fs::create_directories(dir / "out");
  ExportDataset(data.string(), ExportFormat::kOrbSlam2, (dir / "out").string());

  cv::FileStorage settings((dir / "out/orbslam2.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(settings.isOpened());
  // registered depth: the RGB camera's intrinsics
  EXPECT_EQ(static_cast<double>(settings["Camera.fx"]), 529.22);
  EXPECT_EQ(static_cast<double>(settings["Camera.fy"]), 525.56);
  EXPECT_EQ(static_cast<double>(settings["Camera.cx"]), 2.25);
  EXPECT_EQ(static_cast<double>(settings["Camera.cy"]), 1.5);
  EXPECT_EQ(static_cast<int>(settings["Camera.width"]), 4);
  EXPECT_NEAR(static_cast<double>(settings["Camera.bf"]), 0.075 * 529.22, 1e-12);
  EXPECT_EQ(static_cast<double>(settings["ThDepth"]), 40.0);
  EXPECT_EQ(static_cast<double>(settings["DepthMapFactor"]), 5000.0);
  EXPECT_EQ(static_cast<double>(settings["Camera.fps"]), 30.0);
  EXPECT_EQ(static_cast<int>(settings["Camera.RGB"]), 1);
  EXPECT_EQ(static_cast<int>(settings["ORBextractor.nFeatures"]), 1000);
  EXPECT_EQ(static_cast<double>(settings["Camera.k1"]), 0.0);

  // associations.txt: "t_rgb rgb t_depth depth", each file there with the dataset's bytes
  std::istringstream lines(Bytes(dir / "out/associations.txt"));
  int n = 0;
  for (std::string t_rgb, rgb, t_depth, depth; lines >> t_rgb >> rgb >> t_depth >> depth; ++n) {
    TimestampNs ns = 0;
    ASSERT_TRUE(ParseSecondsToNs(t_depth, &ns));
    EXPECT_EQ(ns, 1'311'868'164'363'181'000LL + n * 33'333'333LL);
    EXPECT_EQ(t_rgb.size(), std::string("1311868164.363181000").size());  // one width
    EXPECT_EQ(Bytes(dir / "out" / rgb), Bytes(data / rgb));
    EXPECT_EQ(Bytes(dir / "out" / depth), Bytes(data / depth));
  }
  EXPECT_EQ(n, 3);
  for (const char* f : {"rgb.txt", "depth.txt", "groundtruth.txt", "accelerometer.txt"}) {
    EXPECT_EQ(Bytes(dir / "out" / f), Bytes(data / f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir / "out/truth"));
}

TEST(Export, RtabMapCalibrationHasTheCameraAndItsLocalTransform) {
  const fs::path dir = TempDir("rtabmap");
  const DatasetCalibration c = Calibration();
  const fs::path data = WriteDataset(dir / "data", c);
  fs::create_directories(dir / "out");
  ExportDataset(data.string(), ExportFormat::kRtabMap, (dir / "out").string());

  cv::FileStorage calib((dir / "out/rtabmap_camera.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(calib.isOpened());
  EXPECT_EQ(static_cast<std::string>(calib["camera_name"]), "rtabmap_camera");
  EXPECT_EQ(static_cast<int>(calib["image_width"]), 4);
  std::vector<double> K;
  calib["camera_matrix"]["data"] >> K;
  EXPECT_EQ(K, (std::vector<double>{529.22, 0, 2.25, 0, 525.56, 1.5, 0, 0, 1}));
  std::vector<double> local;
  calib["local_transform"]["data"] >> local;
  ASSERT_EQ(local.size(), 12u);
  EXPECT_EQ(static_cast<int>(calib["local_transform"]["rows"]), 3);
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 4; ++col) {
      EXPECT_NEAR(local[4 * r + col], c.T_base_camera.matrix()(r, col), 1e-15) << r << col;
    }
  }
  // one pair per depth image, the same name in both folders
  int pairs = 0;
  for (const auto& entry : fs::directory_iterator(dir / "out/depth_sync")) {
    const fs::path name = entry.path().filename();
    EXPECT_TRUE(fs::exists(dir / "out/rgb_sync" / name)) << name;
    EXPECT_EQ(Bytes(entry.path()), Bytes(data / "depth" / name));
    ++pairs;
  }
  EXPECT_EQ(pairs, 3);
  EXPECT_EQ(Bytes(dir / "out/groundtruth.txt"), Bytes(data / "groundtruth.txt"));
}

TEST(Export, RefusesWhatTheFormatCannotHold) {
  const fs::path dir = TempDir("refused");
  DatasetCalibration unregistered = Calibration();
  unregistered.depth_registered = false;
  const fs::path data = WriteDataset(dir / "data", unregistered);
  fs::create_directories(dir / "out");
  EXPECT_THAT(
      [&] { ExportDataset(data.string(), ExportFormat::kOrbSlam2, (dir / "out").string()); },
      testing::ThrowsMessage<std::invalid_argument>(
          testing::HasSubstr("calibration.yaml: depth_registered is false")));
  // the TUM layout takes any dataset
  EXPECT_NO_THROW(ExportDataset(data.string(), ExportFormat::kTum, (dir / "out").string()));
  // an image list that leads out of the dataset is refused
  WriteFileAtomic((data / "rgb.txt").string(), "1311868164.363181000 ../../escape.png\n");
  fs::remove_all(dir / "out2");
  fs::create_directories(dir / "out2");
  EXPECT_THAT([&] { ExportDataset(data.string(), ExportFormat::kTum, (dir / "out2").string()); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("outside")));
}

}  // namespace
}  // namespace rgbdlab::io
