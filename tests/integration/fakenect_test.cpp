// A simulated dataset through the real libfreenect: `rgbdlab export --to fakenect` writes the dump
// that libfreenect's emulator (fakenect, Debian libfreenect-bin) replays as a Kinect v1, and
// `rgbdlab record --device freenect` under fakenect reads it back through libfreenect's API
// (FAKENECT_PATH names the dump, LD_LIBRARY_PATH puts fakenect's libfreenect first). The recorded
// depth and RGB PNGs are the dataset's, byte for byte, and so are the accelerometer readings.

#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/io/accelerometer_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab {
namespace {

namespace fs = std::filesystem;
using test::RunRgbdlab;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_fakenect_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Bytes(const fs::path& p) {
  return io::ReadTextFile(p.string());
}

TEST(Fakenect, ASimulatedRunReadsBackThroughLibfreenectByteForByte) {
  const fs::path dir = TempDir("roundtrip");
  const std::string dataset = (dir / "dataset").string();
  const auto simulated = RunRgbdlab(
      "simulate scenes/scenarios/corridor_walk.yaml --frames 6 --preview-frames 0 -o " + dataset +
      " --set sensor.register_depth=false --set dataset.start_time=1311868164.363181");
  ASSERT_EQ(simulated.exit_code, 0) << simulated.output;
  const std::string dump = (dir / "dump").string();
  const auto exported = RunRgbdlab("export " + dataset + " --to fakenect -o " + dump);
  ASSERT_EQ(exported.exit_code, 0) << exported.output;
  EXPECT_TRUE(fs::exists(dump + "/INDEX.txt"));

  const std::string recorded = (dir / "recorded").string();
  const std::string under_fakenect = "FAKENECT_PATH=" + dump + " LD_LIBRARY_PATH=" FAKENECT_LIBDIR;
  const auto record = test::RunShell(under_fakenect + " " + RGBDLAB_BINARY +
                                     " record --device freenect -o " + recorded);
  ASSERT_EQ(record.exit_code, 0) << record.output;

  const std::vector<io::ImageEntry> depth_in = io::ReadImageList(dataset + "/depth.txt");
  const std::vector<io::ImageEntry> depth_out = io::ReadImageList(recorded + "/depth.txt");
  const std::vector<io::ImageEntry> rgb_in = io::ReadImageList(dataset + "/rgb.txt");
  const std::vector<io::ImageEntry> rgb_out = io::ReadImageList(recorded + "/rgb.txt");
  ASSERT_EQ(depth_out.size(), depth_in.size());
  ASSERT_EQ(rgb_out.size(), rgb_in.size());
  for (size_t i = 0; i < depth_in.size(); ++i) {
    EXPECT_EQ(Bytes(recorded + "/" + depth_out[i].file), Bytes(dataset + "/" + depth_in[i].file))
        << "depth " << i;
    EXPECT_EQ(Bytes(recorded + "/" + rgb_out[i].file), Bytes(dataset + "/" + rgb_in[i].file))
        << "rgb " << i;
  }
  const io::AccelerometerSamples accel_in = io::ReadAccelerometer(dataset + "/accelerometer.txt");
  const io::AccelerometerSamples accel_out = io::ReadAccelerometer(recorded + "/accelerometer.txt");
  ASSERT_EQ(accel_out.size(), accel_in.size());
  for (size_t i = 0; i < accel_in.size(); ++i) {
    EXPECT_EQ(accel_out.accel_mps2[i], accel_in.accel_mps2[i]) << i;
  }
  // the recording is a dataset of the device: IR-camera depth, no truth
  const io::DatasetCalibration calibration =
      io::LoadDatasetCalibration(recorded + "/calibration.yaml");
  EXPECT_FALSE(calibration.depth_registered);
  EXPECT_FALSE(fs::exists(recorded + "/groundtruth.txt"));
  io::DatasetReader reader(recorded);
  EXPECT_EQ(reader.size_hint(), depth_in.size());
}

TEST(Fakenect, ADumpNeedsTheIrCamerasDepth) {
  const fs::path dir = TempDir("registered");
  const std::string dataset = (dir / "dataset").string();
  ASSERT_EQ(
      RunRgbdlab("simulate scenes/scenarios/lab_desk_pair.yaml --preview-frames 0 -o " + dataset)
          .exit_code,
      0);
  const auto exported =
      RunRgbdlab("export " + dataset + " --to fakenect -o " + (dir / "dump").string());
  EXPECT_EQ(exported.exit_code, 1);
  EXPECT_THAT(exported.output, testing::HasSubstr("register_depth=false"));
  EXPECT_FALSE(fs::exists(dir / "dump"));
}

TEST(Fakenect, AMissingDeviceIsAOneLineError) {
  const fs::path dir = TempDir("missing");
  const auto record = RunRgbdlab("record --device freenect -o " + (dir / "out").string());
  EXPECT_EQ(record.exit_code, 1);
  EXPECT_EQ(record.output,
            "rgbdlab record: error: --device freenect: no Kinect v1 found (libfreenect sees 0 "
            "devices); plug one in, or replay a dump with fakenect\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
  const auto slam = RunRgbdlab("slam --source freenect -c slam/configs/rgbd_icp_raw.yaml -o " +
                               (dir / "result").string());
  EXPECT_EQ(slam.exit_code, 1);
  EXPECT_THAT(slam.output, testing::HasSubstr("no Kinect v1 found"));
  EXPECT_EQ(RunRgbdlab("record --device openni2 -o " + (dir / "out").string()).output,
            "rgbdlab record: error: --device 'openni2': expected freenect\n");
}

}  // namespace
}  // namespace rgbdlab
