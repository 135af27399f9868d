#include "sim/world/world_model.hpp"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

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

TEST(WorldModel, AlbedoLanesAreTheAlbedoOfEachLane) {
  // a noise texture (every texel its own colour, so a wrong texel shows), uvs that repeat, are
  // negative, and beyond 2^23 (whole floats)
  auto texture = std::make_shared<RgbImage>();
  texture->width = 64;
  texture->height = 36;
  texture->rgb.resize(3 * 64 * 36);
  std::uint32_t state = 12345;
  for (std::uint8_t& byte : texture->rgb) {
    state = state * 1664525u + 1013904223u;
    byte = static_cast<std::uint8_t>(state >> 24);
  }
  scenes::SceneObject wall = testing::WallAt(2.0);
  wall.mesh.uvs = {{-3.7f, 0.2f}, {5.1f, -1.3f}, {2e7f, 3e7f}, {0.4f, 9.6f}};
  wall.material.texture = texture;
  const WorldModel world(testing::SceneOf({wall}));
  const WorldSnapshot snapshot = world.SceneAt(0);

  constexpr int kN = WorldSnapshot::kAlbedoLanes;
  float u[kN], v[kN];
  for (int k = 0; k < kN; ++k) {
    u[k] = static_cast<float>(k) / kN * 0.7f;
    v[k] = static_cast<float>((5 * k) % kN) / kN * 0.3f;
  }
  // footprints [m] of one level per call (0 to the coarsest), and of several levels
  std::vector<std::vector<float>> footprints_m;
  for (const float f : {0.0f, 0.01f, 0.04f, 0.3f, 100.0f}) footprints_m.emplace_back(kN, f);
  footprints_m.emplace_back();
  for (int k = 0; k < kN; ++k) footprints_m.back().push_back(0.002f * static_cast<float>(k * k));
  for (const unsigned prim : {0u, 1u}) {
    for (const std::vector<float>& footprint_m : footprints_m) {
      float r[kN], g[kN], b[kN];
      snapshot.AlbedoLanes(0, prim, u, v, footprint_m.data(), r, g, b);
      for (int k = 0; k < kN; ++k) {
        const Eigen::Vector3f albedo = snapshot.Albedo(0, prim, u[k], v[k], footprint_m[k]);
        EXPECT_EQ(r[k], albedo.x()) << "lane " << k;
        EXPECT_EQ(g[k], albedo.y()) << "lane " << k;
        EXPECT_EQ(b[k], albedo.z()) << "lane " << k;
      }
    }
  }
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
