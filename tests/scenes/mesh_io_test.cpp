#include "scenes/mesh_io.hpp"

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
#include "scenes/primitives.hpp"
#include "scenes/textures.hpp"
#include "tests/scenes/scene_testing.hpp"

namespace rgbdlab::scenes {
namespace {

using ::testing::HasSubstr;
using namespace scene_testing;  // NOLINT(google-build-using-namespace)

TEST(Obj, ParsesFacesWithTextureCoordinatesAndNegativeIndices) {
  const TriangleMesh mesh = ParseObj(R"(# a quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
f -4/-4 -2/-2 -1/-1
)",
                                     "quad.obj");
  EXPECT_EQ(mesh.triangles.size(), 3u);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  ASSERT_EQ(mesh.uvs.size(), 4u);
  EXPECT_EQ(mesh.uvs[2], Eigen::Vector2f(1, 1));
  EXPECT_THAT(ErrorOf([] { ParseObj("v 0 0 0\nf 1 2 3\n", "bad.obj"); }),
              HasSubstr("bad.obj: line 2"));
}

TEST(Obj, SceneMeshObjectLoadsRelativeToTheSceneFileWithScale) {
  const TempDir dir;
  io::WriteFileAtomic(dir.File("meshes/tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  io::WriteFileAtomic(dir.File("scene.yaml"), R"(
objects:
  - {id: 1, name: tri, type: mesh, file: meshes/tri.obj, scale: 2.0}
)");
  const Scene scene = LoadScene(dir.File("scene.yaml"));
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(scene.name, "scene");
  EXPECT_NEAR(SurfaceArea(scene.objects[0].mesh), 2.0, kAreaTolM2);
}

}  // namespace
}  // namespace rgbdlab::scenes
