// Tests of the OctoMap occupancy map (RESULT/map.bt): the config, ray casting against a wall read
// back from the .bt bytes with OctoMap itself, range truncation, the point stride, and the map
// that Pipeline::Finish builds with a back end.

#include "slam/mapping/occupancy_map.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "slam/pipeline/pipeline.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

using ::testing::StartsWith;

// the camera of the wall tests: turned and moved, so that the camera-to-map transform matters
Pose TiltedCamera() {
  Pose T_map_camera(Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.3, 1.0, -0.2).normalized()));
  T_map_camera.translation() = Eigen::Vector3d(0.4, -1.3, 0.8);
  return T_map_camera;
}

// a wall of points z = depth_m in the camera frame, |x|, |y| <= half_m, every 1 cm
PointCloud Wall(double depth_m, double half_m = 0.5) {
  PointCloud wall;
  const int n = static_cast<int>(std::lround(half_m / 0.01));
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) wall.emplace_back(0.01 * i, 0.01 * j, depth_m);
  }
  return wall;
}

// the tree of a .bt string, read back with OctoMap's own reader
std::unique_ptr<octomap::OcTree> ReadBack(const std::string& bt) {
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  std::istringstream in(bt);
  EXPECT_TRUE(tree->readBinary(in));
  return tree;
}

// what the tree knows at camera-frame point p: -1 unknown, 0 free, 1 occupied
int StateAt(const octomap::OcTree& tree, const Pose& T_map_camera, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = T_map_camera * p;
  const octomap::OcTreeNode* node =
      tree.search(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
  if (node == nullptr) return -1;
  return tree.isNodeOccupied(node) ? 1 : 0;
}

// the leaves of the tree with their centres in the camera frame
struct Leaf {
  Eigen::Vector3d center_camera;
  double size_m = 0.0;
  bool occupied = false;
};

std::vector<Leaf> LeavesInCamera(const octomap::OcTree& tree, const Pose& T_map_camera) {
  std::vector<Leaf> leaves;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const octomap::point3d c = it.getCoordinate();
    leaves.push_back({T_map_camera.inverse() * Eigen::Vector3d(c.x(), c.y(), c.z()),
                      it.getSize(),
                      tree.isNodeOccupied(*it)});
  }
  return leaves;
}

TEST(OccupancyMapConfig, DefaultsAreValid) {
  const OccupancyMapConfig config;
  EXPECT_FALSE(config.Validate());
  EXPECT_EQ(config.resolution_m, 0.05);
  EXPECT_EQ(config.max_range_m, 4.0);
}

TEST(OccupancyMapConfig, RejectsInvalid) {
  using testing::RejectsNaming;
  EXPECT_TRUE(
      RejectsNaming(OccupancyMapConfig{.resolution_m = 0}, "OccupancyMapConfig::resolution_m"));
  EXPECT_TRUE(
      RejectsNaming(OccupancyMapConfig{.resolution_m = std::numeric_limits<double>::quiet_NaN()},
                    "OccupancyMapConfig::resolution_m"));
  EXPECT_TRUE(
      RejectsNaming(OccupancyMapConfig{.max_range_m = -1}, "OccupancyMapConfig::max_range_m"));
  EXPECT_TRUE(
      RejectsNaming(OccupancyMapConfig{.point_stride = 0}, "OccupancyMapConfig::point_stride"));
  EXPECT_THROW(BuildOccupancyMapBt({}, OccupancyMapConfig{.point_stride = 0}),
               std::invalid_argument);
  // the back end validates it under its own name
  BackendConfig backend;
  backend.occupancy.max_range_m = 0;
  EXPECT_TRUE(RejectsNaming(backend, "BackendConfig::occupancy: OccupancyMapConfig::max_range_m"));
}

TEST(OccupancyMapConfig, YamlRoundTrip) {
  EXPECT_TRUE(testing::YamlRoundTrips(OccupancyMapConfig{
      .resolution_m = 0.1, .max_range_m = 3.5, .point_stride = 4, .discretize = false}));
  BackendConfig backend;
  backend.occupancy.resolution_m = 0.02;
  EXPECT_TRUE(testing::YamlRoundTrips(backend));
  EXPECT_THAT(SaveYaml(backend), ::testing::HasSubstr("occupancy:\n  resolution_m: 0.02"));
}

TEST(BuildOccupancyMapBt, WritesOctoMapsBinaryFormat) {
  const PointCloud wall = Wall(2.0);
  const std::string bt = BuildOccupancyMapBt({{wall, Pose::Identity()}});
  EXPECT_THAT(bt, StartsWith("# Octomap OcTree binary file"));
  const auto tree = ReadBack(bt);
  EXPECT_EQ(tree->getResolution(), 0.05);
  EXPECT_GT(tree->getNumLeafNodes(), 0u);
  // no scans: an empty tree, still a .bt
  const auto empty = ReadBack(BuildOccupancyMapBt({}));
  EXPECT_EQ(empty->size(), 0u);
}

