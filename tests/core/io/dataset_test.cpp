#include "core/io/dataset.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_dataset_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

Frame MakeFrame(int i) {
  Frame f;
  f.sensors.index = static_cast<std::uint64_t>(i);
  f.sensors.stamp_ns = 1'000'000'000LL + i * 33'333'333LL;
  f.sensors.intrinsics = {4, 3, 2.0, 2.0, 2.0, 1.5};
  f.sensors.depth = {4, 3, std::vector<float>(12, 0.0f)};
  for (int k = 0; k < 12; ++k) f.sensors.depth.depth_m[k] = 0.5f + 0.001f * (k + i);
  f.sensors.depth.depth_m[5] = 0.0f;  // no measurement
  f.sensors.rgb = {4, 3, std::vector<std::uint8_t>(36)};
  for (int k = 0; k < 36; ++k) f.sensors.rgb.rgb[k] = static_cast<std::uint8_t>(7 * k + i);
  f.sensors.T_odom_body = Pose(Eigen::Translation3d(0.1 * i, 0, 0));
  f.truth.T_world_camera = Pose(Eigen::Translation3d(0.1 * i, 0.5, 1.0));
  f.truth.T_world_body = Pose(Eigen::Translation3d(0.1 * i, 0.5, 0.0));
  f.truth.depth = f.sensors.depth;
  f.truth.labels = {4, 3, std::vector<std::uint16_t>(12, static_cast<std::uint16_t>(3 + i))};
  return f;
}

DatasetCalibration SmallCalibration() {
  DatasetCalibration c;
  c.rgb_intrinsics = {4, 3, 2.0, 2.0, 2.0, 1.5};
  c.ir_intrinsics = c.rgb_intrinsics;
  return c;
}

TEST(Dataset, WriteThenReadGivesTheSameSensorFrames) {
  const fs::path dir = TempDir("roundtrip");
  {
    DatasetWriter writer(dir.string(), SmallCalibration());
    for (int i = 0; i < 3; ++i) writer.Write(MakeFrame(i));
    writer.Finish();
  }
  for (const char* f : {"rgb.txt",
                        "depth.txt",
                        "groundtruth.txt",
                        "groundtruth_base.txt",
                        "odometry.txt",
                        "calibration.yaml"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  DatasetReader reader(dir.string());
  ASSERT_EQ(reader.size_hint(), 3u);
  for (int i = 0; i < 3; ++i) {
    const auto frame = reader.Next();
    ASSERT_TRUE(frame.has_value());
    const Frame expected = MakeFrame(i);
    EXPECT_EQ(frame->stamp_ns, expected.sensors.stamp_ns);
    EXPECT_EQ(frame->rgb.rgb, expected.sensors.rgb.rgb);
    for (int k = 0; k < 12; ++k) {
      // TUM depth PNGs hold 1/5000 m steps
      EXPECT_NEAR(frame->depth.depth_m[k], expected.sensors.depth.depth_m[k], 1e-4);
    }
    EXPECT_EQ(frame->depth.depth_m[5], 0.0f);
    ASSERT_TRUE(frame->T_odom_body.has_value());
    EXPECT_TRUE(frame->T_odom_body->isApprox(*expected.sensors.T_odom_body, 1e-9));
    EXPECT_FALSE(frame->T_map_body_localizer.has_value());
  }
  EXPECT_FALSE(reader.Next().has_value());
  const LabelImage labels = ReadLabelPng((dir / "truth/labels/1.033333333.png").string());
  EXPECT_EQ(labels.ids[0], 4);
}

// a frame whose every number falls between the files' grids: odd depths (and some that a PNG
// cannot hold), rotations, a camera pose with digits beyond calibration.yaml's
Frame OffGridFrame(int i) {
  Frame f = MakeFrame(i);
  for (int k = 0; k < 12; ++k) f.sensors.depth.depth_m[k] = 0.4f + 0.000137f * (k + 3 * i);
  f.sensors.depth.depth_m[2] = -1.0f;
  f.sensors.depth.depth_m[3] = std::nanf("");
  f.sensors.depth.depth_m[4] = 14.0f;  // beyond 65535 / 5000 m
  f.sensors.T_odom_body =
      Pose(Eigen::AngleAxisd(0.3 + 0.1 * i, Eigen::Vector3d(0.2, 0.3, 1.0).normalized())) *
      Eigen::Translation3d(0.1234567891234 * i, -0.98765432123, 0.1);
  f.sensors.T_map_body_localizer = Pose(Eigen::AngleAxisd(-1.1 * i, Eigen::Vector3d::UnitZ())) *
                                   Eigen::Translation3d(1.0 / 3.0, 2.0 / 7.0, 0.0);
  return f;
}

TEST(Dataset, RecordedIsExactlyWhatTheReaderReadsBack) {
  const fs::path dir = TempDir("recorded");
  DatasetCalibration calibration = SmallCalibration();
  calibration.rgb_intrinsics.fx = 2.0 / 3.0;
  calibration.T_base_camera =
      Pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY())) * Eigen::Translation3d(0.1, 0.2, 0.3);
  std::vector<SensorFrame> recorded;
  {
    DatasetWriter writer(dir.string(), calibration);
    for (int i = 0; i < 3; ++i) {
      const Frame frame = OffGridFrame(i);
      writer.Write(frame);
      recorded.push_back(writer.Recorded(frame.sensors));
    }
    writer.Finish();
  }
  DatasetReader reader(dir.string());
  for (int i = 0; i < 3; ++i) {
    const auto frame = reader.Next();
    ASSERT_TRUE(frame.has_value());
    const SensorFrame& r = recorded[static_cast<size_t>(i)];
    EXPECT_EQ(frame->index, r.index);
    EXPECT_EQ(frame->stamp_ns, r.stamp_ns);
    EXPECT_EQ(frame->intrinsics.fx, r.intrinsics.fx);
    EXPECT_EQ(frame->T_body_camera.matrix(), r.T_body_camera.matrix());
    EXPECT_EQ(frame->depth.depth_m, r.depth.depth_m);
    EXPECT_EQ(frame->rgb.rgb, r.rgb.rgb);
    ASSERT_TRUE(frame->T_odom_body && r.T_odom_body);
    EXPECT_EQ(frame->T_odom_body->matrix(), r.T_odom_body->matrix());
    ASSERT_TRUE(frame->T_map_body_localizer && r.T_map_body_localizer);
    EXPECT_EQ(frame->T_map_body_localizer->matrix(), r.T_map_body_localizer->matrix());
    // and the frame as simulated is not already on those grids: the test can tell
    const Frame simulated = OffGridFrame(i);
    EXPECT_NE(simulated.sensors.depth.depth_m[1], r.depth.depth_m[1]);
    EXPECT_NE(simulated.sensors.T_odom_body->matrix(), r.T_odom_body->matrix());
  }
  EXPECT_EQ(recorded[0].depth.depth_m[2], 0.0f);
  EXPECT_EQ(recorded[0].depth.depth_m[3], 0.0f);
  EXPECT_EQ(recorded[0].depth.depth_m[4], 0.0f);
}

