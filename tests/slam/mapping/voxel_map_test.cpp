// VoxelMap: insertion, colours, re-voxelization, with pcl::VoxelGrid semantics (VoxelDownsample)
// as the oracle.

#include "slam/mapping/voxel_map.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/config_io.hpp"
#include "core/random.hpp"
#include "slam/filters/voxel_grid.hpp"

namespace rgbdlab::slam {
namespace {

constexpr double kTolM = 1e-9;

PointCloud RandomPoints(int n, std::uint64_t seed, double extent_m) {
  Rng rng(seed);
  PointCloud points;
  for (int i = 0; i < n; ++i) {
    points.emplace_back(rng.Uniform(-extent_m, extent_m),
                        rng.Uniform(-extent_m, extent_m),
                        rng.Uniform(0.5, 0.5 + extent_m));
  }
  return points;
}

Pose MakePose(double yaw_rad, const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()).matrix();
  T.translation() = t;
  return T;
}

TEST(VoxelMap, AveragesThePointsAndColoursOfAVoxel) {
  VoxelMap map;  // 2 cm
  map.Insert({{0.001, 0.002, 0.003}, {0.019, 0.018, 0.017}, {0.05, 0.0, 0.0}},
             {Rgb8(10, 20, 30), Rgb8(20, 40, 61), Rgb8(255, 0, 0)},
             Pose::Identity());
  ASSERT_EQ(map.size(), 2u);
  const MapCloud cloud = map.Export();
  ASSERT_EQ(cloud.points.size(), 2u);
  ASSERT_EQ(cloud.colors.size(), 2u);
  // voxel (0,0,0) then (2,0,0): ordered by z, y, x
  EXPECT_TRUE(cloud.points[0].isApprox(Eigen::Vector3d(0.010, 0.010, 0.010), kTolM));
  EXPECT_EQ(cloud.colors[0], Rgb8(15, 30, 46));  // 45.5 rounds up
  EXPECT_TRUE(cloud.points[1].isApprox(Eigen::Vector3d(0.05, 0.0, 0.0), kTolM));
  EXPECT_EQ(cloud.colors[1], Rgb8(255, 0, 0));
}

TEST(VoxelMap, MovesPointsIntoTheMapFrame) {
  VoxelMap map;
  Pose T_map_camera = Pose::Identity();
  T_map_camera.translation() = Eigen::Vector3d(1.0, -2.0, 0.5);
  map.Insert({{0.001, 0.001, 0.001}}, {}, T_map_camera);
  const MapCloud cloud = map.Export();
  ASSERT_EQ(cloud.points.size(), 1u);
  EXPECT_TRUE(cloud.points[0].isApprox(Eigen::Vector3d(1.001, -1.999, 0.501), kTolM));
  EXPECT_TRUE(cloud.colors.empty());
}

TEST(VoxelMap, BinsByFloorSoNegativeCoordinatesGetTheirOwnVoxel) {
  VoxelMap map;
  map.Insert({{-0.001, 0.0, 0.0}, {0.001, 0.0, 0.0}}, {}, Pose::Identity());
  EXPECT_EQ(map.size(), 2u);
}

TEST(VoxelMap, EqualsAVoxelGridOfEveryInsertedPoint) {
  // three clouds from three poses, inserted one by one: the 3DLM map after re-voxelization
  VoxelMap map;
  PointCloud all_map;
  for (int k = 0; k < 3; ++k) {
    const PointCloud points = RandomPoints(4000, 7 + k, 0.3);
    const Pose T_map_camera = MakePose(0.3 * k, Eigen::Vector3d(0.05 * k, -0.02 * k, 0.01));
    map.Insert(points, {}, T_map_camera);
    for (const auto& p : points) all_map.push_back(T_map_camera * p);
  }
  const PointCloud oracle = VoxelDownsample(all_map, {.leaf_size_m = 0.02});
  const MapCloud cloud = map.Export();
  ASSERT_EQ(cloud.points.size(), oracle.size());
  for (size_t i = 0; i < oracle.size(); ++i) {
    ASSERT_LT((cloud.points[i] - oracle[i]).norm(), kTolM) << i;
  }
}

TEST(VoxelMap, RevoxelizesToACoarserGridAsAVoxelGridWould) {
  VoxelMap map;
  const PointCloud points = RandomPoints(6000, 3, 0.4);
  map.Insert(points, std::vector<Rgb8>(points.size(), Rgb8(100, 150, 200)), Pose::Identity());
  const size_t fine = map.size();

  // the same size changes nothing: every centroid lies inside its own voxel
  map.Revoxelize(0.02);
  EXPECT_EQ(map.size(), fine);

  // twice the size merges voxels, weighted by their point counts
  map.Revoxelize(0.04);
  EXPECT_EQ(map.config().voxel_size_m, 0.04);
  const PointCloud oracle = VoxelDownsample(points, {.leaf_size_m = 0.04});
  const MapCloud cloud = map.Export();
  ASSERT_EQ(cloud.points.size(), oracle.size());
  EXPECT_LT(cloud.points.size(), fine);
  for (size_t i = 0; i < oracle.size(); ++i) {
    ASSERT_LT((cloud.points[i] - oracle[i]).norm(), kTolM) << i;
  }
  ASSERT_EQ(cloud.colors.size(), cloud.points.size());
  EXPECT_EQ(cloud.colors.front(), Rgb8(100, 150, 200));
  EXPECT_THROW(map.Revoxelize(0.0), std::invalid_argument);
}

TEST(VoxelMap, GivesUncolouredVoxelsGreyWhenOthersHaveColour) {
  VoxelMap map;
  map.Insert({{0.0, 0.0, 0.0}}, {Rgb8(1, 2, 3)}, Pose::Identity());
  map.Insert({{1.0, 0.0, 0.0}}, {}, Pose::Identity());
  const MapCloud cloud = map.Export();
  ASSERT_EQ(cloud.colors.size(), 2u);
  EXPECT_EQ(cloud.colors[0], Rgb8(1, 2, 3));
  EXPECT_EQ(cloud.colors[1], Rgb8(128, 128, 128));
}

TEST(VoxelMap, IgnoresNonFinitePointsAndChecksColourCount) {
  VoxelMap map;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  map.Insert({{nan, 0.0, 0.0}, {0.0, 1e300, 0.0}, {0.0, 0.0, 1.0}}, {}, Pose::Identity());
  EXPECT_EQ(map.size(), 1u);
  EXPECT_THROW(map.Insert({{0.0, 0.0, 1.0}}, {Rgb8(), Rgb8()}, Pose::Identity()),
               std::invalid_argument);
  map.Clear();
  EXPECT_TRUE(map.empty());
}

TEST(VoxelMap, RefusesToHoldMoreVoxelsThanItsLimitAndNamesTheKey) {
  // 1 um voxels put every point of a 1 m cloud in its own voxel: the map grows with the input
  VoxelMapConfig config;
  config.voxel_size_m = 1e-6;
  VoxelMap map(config, 1000);
  const PointCloud points = RandomPoints(1000, 7, 1.0);
  map.Insert(points, {}, Pose::Identity());
  EXPECT_EQ(map.size(), 1000u);  // the limit itself is allowed
  try {
    map.Insert({{5.0, 5.0, 5.0}}, {}, Pose::Identity());
    ADD_FAILURE() << "the map passed its limit";
  } catch (const std::length_error& e) {
    EXPECT_STREQ(e.what(),
                 "VoxelMapConfig::voxel_size_m 1e-06 m: the map would hold more than 1000 voxels "
                 "of that size (the limit; docs/bad_input.md): use a larger voxel size");
  }
  EXPECT_EQ(map.size(), 1000u);
  map.Insert(points, {}, Pose::Identity());  // points in voxels it holds still go in
  EXPECT_EQ(map.size(), 1000u);
  EXPECT_THROW(VoxelMap(config, 0), std::invalid_argument);
  EXPECT_THROW(VoxelMap(config, VoxelMap::kMaxVoxels + 1), std::invalid_argument);
}

TEST(VoxelMapConfig, DefaultsAreValid) {
  EXPECT_EQ(VoxelMapConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(VoxelMapConfig{}.voxel_size_m, 0.02);  // 3DLM 4.2.5
}

TEST(VoxelMapConfig, RejectsInvalid) {
  for (const double bad : {0.0, -0.02, std::numeric_limits<double>::infinity()}) {
    const VoxelMapConfig config{.voxel_size_m = bad};
    ASSERT_TRUE(config.Validate().has_value());
    EXPECT_NE(config.Validate()->find("VoxelMapConfig::voxel_size_m"), std::string::npos);
    EXPECT_THROW(VoxelMap{config}, std::invalid_argument);
  }
}

TEST(VoxelMapConfig, YamlRoundTrip) {
  VoxelMapConfig back;
  ReadConfig(ParseYaml(SaveYaml(VoxelMapConfig{.voxel_size_m = 0.05}), "rt"), "rt", &back);
  EXPECT_EQ(back.voxel_size_m, 0.05);
}

}  // namespace
}  // namespace rgbdlab::slam
