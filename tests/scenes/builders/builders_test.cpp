#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "scenes/builders/furniture.hpp"
#include "scenes/builders/humanoid.hpp"
#include "scenes/mesh_io.hpp"
#include "scenes/primitives.hpp"
#include "scenes/textures.hpp"
#include "tests/scenes/scene_testing.hpp"

namespace rgbdlab::scenes {
namespace {

using namespace scene_testing;  // NOLINT(google-build-using-namespace)

TEST(Humanoid, IsAboutAPersonsSizeAndStandsOnTheOrigin) {
  const TriangleMesh person = MakeHumanoid();
  const Eigen::AlignedBox3d bounds = Bounds(person);
  EXPECT_NEAR(bounds.max().z(), 1.75, 0.01);
  EXPECT_NEAR(bounds.min().z(), 0.0, 0.01);
  EXPECT_LT(bounds.max().y() - bounds.min().y(), 0.7);
  EXPECT_GT(bounds.max().y() - bounds.min().y(), 0.4);
  EXPECT_EQ(person.uvs.size(), person.vertices.size());
  const TriangleMesh child = MakeHumanoid(HumanoidConfig{.height_m = 1.2, .stride_deg = 30});
  EXPECT_NEAR(Bounds(child).max().z(), 1.2, 0.01);
  EXPECT_THROW(MakeHumanoid(HumanoidConfig{.height_m = -1.0}), std::invalid_argument);
}

TEST(BoxRoom, MakesAClosedRoomWithConsecutiveIds) {
  const std::vector<SceneObject> room = BoxRoom(BoxRoomConfig{}, 10);
  ASSERT_EQ(room.size(), 6u);
  for (size_t i = 0; i < room.size(); ++i) EXPECT_EQ(room[i].id, 10 + i);
  Scene scene;
  scene.objects = room;
  const Eigen::AlignedBox3d bounds = Bounds(StaticSurfaceWorld(scene));
  EXPECT_NEAR(bounds.max().x(), 3.1, 1e-6);
  EXPECT_NEAR(bounds.min().z(), -0.1, 1e-6);
  EXPECT_NEAR(bounds.max().z(), 2.9, 1e-6);
}

TEST(HumanoidConfig, DefaultsAreValidAndInvalidIsRejected) {
  EXPECT_FALSE(HumanoidConfig{}.Validate().has_value());
  EXPECT_TRUE(HumanoidConfig{.height_m = 0.1}.Validate().has_value());
  EXPECT_TRUE(HumanoidConfig{.stride_deg = 120}.Validate().has_value());
  EXPECT_TRUE(HumanoidConfig{.segments = 2}.Validate().has_value());
  EXPECT_TRUE(HumanoidConfig{.texture_scale_m = 0}.Validate().has_value());
}

TEST(HumanoidConfig, YamlRoundTrip) {
  const HumanoidConfig config{.height_m = 1.6, .stride_deg = 20, .segments = 8};
  HumanoidConfig back;
  ReadConfig(ParseYaml(SaveYaml(config), "saved.yaml"), "saved.yaml", &back);
  EXPECT_EQ(back.height_m, 1.6);
  EXPECT_EQ(back.stride_deg, 20);
  EXPECT_EQ(back.segments, 8);
}

}  // namespace
}  // namespace rgbdlab::scenes
