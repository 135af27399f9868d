#include "core/io/accelerometer_io.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / "rgbdlab_accelerometer_io_test" / name;
  WriteFileAtomic(path.string(), text);
  return path.string();
}

TEST(AccelerometerIo, ReadsTumRgbdLines) {
  // TUM RGB-D's layout: comment header, then "timestamp ax ay az"
  const std::string path = WriteTemp("tum.txt",
                                     "# accelerometer data\n"
                                     "# file: 'rgbd_dataset_freiburg1_xyz.bag'\n"
                                     "# timestamp ax ay az\n"
                                     "1305031102.160407 -0.0325 -9.7806 -0.3542\n"
                                     "\n"
                                     "1305031102.170402 -0.0450 -9.7678 -0.3290\n");
  const AccelerometerSamples s = ReadAccelerometer(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.stamps_ns[0], 1305031102160407000);
  EXPECT_EQ(s.accel_mps2[1], Eigen::Vector3d(-0.0450, -9.7678, -0.3290));
}

TEST(AccelerometerIo, FormatReadsBackAsRecorded) {
  AccelerometerSamples s;
  s.Append(0, Eigen::Vector3d(0.0, -9.80665, 0.0));
  s.Append(33'333'333, Eigen::Vector3d(0.0119741, -9.7946759, -0.1197));
  const AccelerometerSamples back = ReadAccelerometer(WriteTemp("rt.txt", FormatAccelerometer(s)));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.stamps_ns, s.stamps_ns);
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(back.accel_mps2[i], RecordedAccelerometer(s.accel_mps2[i]));
    EXPECT_LT((back.accel_mps2[i] - s.accel_mps2[i]).cwiseAbs().maxCoeff(), 0.5e-4);
  }
}

TEST(AccelerometerIo, ErrorsNameFileAndLine) {
  const std::string three = WriteTemp("three.txt", "# h\n0.0 1 2\n");
  try {
    ReadAccelerometer(three);
    FAIL() << "accepted 3 columns";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(three + ":2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadAccelerometer(WriteTemp("nan.txt", "0.0 1 nan 2\n")), std::invalid_argument);
  EXPECT_THROW(ReadAccelerometer(WriteTemp("back.txt", "1.0 0 0 9.8\n0.5 0 0 9.8\n")),
               std::invalid_argument);
  EXPECT_THROW(ReadAccelerometer("/nonexistent/accelerometer.txt"), std::exception);
}

}  // namespace
}  // namespace rgbdlab::io
