#include "sim/world/world_model.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::sim {
namespace {

constexpr double kDistTolM = 1e-5;

TEST(WorldModel, CastRayHitsAWallAtItsDistance) {
  const WorldModel world(testing::SceneOf({testing::WallAt(2.5, 7)}));
  const WorldSnapshot snapshot = world.SceneAt(0);
  const auto hit = snapshot.CastRay({0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance_m, 2.5, kDistTolM);
  EXPECT_EQ(hit->object_id, 7);
  EXPECT_NEAR(hit->normal_world.z(), -1.0, 1e-6);  // faces the ray origin
  EXPECT_FALSE(snapshot.CastRay({0, 0, 0}, {0, 0, -1}).has_value());
}

TEST(WorldModel, DynamicObjectsAreWhereTheirPathSaysAtEachTime) {
  scenes::SceneObject mover =
      testing::StaticObject(2, "mover", testing::Box({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}));
  mover.dynamic = true;
  Pose start = Pose::Identity();
  start.translation() = Eigen::Vector3d(0, 0, 1.0);
  Pose end = Pose::Identity();
  end.translation() = Eigen::Vector3d(0, 0, 2.0);
  mover.path = {{0.0, start}, {1.0, end}, {2.0, start}};
  mover.T_world_object = start;
  const WorldModel world(testing::SceneOf({testing::WallAt(5.0, 1), mover}));

  // t = 0: the box front face at z = 0.8; t = 0.5 s: at 1.3; the wall behind it
  const auto at0 = world.SceneAt(0).CastRay({0, 0, 0}, {0, 0, 1});
  const auto at_half = world.SceneAt(500'000'000).CastRay({0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(at0 && at_half);
  EXPECT_EQ(at0->object_id, 2);
  EXPECT_NEAR(at0->distance_m, 0.8, kDistTolM);
  EXPECT_NEAR(at_half->distance_m, 1.3, kDistTolM);
  const auto beside = world.SceneAt(0).CastRay({0.5, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(beside);
  EXPECT_EQ(beside->object_id, 1);
}

TEST(WorldModel, RejectsATriangleIndexOutOfRange) {
  scenes::SceneObject bad = testing::WallAt(2.0);
  bad.mesh.triangles.push_back({0, 1, 9});
  EXPECT_THROW(WorldModel(testing::SceneOf({bad})), std::invalid_argument);
}

TEST(WorldModel, RejectsUvsThatDoNotMatchTheVertices) {
  scenes::SceneObject bad = testing::WallAt(2.0);
  bad.mesh.uvs.pop_back();
  EXPECT_THROW(WorldModel(testing::SceneOf({bad})), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::sim
