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
#include "scenes/scene.hpp"
#include "scenes/textures.hpp"
#include "tests/scenes/scene_testing.hpp"

namespace rgbdlab::scenes {
namespace {

using ::testing::HasSubstr;
using namespace scene_testing;  // NOLINT(google-build-using-namespace)

TEST(SceneErrors, UnknownKeyNamesFileAndKey) {
  const std::string error = ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1]}
  - {id: 2, name: b, type: box, size_m: [1, 1, 1], colour: [1, 0, 0]}
)");
  EXPECT_THAT(error, HasSubstr("inline.yaml"));
  EXPECT_THAT(error, HasSubstr("objects[1].colour"));
  EXPECT_THAT(ParseError("objects: []\nlight: [0, 0, 1]\n"), HasSubstr("'light'"));
  EXPECT_THAT(ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], material: {texture: {generator: tiles, tile: 3}}}
)"),
              HasSubstr("objects[0].material.texture.tile"));
}

TEST(SceneErrors, KeyOfTheWrongTypeIsNamed) {
  const std::string error = ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], radius_m: 2}
)");
  EXPECT_THAT(error, HasSubstr("objects[0].radius_m"));
  EXPECT_THAT(error, HasSubstr("not used by type 'box'"));
}

TEST(SceneErrors, WrongSizeLengthNamesTheKey) {
  const std::string error = ParseError(R"(
objects:
  - {id: 1, name: a, type: plane, size_m: [1, 1]}
  - {id: 2, name: b, type: box, size_m: [1, 1]}
)");
  EXPECT_THAT(error,
              HasSubstr("inline.yaml: key 'objects[1].size_m': expected a list of 3 numbers"));
}

TEST(SceneErrors, MissingMeshFileNamesFileAndKey) {
  const TempDir dir;
  const std::string scene_path = dir.File("room.yaml");
  io::WriteFileAtomic(scene_path, R"(
objects:
  - {id: 4, name: statue, type: mesh, file: meshes/statue.obj}
)");
  const std::string error = ErrorOf([&] { LoadScene(scene_path); });
  EXPECT_THAT(error, HasSubstr(scene_path));
  EXPECT_THAT(error, HasSubstr("objects[0].file"));
  EXPECT_THAT(error, HasSubstr("meshes/statue.obj"));
}

TEST(SceneErrors, MissingTextureFileNamesFileAndKey) {
  const std::string error = ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], material: {texture: {file: missing.png}}}
)");
  EXPECT_THAT(error, HasSubstr("inline.yaml"));
  EXPECT_THAT(error, HasSubstr("objects[0].material.texture.file"));
  EXPECT_THAT(error, HasSubstr("missing.png"));
}

TEST(SceneErrors, NanValueNamesFileAndKey) {
  const std::string error = ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], pose: {xyz: [0, .nan, 0]}}
)");
  EXPECT_THAT(error, HasSubstr("inline.yaml"));
  EXPECT_THAT(error, HasSubstr("objects[0].pose.xyz[1]"));
  EXPECT_THAT(error, HasSubstr("finite"));
}

TEST(SceneErrors, DuplicateIdOrNameAndIdZeroAreNamed) {
  const std::string duplicate_id = ParseError(R"(
objects:
  - {id: 3, name: a, type: box, size_m: [1, 1, 1]}
  - {id: 3, name: b, type: box, size_m: [1, 1, 1]}
)");
  EXPECT_THAT(duplicate_id, HasSubstr("inline.yaml"));
  EXPECT_THAT(duplicate_id, HasSubstr("objects[1].id"));
  EXPECT_THAT(duplicate_id, HasSubstr("duplicate id 3"));
  const std::string duplicate_name = ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1]}
  - {id: 2, name: a, type: box, size_m: [1, 1, 1]}
)");
  EXPECT_THAT(duplicate_name, HasSubstr("objects[1].name"));
  const std::string id_zero = ParseError(R"(
objects:
  - {id: 0, name: a, type: box, size_m: [1, 1, 1]}
)");
  EXPECT_THAT(id_zero, HasSubstr("inline.yaml: key 'objects[0].id'"));
}

TEST(SceneErrors, UnknownTypeAndBadPathsAreNamed) {
  EXPECT_THAT(ParseError("objects:\n  - {id: 1, name: a, type: pyramid}\n"),
              HasSubstr("objects[0].type"));
  EXPECT_THAT(ParseError(R"(
objects:
  - id: 1
    name: walker
    type: humanoid
    dynamic: true
    path: [{t_s: 0, pose: {xyz: [0, 0, 0]}}, {t_s: 0, pose: {xyz: [1, 0, 0]}}]
)"),
              HasSubstr("objects[0].path[1].t_s"));
  EXPECT_THAT(ParseError(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], path: [{t_s: 0}, {t_s: 1}]}
)"),
              HasSubstr("objects[0].path"));
}

}  // namespace
}  // namespace rgbdlab::scenes
