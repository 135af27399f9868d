#include "slam/preprocess/depth_to_cloud.hpp"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "tests/testing/config_testing.hpp"
#include "tests/testing/synthetic_clouds.hpp"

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

TEST(ImageNormalsConfig, RejectsInvalid) {
  EXPECT_TRUE(ImageNormalsConfig{}.Validate() == std::nullopt);
  EXPECT_FALSE(ImageNormalsConfig{.window_px = 0}.Validate() == std::nullopt);
  EXPECT_FALSE(ImageNormalsConfig{.max_depth_change = 0.0}.Validate() == std::nullopt);
}

TEST(DepthToOrganizedCloud, NormalsOfTheBoxRoomAreItsWallNormals) {
  // the box room of the ICP tests: back wall z = 3.5, floor y = 0.8, side walls x = -+1.2
  const SensorFrame frame = testing::RenderBoxRoomDepth(Pose::Identity());
  const OrganizedCloud cloud = DepthToOrganizedCloud(frame);
  const CameraIntrinsics& K = frame.intrinsics;
  ASSERT_EQ(cloud.points.size(), static_cast<size_t>(K.width) * K.height);
  int with_normal = 0;
  int checked = 0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      const Eigen::Vector3d& p = cloud.points[i];
      EXPECT_NEAR(p.z(), frame.depth.at(u, v), 1e-6);
      const Eigen::Vector3d& n = cloud.normals[i];
      if (n.isZero()) continue;
      ++with_normal;
      EXPECT_NEAR(n.norm(), 1.0, 1e-9);
      EXPECT_LT(n.dot(p), 0.0);  // faces the camera
      // where the whole window lies on one wall, the normal is that wall's (depth is float:
      // 1e-7 relative); the floor is seen at a grazing angle, so its windows reach far in depth
      const bool back = std::abs(p.z() - 3.5) < 1e-4 && p.y() < 0.6 && std::abs(p.x()) < 1.0;
      const bool floor = std::abs(p.y() - 0.8) < 1e-4 && p.z() < 2.0 && std::abs(p.x()) < 1.0;
      if (back) {
        EXPECT_NEAR(n.z(), -1.0, 1e-4);
      }
      if (floor) {
        EXPECT_NEAR(n.y(), -1.0, 1e-4);
      }
      if (back || floor) {
        ++checked;
        // a flat wall's surface point is the point itself
        EXPECT_LT((cloud.surface_points[i] - p).norm(), 1e-5);
      }
    }
  }
  EXPECT_GT(with_normal, K.width * K.height * 8 / 10);
  EXPECT_GT(checked, 50000);
  // organised means every pixel
  EXPECT_THROW(DepthToOrganizedCloud(frame, {.pixel_stride = 2}), std::invalid_argument);
}

TEST(DepthToOrganizedCloud, DepthJumpsGetNoNormal) {
  // left half at 1 m, right half at 2 m
  SensorFrame frame;
  const CameraIntrinsics& K = frame.intrinsics;
  frame.depth.width = K.width;
  frame.depth.height = K.height;
  frame.depth.depth_m.assign(static_cast<size_t>(K.width) * K.height, 1.0f);
  for (int v = 0; v < K.height; ++v) {
    for (int u = K.width / 2; u < K.width; ++u) frame.depth.depth_m[v * K.width + u] = 2.0f;
  }
  const OrganizedCloud cloud = DepthToOrganizedCloud(frame, {}, {.window_px = 4});
  const int v = K.height / 2;
  for (int u = K.width / 2 - 8; u < K.width / 2 + 8; ++u) {
    EXPECT_TRUE(cloud.normals[static_cast<size_t>(v) * K.width + u].isZero()) << u;
  }
  EXPECT_NEAR(cloud.normals[static_cast<size_t>(v) * K.width + 100].z(), -1.0, 1e-9);
  EXPECT_NEAR(cloud.normals[static_cast<size_t>(v) * K.width + 500].z(), -1.0, 1e-9);
}

// the bytes of a vector of points (NaN compares equal to itself here)
bool SameBytes(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3d)) == 0;
}

TEST(DepthToOrganizedCloud, AReusedCloudIsOverwrittenWhole) {
  // the buffers hold another frame's points, normals and averages first
  const SensorFrame room = testing::RenderBoxRoomDepth(Pose::Identity());
  SensorFrame holes = room;
  for (size_t i = 0; i < holes.depth.depth_m.size(); i += 7) holes.depth.depth_m[i] = 0.0f;
  OrganizedCloud reused;
  DepthToOrganizedCloud(room, {}, {}, &reused);
  DepthToOrganizedCloud(holes, {}, {}, &reused);
  const OrganizedCloud fresh = DepthToOrganizedCloud(holes);
  EXPECT_EQ(reused.width, fresh.width);
  EXPECT_EQ(reused.height, fresh.height);
  EXPECT_TRUE(SameBytes(reused.points, fresh.points));
  EXPECT_TRUE(SameBytes(reused.normals, fresh.normals));
  EXPECT_TRUE(SameBytes(reused.surface_points, fresh.surface_points));
}

}  // namespace
}  // namespace rgbdlab::slam