TEST(BuildOccupancyMapBt, WritesTheBytesOfOctoMapsOwnWriter) {
  // the same scans inserted with OctoMap directly, written with OcTree::writeBinary
  const Pose T_map_camera = TiltedCamera();
  const PointCloud wall = Wall(2.0);
  const PointCloud far = Wall(5.0, 0.8);
  for (const bool discretize : {true, false}) {
    octomap::OcTree reference(0.05);
    for (const PointCloud* points : {&wall, &far}) {
      octomap::Pointcloud cloud;
      for (const Eigen::Vector3d& p : *points) {
        const Eigen::Vector3d q = T_map_camera * p;
        cloud.push_back(
            static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
      }
      const Eigen::Vector3d o = T_map_camera.translation();
      reference.insertPointCloud(
          cloud,
          octomap::point3d(
              static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())),
          4.0,
          false,
          discretize);
    }
    std::ostringstream expected;
    ASSERT_TRUE(reference.writeBinary(expected));
    EXPECT_EQ(BuildOccupancyMapBt({{wall, T_map_camera}, {far, T_map_camera}},
                                  {.discretize = discretize}),
              expected.str());
  }
}

TEST(BuildOccupancyMapBt, AWallIsOccupiedAndTheSpaceBeforeItFree) {
  const Pose T_map_camera = TiltedCamera();
  const PointCloud wall = Wall(2.0);
  for (const bool discretize : {true, false}) {
    SCOPED_TRACE(discretize ? "discretize" : "every ray");
    const OccupancyMapConfig config{.discretize = discretize};
    const auto tree = ReadBack(BuildOccupancyMapBt({{wall, T_map_camera}}, config));

    // occupied at the wall, free along the rays to it, unknown behind it and beside the view
    for (const double x : {-0.45, -0.2, 0.0, 0.13, 0.45}) {
      for (const double y : {-0.45, 0.0, 0.31}) {
        EXPECT_EQ(StateAt(*tree, T_map_camera, {x, y, 2.0}), 1) << x << " " << y;
        for (const double t : {0.25, 0.5, 0.75}) {
          EXPECT_EQ(StateAt(*tree, T_map_camera, t * Eigen::Vector3d(x, y, 2.0)), 0)
              << t << " " << x << " " << y;
        }
        EXPECT_EQ(StateAt(*tree, T_map_camera, {x, y, 2.3}), -1) << x << " " << y;
      }
    }
    EXPECT_EQ(StateAt(*tree, T_map_camera, {1.5, 0.0, 1.0}), -1);

    // every occupied leaf touches the wall plane, every free one lies between camera and wall
    // (a pruned leaf of edge s counts as (s / 5 cm)^3 cells)
    double occupied = 0;
    double free = 0;
    for (const Leaf& leaf : LeavesInCamera(*tree, T_map_camera)) {
      const double half_diagonal_m = 0.5 * std::sqrt(3.0) * leaf.size_m + 1e-6;
      const double cells = std::pow(leaf.size_m / 0.05, 3);
      if (leaf.occupied) {
        occupied += cells;
        EXPECT_LE(std::abs(leaf.center_camera.z() - 2.0), half_diagonal_m);
      } else {
        free += cells;
        EXPECT_LT(leaf.center_camera.z(), 2.0 + half_diagonal_m);
        EXPECT_GT(leaf.center_camera.z(), -half_diagonal_m);
      }
    }
    // a 1 m x 1 m wall at 5 cm: at least 20 x 20 cells
    EXPECT_GE(occupied, 400);
    EXPECT_GT(free, occupied);
  }
}

TEST(BuildOccupancyMapBt, RaysBeyondMaxRangeAreTruncatedWithoutAnOccupiedEnd) {
  const Pose T_map_camera = TiltedCamera();
  // a wall at 2 m on the left, one at 6 m on the right; 4 m range
  PointCloud points;
  for (const Eigen::Vector3d& p : Wall(2.0, 0.3)) points.push_back(p - Eigen::Vector3d(0.4, 0, 0));
  for (const Eigen::Vector3d& p : Wall(6.0, 0.6)) points.push_back(p + Eigen::Vector3d(1.0, 0, 0));
  const auto tree = ReadBack(BuildOccupancyMapBt({{points, T_map_camera}}));

  EXPECT_EQ(StateAt(*tree, T_map_camera, {-0.4, 0.0, 2.0}), 1);
  // the far wall: not occupied; its rays free up to 4 m, unknown after
  const Eigen::Vector3d far(1.0, 0.0, 6.0);
  EXPECT_EQ(StateAt(*tree, T_map_camera, far), -1);
  EXPECT_EQ(StateAt(*tree, T_map_camera, far * (3.8 / far.norm())), 0);
  EXPECT_EQ(StateAt(*tree, T_map_camera, far * (4.3 / far.norm())), -1);
  for (const Leaf& leaf : LeavesInCamera(*tree, T_map_camera)) {
    const double half_diagonal_m = 0.5 * std::sqrt(3.0) * leaf.size_m + 1e-6;
    EXPECT_LE(leaf.center_camera.norm(), 4.0 + half_diagonal_m);
    if (leaf.occupied) {
      EXPECT_LE(std::abs(leaf.center_camera.z() - 2.0), half_diagonal_m);
    }
  }

  // with a longer range the far wall is there
  const auto longer = ReadBack(BuildOccupancyMapBt({{points, T_map_camera}}, {.max_range_m = 8}));
  EXPECT_EQ(StateAt(*longer, T_map_camera, far), 1);
}

