#include "slam/preprocess/depth_to_cloud.hpp"

#include <gtest/gtest.h>

#include "tests/slam/config_testing.hpp"

namespace rgbdlab::slam {
namespace {

SensorFrame FlatWall(double z) {
  SensorFrame frame;
  frame.intrinsics =
      CameraIntrinsics{.width = 4, .height = 3, .fx = 2.0, .fy = 2.0, .cx = 1.5, .cy = 1.0};
  frame.depth.width = 4;
  frame.depth.height = 3;
  frame.depth.depth_m.assign(12, static_cast<float>(z));
  return frame;
}

TEST(DepthToCloudConfig, DefaultsAreValid) {
  EXPECT_FALSE(DepthToCloudConfig{}.Validate());
}

TEST(DepthToCloudConfig, RejectsInvalid) {
  using testing::RejectsNaming;
  EXPECT_TRUE(
      RejectsNaming(DepthToCloudConfig{.min_range_m = -1}, "DepthToCloudConfig::min_range_m"));
  EXPECT_TRUE(RejectsNaming(DepthToCloudConfig{.min_range_m = 2, .max_range_m = 1},
                            "DepthToCloudConfig::max_range_m"));
  EXPECT_TRUE(
      RejectsNaming(DepthToCloudConfig{.pixel_stride = 0}, "DepthToCloudConfig::pixel_stride"));
}

TEST(DepthToCloudConfig, YamlRoundTrip) {
  EXPECT_TRUE(testing::YamlRoundTrips(
      DepthToCloudConfig{.min_range_m = 0.5, .max_range_m = 4, .pixel_stride = 2}));
}

TEST(DepthToCloud, FlatWallMapsToPointsAtItsDepth) {
  const SensorFrame frame = FlatWall(2.0);
  const PointCloud cloud = DepthToCloud(frame);
  ASSERT_EQ(cloud.size(), 12u);
  for (const auto& p : cloud) EXPECT_DOUBLE_EQ(p.z(), 2.0);
  // pixel (0, 0): x = (0 - 1.5) * 2 / 2
  EXPECT_DOUBLE_EQ(cloud[0].x(), -1.5);
  EXPECT_DOUBLE_EQ(cloud[0].y(), -1.0);
  EXPECT_EQ(DepthToCloud(frame, {.pixel_stride = 2}).size(), 4u);
}

TEST(DepthToCloud, DropsMissingAndOutOfRangeDepth) {
  SensorFrame frame = FlatWall(2.0);
  frame.depth.depth_m[0] = 0.0f;
  frame.depth.depth_m[1] = 9.0f;
  EXPECT_EQ(DepthToCloud(frame).size(), 10u);
}

TEST(DepthToCloud, ThrowsOnMismatchedImage) {
  SensorFrame frame = FlatWall(2.0);
  frame.depth.width = 3;
  EXPECT_THROW(DepthToCloud(frame), std::invalid_argument);
}

TEST(DepthToPixelCloud, KeepsPixelsAndColours) {
  SensorFrame frame = FlatWall(1.0);
  frame.rgb.width = 4;
  frame.rgb.height = 3;
  frame.rgb.rgb.assign(36, 0);
  frame.rgb.rgb[3 * 5 + 1] = 200;  // pixel (1, 1), green
  const PixelCloud cloud = DepthToPixelCloud(frame);
  ASSERT_EQ(cloud.points.size(), 12u);
  ASSERT_EQ(cloud.colors.size(), 12u);
  EXPECT_EQ(cloud.pixels[5], Eigen::Vector2i(1, 1));
  EXPECT_EQ(cloud.colors[5][1], 200);
  EXPECT_EQ(cloud.points[5], DepthToCloud(frame)[5]);
}

}  // namespace
}  // namespace rgbdlab::slam