TEST(Dataset, AFailedRunLeavesTheOldDatasetUntouched) {
  // a folder of its own: the other tests write their .partial folders beside theirs in parallel
  const fs::path dir = TempDir("untouched") / "dataset";
  fs::create_directories(dir.parent_path());
  {
    DatasetWriter writer(dir.string(), SmallCalibration());
    writer.Write(MakeFrame(0));
    writer.Finish();
  }
  const std::string before = ReadTextFile((dir / "depth.txt").string());
  {
    DatasetWriter writer(dir.string(), SmallCalibration());
    writer.Write(MakeFrame(0));
    writer.Write(MakeFrame(1));
    // destroyed without Finish(), as when a run throws
  }
  EXPECT_EQ(ReadTextFile((dir / "depth.txt").string()), before);
  for (const auto& entry : fs::directory_iterator(dir.parent_path())) {
    EXPECT_THAT(entry.path().string(), testing::Not(testing::HasSubstr(".partial")));
  }
}

TEST(Dataset, BadFilesAreErrorsNamingTheFile) {
  const fs::path dir = TempDir("bad");
  {
    DatasetWriter writer(dir.string(), SmallCalibration());
    writer.Write(MakeFrame(0));
    writer.Finish();
  }
  // a truncated depth PNG
  const std::string png = (dir / "depth/1.000000000.png").string();
  const std::string bytes = ReadTextFile(png);
  WriteFileAtomic(png, bytes.substr(0, bytes.size() / 2));
  DatasetReader reader(dir.string());
  EXPECT_THAT([&] { reader.Next(); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("1.000000000.png")));
  // a malformed list line
  WriteFileAtomic((dir / "depth.txt").string(), "# x\n1.0\n");
  EXPECT_THAT([&] { DatasetReader again(dir.string()); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("depth.txt:2")));
  EXPECT_THROW(DatasetReader("/nonexistent/dataset"), std::runtime_error);
}

TEST(Dataset, FolderWithoutCalibrationUsesTumDefaults) {
  const fs::path dir = TempDir("tum");
  {
    DatasetWriter writer(dir.string(), SmallCalibration());
    writer.Write(MakeFrame(0));
    writer.Finish();
  }
  fs::remove(dir / "calibration.yaml");
  DatasetReader reader(dir.string());
  EXPECT_DOUBLE_EQ(reader.calibration().depth_intrinsics().fx, 525.0);
}

}  // namespace
}  // namespace rgbdlab::io