TEST(BuildOccupancyMapBt, StrideSkipsPointsAndNonFinitePointsAreIgnored) {
  // even points on a wall at 2 m, odd ones on a wall at 3 m; NaNs among them
  const PointCloud near = Wall(2.0, 0.3);
  PointCloud points;
  for (const Eigen::Vector3d& p : near) {
    points.push_back(p);
    points.push_back(p + Eigen::Vector3d(0, 0, 1.0));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PointCloud with_nans = points;
  with_nans.insert(with_nans.begin() + 1, 2, Eigen::Vector3d(nan, 0, 1));
  with_nans.emplace_back(0, nan, 1);

  const auto every = ReadBack(BuildOccupancyMapBt({{points, Pose::Identity()}}));
  EXPECT_EQ(StateAt(*every, Pose::Identity(), {0.0, 0.0, 2.0}), 1);
  EXPECT_EQ(StateAt(*every, Pose::Identity(), {0.1, 0.1, 3.0}), 1);

  const auto even =
      ReadBack(BuildOccupancyMapBt({{points, Pose::Identity()}}, {.point_stride = 2}));
  EXPECT_EQ(StateAt(*even, Pose::Identity(), {0.0, 0.0, 2.0}), 1);
  EXPECT_EQ(StateAt(*even, Pose::Identity(), {0.1, 0.1, 3.0}), -1);

  EXPECT_EQ(BuildOccupancyMapBt({{with_nans, Pose::Identity()}}),
            BuildOccupancyMapBt({{points, Pose::Identity()}}));
}

TEST(BuildOccupancyMapBt, LaterScansClearWhatEarlierOnesSawOccupied) {
  // a wall at 1.5 m, then the same view seeing through it to 2.5 m (an object that left): one
  // hit (log-odds +0.85) outweighs two misses (-0.41 each), not three
  const PointCloud near = Wall(1.5, 0.3);
  const PointCloud far = Wall(2.5, 0.5);
  const OccupancyScan seen{near, Pose::Identity()};
  const OccupancyScan through{far, Pose::Identity()};
  const auto twice = ReadBack(BuildOccupancyMapBt({seen, through, through}));
  EXPECT_EQ(StateAt(*twice, Pose::Identity(), {0.0, 0.0, 1.5}), 1);
  const auto thrice = ReadBack(BuildOccupancyMapBt({seen, through, through, through}));
  EXPECT_EQ(StateAt(*thrice, Pose::Identity(), {0.0, 0.0, 1.5}), 0);
  EXPECT_EQ(StateAt(*thrice, Pose::Identity(), {0.0, 0.0, 2.5}), 1);
}

TEST(PipelineFinish, ABackEndBuildsTheOccupancyMapAtTheKeyframePoses) {
  // the box room seen twice from the origin: back wall at z = 3.5, floor at y = 0.8
  const SensorFrame first = testing::RenderBoxRoomDepth(Pose::Identity());
  SensorFrame second = first;
  second.index = 1;
  second.stamp_ns = 33'333'333;

  PipelineConfig config;
  config.backend.enabled = true;
  Pipeline pipeline(config);
  pipeline.Process(first);
  pipeline.Process(second);
  const Estimate estimate = pipeline.Finish();
  ASSERT_FALSE(estimate.occupancy_bt.empty());
  const auto tree = ReadBack(estimate.occupancy_bt);
  // the map frame is the first camera's
  EXPECT_EQ(StateAt(*tree, Pose::Identity(), {0.0, 0.0, 3.5}), 1);
  EXPECT_EQ(StateAt(*tree, Pose::Identity(), {0.0, 0.0, 2.0}), 0);
  EXPECT_EQ(StateAt(*tree, Pose::Identity(), {0.0, 0.0, 3.8}), -1);

  // without a back end there is none
  const PipelineConfig odometry_config;
  Pipeline odometry_only(odometry_config);
  odometry_only.Process(first);
  EXPECT_TRUE(odometry_only.Finish().occupancy_bt.empty());
}

}  // namespace
}  // namespace rgbdlab::slam
