#include "core/io/trajectory_io.hpp"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "rgbdlab_trajectory_io_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  WriteFileAtomic(path, text);
  return path;
}

TEST(ParseSecondsToNs, IsExactForTumStamps) {
  TimestampNs ns = 0;
  ASSERT_TRUE(ParseSecondsToNs("1305031102.175304", &ns));
  EXPECT_EQ(ns, 1305031102175304000);
  ASSERT_TRUE(ParseSecondsToNs("-0.5", &ns));
  EXPECT_EQ(ns, -500000000);
  EXPECT_FALSE(ParseSecondsToNs("abc", &ns));
  EXPECT_EQ(FormatNsAsSeconds(1305031102175304000), "1305031102.175304000");
  EXPECT_EQ(FormatNsAsSeconds(0), "0.000000000");
  EXPECT_EQ(FormatNsAsSeconds(-500000000), "-0.500000000");
  EXPECT_EQ(FormatNsAsSeconds(33333333), "0.033333333");
}

// what the TUM and KITTI scripts read (Python's float()): numpy's %.18e and Python's repr
TEST(ParseSecondsToNs, ReadsExponentsAndLongDecimalsToTheNearestNanosecond) {
  TimestampNs ns = 0;
  ASSERT_TRUE(ParseSecondsToNs("1.305031102175304000e+09", &ns));
  EXPECT_EQ(ns, 1305031102175304000);
  ASSERT_TRUE(ParseSecondsToNs("0.30000000000000004", &ns));
  EXPECT_EQ(ns, 300000000);
  ASSERT_TRUE(ParseSecondsToNs("1e3", &ns));
  EXPECT_EQ(ns, 1'000'000'000'000);
  ASSERT_TRUE(ParseSecondsToNs("2.5E-9", &ns));  // a half rounds away from zero
  EXPECT_EQ(ns, 3);
  ASSERT_TRUE(ParseSecondsToNs("-1.0000000014", &ns));
  EXPECT_EQ(ns, -1'000'000'001);
  ASSERT_TRUE(ParseSecondsToNs("0.0000000004e0", &ns));
  EXPECT_EQ(ns, 0);
  ASSERT_TRUE(ParseSecondsToNs(".5", &ns));
  EXPECT_EQ(ns, 500'000'000);
  EXPECT_FALSE(ParseSecondsToNs("1e", &ns));
  EXPECT_FALSE(ParseSecondsToNs("e3", &ns));
  EXPECT_FALSE(ParseSecondsToNs("1e300", &ns));  // beyond int64 nanoseconds
  EXPECT_FALSE(ParseSecondsToNs("1.5.2", &ns));
}

TEST(TumTrajectory, RoundTripKeepsStampsAndPoses) {
  Trajectory t;
  for (int i = 0; i < 5; ++i) {
    const Pose pose = Eigen::Translation3d(0.1 * i, -0.2, 1.0) *
                      Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ());
    t.Append(1'000'000'000LL * i + 33'333'333LL, pose);
  }
  const std::string path = TempFile("roundtrip.txt", FormatTumTrajectory(t, "test"));
  const Trajectory read = ReadTumTrajectory(path);
  ASSERT_EQ(read.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(read.stamps_ns[i], t.stamps_ns[i]);
    EXPECT_TRUE(read.T_parent_body[i].isApprox(t.T_parent_body[i], 1e-8));
  }
}

TEST(TumTrajectory, RecordedTumPoseIsExactlyWhatTheFileGivesBack) {
  Trajectory t;
  for (int i = 0; i < 20; ++i) {
    const Pose pose =
        Eigen::Translation3d(0.123456789123 * i, -2.0 / 3.0, 1e-10 * i) *
        Eigen::AngleAxisd(0.37 * i - 3.0, Eigen::Vector3d(1.0, -0.5, 2.0 + i).normalized());
    t.Append(1'000'000'000LL * i, pose);
  }
  const Trajectory read = ReadTumTrajectory(TempFile("recorded.txt", FormatTumTrajectory(t)));
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(RecordedTumPose(t.T_parent_body[i]).matrix(), read.T_parent_body[i].matrix()) << i;
    EXPECT_NE(t.T_parent_body[i].matrix(), read.T_parent_body[i].matrix()) << i;
  }
}

TEST(TumTrajectory, MalformedLinesNameFileAndLine) {
  const std::string seven = TempFile("seven.txt", "# header\n1.0 0 0 0 0 0 1\n");
  EXPECT_THAT([&] { ReadTumTrajectory(seven); },
              testing::ThrowsMessage<std::invalid_argument>(testing::AllOf(
                  testing::HasSubstr("seven.txt:2"), testing::HasSubstr("8 columns"))));
  const std::string nan = TempFile("nan.txt", "1.0 0 nan 0 0 0 0 1\n");
  EXPECT_THAT([&] { ReadTumTrajectory(nan); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("nan.txt:1")));
  const std::string unsorted = TempFile("unsorted.txt", "2.0 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
  EXPECT_THAT([&] { ReadTumTrajectory(unsorted); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("unsorted.txt:2")));
  const std::string empty = TempFile("empty.txt", "# nothing\n");
  EXPECT_THROW(ReadTumTrajectory(empty), std::invalid_argument);
  EXPECT_THROW(ReadTumTrajectory("/nonexistent/traj.txt"), std::runtime_error);
}

}  // namespace
}  // namespace rgbdlab::io
