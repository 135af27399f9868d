#include "scenes/scene.hpp"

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

TEST(Scene, EveryShippedSceneLoads) {
  for (const char* path : kShippedScenes) {
    SCOPED_TRACE(path);
    const Scene& scene = Shipped(path);
    EXPECT_FALSE(scene.name.empty());
    EXPECT_GT(scene.objects.size(), 5u);
    std::set<std::uint16_t> ids;
    std::set<std::string> names;
    for (const SceneObject& object : scene.objects) {
      EXPECT_GT(object.id, 0);
      EXPECT_TRUE(ids.insert(object.id).second) << "duplicate id " << object.id;
      EXPECT_TRUE(names.insert(object.name).second) << "duplicate name " << object.name;
      EXPECT_FALSE(object.mesh.triangles.empty()) << object.name;
      EXPECT_TRUE(object.mesh.uvs.empty() || object.mesh.uvs.size() == object.mesh.vertices.size());
      if (object.material.texture) {
        EXPECT_EQ(object.mesh.uvs.size(), object.mesh.vertices.size()) << object.name;
        EXPECT_EQ(object.material.texture->rgb.size(),
                  static_cast<size_t>(object.material.texture->width) *
                      object.material.texture->height * 3);
      }
    }
  }
}

TEST(Scene, ShippedScenesHaveTheirPapersDimensions) {
  // the floors match the rooms of the papers (inner size plus two 15 cm walls)
  const auto floor = [](const char* path) {
    const Scene& scene = Shipped(path);
    for (const SceneObject& object : scene.objects) {
      if (object.name == "floor") return WorldBounds(object);
    }
    ADD_FAILURE() << path << " has no object named 'floor'";
    return Eigen::AlignedBox3d();
  };
  const Eigen::AlignedBox3d corridor = floor("scenes/corridor.yaml");
  EXPECT_NEAR(corridor.min().x(), -0.15, 0.01);
  EXPECT_NEAR(corridor.max().x(), 30.15, 0.01);
  EXPECT_NEAR(corridor.max().y() - corridor.min().y(), 2.2 + 0.3, 0.01);
  EXPECT_NEAR(corridor.max().z(), 0.0, 1e-6);
  const Eigen::AlignedBox3d lab_desk = floor("scenes/lab_desk.yaml");
  EXPECT_NEAR(lab_desk.max().x() - lab_desk.min().x(), 6.1 + 0.3, 0.01);
  EXPECT_NEAR(lab_desk.max().y() - lab_desk.min().y(), 3.3 + 0.3, 0.01);
  const Eigen::AlignedBox3d lab = floor("scenes/lab_large.yaml");
  EXPECT_NEAR(lab.max().x() - lab.min().x(), 10.5 + 0.3, 0.01);
  EXPECT_NEAR(lab.max().y() - lab.min().y(), 6.0 + 0.3, 0.01);
  EXPECT_NEAR(lab.center().x(), 0.0, 1e-6);
  EXPECT_NEAR(lab.center().y(), 0.0, 1e-6);
  // the Kinect desk of experiments I-II is 90 cm high
  for (const SceneObject& object : Shipped("scenes/lab_desk.yaml").objects) {
    if (object.name == "kinect_desk") {
      EXPECT_NEAR(WorldBounds(object).max().z(), 0.9, 1e-6);
    }
  }
  // two or more people walk in the office, each with a path
  int people = 0;
  for (const SceneObject& object : Shipped("scenes/office_people.yaml").objects) {
    if (!object.dynamic) continue;
    ++people;
    EXPECT_GT(PathDurationS(object), 1.0) << object.name;
    EXPECT_NEAR(WorldBounds(object).max().z() - WorldBounds(object).min().z(), 1.75, 0.15);
  }
  EXPECT_GE(people, 2);
}

// names of the static objects whose world bounds reach into `box`
std::vector<std::string> ObjectsIn(const Scene& scene, const Eigen::AlignedBox3d& box) {
  std::vector<std::string> names;
  for (const SceneObject& object : scene.objects) {
    if (!object.dynamic && WorldBounds(object).intersects(box)) names.push_back(object.name);
  }
  return names;
}

Eigen::AlignedBox3d FloorArea(double x0, double x1, double y0, double y1) {
  // from just above the floor to the height a robot or a carried camera needs
  return Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, 0.02), Eigen::Vector3d(x1, y1, 2.0));
}

TEST(Scene, FreeFloorThatTheHeadersPromiseIsFree) {
  using ::testing::IsEmpty;
  const Scene& corridor = Shipped("scenes/corridor.yaml");
  EXPECT_THAT(ObjectsIn(corridor, FloorArea(0.3, 9.7, -0.9, 0.9)), IsEmpty());
  EXPECT_THAT(ObjectsIn(corridor, FloorArea(9.7, 10.3, -0.9, 0.55)), IsEmpty());
  EXPECT_THAT(ObjectsIn(corridor, FloorArea(10.3, 29.7, -0.9, 0.9)), IsEmpty());
  EXPECT_THAT(ObjectsIn(corridor, FloorArea(20.05, 23.95, 0.9, 1.3)), IsEmpty());  // the opening
  EXPECT_THAT(ObjectsIn(corridor, FloorArea(19.5, 24.5, 1.3, 4.0)), IsEmpty());
  const Scene& lab_desk = Shipped("scenes/lab_desk.yaml");
  EXPECT_THAT(ObjectsIn(lab_desk, FloorArea(1.3, 5.3, -0.25, 0.25)), IsEmpty());
  const Scene& lab = Shipped("scenes/lab_large.yaml");
  EXPECT_THAT(ObjectsIn(lab, FloorArea(-4.7, 4.7, -2.4, -1.35)), IsEmpty());
  EXPECT_THAT(ObjectsIn(lab, FloorArea(-4.7, 4.7, 1.35, 2.4)), IsEmpty());
  EXPECT_THAT(ObjectsIn(lab, FloorArea(-4.7, -2.4, -2.4, 2.4)), IsEmpty());
  EXPECT_THAT(ObjectsIn(lab, FloorArea(2.4, 4.7, -2.4, 2.4)), IsEmpty());
  const Scene& office = Shipped("scenes/office_people.yaml");
  EXPECT_THAT(ObjectsIn(office, FloorArea(-3.7, -2.8, -1.0, 1.0)), IsEmpty());
}

TEST(Scene, OfficePeopleWalkInsideTheRoomAboveTheFloor) {
  // the office is x = -4..4, y = -3..3; a walker keeps 0.3 m from the walls
  for (const SceneObject& object : Shipped("scenes/office_people.yaml").objects) {
    if (!object.dynamic) continue;
    SCOPED_TRACE(object.name);
    for (double t_s = 0.0; t_s < PathDurationS(object); t_s += 0.25) {
      const Pose T_world_person = ObjectPoseAt(object, SecondsToNs(t_s));
      const Eigen::Vector3d p = T_world_person.translation();
      EXPECT_LT(std::abs(p.x()), 3.7);
      EXPECT_LT(std::abs(p.y()), 2.7);
      EXPECT_NEAR(p.z(), 0.0, 1e-9);
      // upright: the body's z axis stays the world's
      EXPECT_NEAR((T_world_person.linear() * Eigen::Vector3d::UnitZ()).z(), 1.0, 1e-9);
    }
  }
}

TEST(Scene, ParsesInlineSceneWithPoseAndMaterial) {
  const Scene scene = ParseScene(kTwoBoxes, "inline.yaml");
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_EQ(scene.name, "two_boxes");
  const SceneObject& crate = scene.objects[1];
  EXPECT_EQ(crate.id, 2);
  EXPECT_EQ(crate.name, "crate");
  EXPECT_FALSE(crate.dynamic);
  EXPECT_TRUE(crate.T_world_object.translation().isApprox(Eigen::Vector3d(1, 0, 1.5)));
  // yaw 90 deg maps the object's x axis to world y
  EXPECT_TRUE((crate.T_world_object.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_FLOAT_EQ(crate.material.diffuse_rgb.y(), 0.4f);
  ASSERT_TRUE(crate.material.texture != nullptr);
  EXPECT_EQ(crate.material.texture->width, 32);
  EXPECT_EQ(FindObject(scene, 2), &scene.objects[1]);
  EXPECT_EQ(FindObject(scene, 9), nullptr);
}

TEST(Scene, ReadmeExampleParses) {
  // the example in scenes/README.md, with a mesh file for its statue
  const std::string readme = io::ReadTextFile("scenes/README.md");
  const size_t begin = readme.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const size_t end = readme.find("```", begin + 8);
  const TempDir dir;
  io::WriteFileAtomic(dir.File("meshes/statue.obj"), "v 0 0 0\nv 100 0 0\nv 0 100 0\nf 1 2 3\n");
  const Scene scene =
      ParseScene(readme.substr(begin + 8, end - begin - 8), "README.md", dir.path());
  ASSERT_EQ(scene.objects.size(), 4u);
  EXPECT_NEAR(SurfaceArea(scene.objects[2].mesh), 0.5, kAreaTolM2);
  EXPECT_TRUE(scene.objects[3].dynamic);
  EXPECT_DOUBLE_EQ(PathDurationS(scene.objects[3]), 6.0);
}

TEST(Scene, LoadingIsDeterministic) {
  const Scene a = ParseScene(kTwoBoxes, "inline.yaml");
  const Scene b = ParseScene(kTwoBoxes, "inline.yaml");
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].mesh.vertices, b.objects[i].mesh.vertices);
    EXPECT_EQ(a.objects[i].mesh.uvs, b.objects[i].mesh.uvs);
    if (a.objects[i].material.texture) {
      EXPECT_EQ(a.objects[i].material.texture->rgb, b.objects[i].material.texture->rgb);
    }
  }
}

TEST(Scene, SharesIdenticalTexturesAndSeedsTheRestByObjectId) {
  const Scene scene = ParseScene(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], material: &m {texture: {generator: noise, size_px: 32, seed: 4}}}
  - {id: 2, name: b, type: box, size_m: [1, 1, 1], material: *m}
  - {id: 3, name: c, type: plane, size_m: [1, 1], material: &p {texture: {generator: poster, size_px: 32}}}
  - {id: 4, name: d, type: plane, size_m: [1, 1], material: *p}
)",
                                 "inline.yaml");
  EXPECT_EQ(scene.objects[0].material.texture, scene.objects[1].material.texture);
  ASSERT_TRUE(scene.objects[2].material.texture && scene.objects[3].material.texture);
  EXPECT_NE(scene.objects[2].material.texture->rgb, scene.objects[3].material.texture->rgb);
}

TEST(Scene, MaterialColourTintsAnUncolouredTexture) {
  const Scene scene = ParseScene(R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1],
     material: {color: [1, 0, 0], texture: {generator: noise, size_px: 16}}}
)",
                                 "inline.yaml");
  const RgbImage& texture = *scene.objects[0].material.texture;
  for (size_t i = 0; i < texture.rgb.size(); i += 3) {
    ASSERT_EQ(texture.rgb[i + 1], 0);
    ASSERT_EQ(texture.rgb[i + 2], 0);
  }
}

TEST(Scene, TextureFileLoadsRelativeToTheSceneFile) {
  const TempDir dir;
  const std::string ppm = dir.File("images/stripes.ppm");
  std::string bytes = "P6\n2 1\n255\n";
  bytes += std::string("\xff\x00\x00\x00\x00\xff", 6);
  io::WriteFileAtomic(ppm, bytes);
  io::WriteFileAtomic(dir.File("scene.yaml"), R"(
objects:
  - {id: 1, name: a, type: box, size_m: [1, 1, 1], material: {texture: {file: images/stripes.ppm}}}
)");
  const Scene scene = LoadScene(dir.File("scene.yaml"));
  const RgbImage& texture = *scene.objects[0].material.texture;
  EXPECT_EQ(texture.width, 2);
  EXPECT_EQ(texture.height, 1);
  EXPECT_EQ(texture.rgb, (std::vector<std::uint8_t>{255, 0, 0, 0, 0, 255}));
}

constexpr const char* kWalker = R"(
objects:
  - {id: 1, name: floor, type: box, size_m: [10, 10, 0.1]}
  - id: 7
    name: walker
    type: humanoid
    dynamic: true
    path:
      - {t_s: 1, pose: {xyz: [0, 0, 0], rpy_deg: [0, 0, 0]}}
      - {t_s: 3, pose: {xyz: [2, 0, 0], rpy_deg: [0, 0, 90]}}
      - {t_s: 5, pose: {xyz: [2, 4, 0], rpy_deg: [0, 0, 90]}}
)";

double YawOf(const Pose& T) {
  const Eigen::Vector3d x = T.linear() * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

TEST(ObjectPoseAt, StaticObjectsKeepTheirPose) {
  const Scene scene = ParseScene(kTwoBoxes, "inline.yaml");
  const SceneObject& crate = scene.objects[1];
  EXPECT_TRUE(ObjectPoseAt(crate, 0).isApprox(crate.T_world_object));
  EXPECT_TRUE(ObjectPoseAt(crate, SecondsToNs(123.4)).isApprox(crate.T_world_object));
  EXPECT_EQ(PathDurationS(crate), 0.0);
}

TEST(ObjectPoseAt, InterpolatesPositionLinearlyAndRotationBySlerp) {
  const Scene scene = ParseScene(kWalker, "inline.yaml");
  const SceneObject& walker = *FindObject(scene, 7);
  EXPECT_DOUBLE_EQ(PathDurationS(walker), 4.0);
  EXPECT_TRUE(walker.T_world_object.translation().isZero());
  // at the waypoints
  EXPECT_NEAR(
      (ObjectPoseAt(walker, SecondsToNs(3.0)).translation() - Eigen::Vector3d(2, 0, 0)).norm(),
      0.0,
      kPoseTolM);
  // halfway along the first segment: x = 1, yaw = 45 deg
  const Pose mid = ObjectPoseAt(walker, SecondsToNs(2.0));
  EXPECT_NEAR((mid.translation() - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, kPoseTolM);
  EXPECT_NEAR(YawOf(mid), std::numbers::pi / 4, kAngleTolRad);
  // a quarter along the second: y = 1, yaw stays 90 deg
  const Pose later = ObjectPoseAt(walker, SecondsToNs(3.5));
  EXPECT_NEAR((later.translation() - Eigen::Vector3d(2, 1, 0)).norm(), 0.0, kPoseTolM);
  EXPECT_NEAR(YawOf(later), std::numbers::pi / 2, kAngleTolRad);
}

TEST(ObjectPoseAt, LoopsOverThePathDuration) {
  const Scene scene = ParseScene(kWalker, "inline.yaml");
  const SceneObject& walker = *FindObject(scene, 7);
  for (const double t_s : {0.3, 1.0, 2.0, 3.7, 4.99}) {
    SCOPED_TRACE(t_s);
    const Pose once = ObjectPoseAt(walker, SecondsToNs(t_s));
    const Pose twice = ObjectPoseAt(walker, SecondsToNs(t_s + 4.0));
    const Pose many = ObjectPoseAt(walker, SecondsToNs(t_s + 40.0));
    EXPECT_NEAR((once.translation() - twice.translation()).norm(), 0.0, 1e-6);
    EXPECT_NEAR((once.translation() - many.translation()).norm(), 0.0, 1e-6);
    EXPECT_TRUE(once.linear().isApprox(many.linear(), 1e-6));
  }
  // t = 5 is the end of the period, which is the start again
  EXPECT_NEAR(ObjectPoseAt(walker, SecondsToNs(5.0)).translation().norm(), 0.0, 1e-6);
  // before the first waypoint the path repeats too: t = 0.5 is t = 4.5
  EXPECT_NEAR(
      (ObjectPoseAt(walker, SecondsToNs(0.5)).translation() - Eigen::Vector3d(2, 3, 0)).norm(),
      0.0,
      1e-6);
}

TEST(StaticSurfaceWorld, MergesStaticObjectsInTheWorldFrameAndExcludesDynamicOnes) {
  const Scene scene = ParseScene(kWalker, "inline.yaml");
  std::vector<std::uint16_t> ids;
  const TriangleMesh world = StaticSurfaceWorld(scene, &ids);
  EXPECT_EQ(world.triangles.size(), 12u);  // the floor box only
  ASSERT_EQ(ids.size(), world.triangles.size());
  for (std::uint16_t id : ids) EXPECT_EQ(id, 1);

  const Scene boxes = ParseScene(kTwoBoxes, "inline.yaml");
  const TriangleMesh both = StaticSurfaceWorld(boxes, &ids);
  EXPECT_EQ(both.triangles.size(), 24u);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), 2), 12);
  // the crate (1 x 2 x 3 turned by 90 deg about z at (1, 0, 1.5)) in world coordinates
  Scene crate_only;
  crate_only.objects.push_back(boxes.objects[1]);
  const Eigen::AlignedBox3d crate = Bounds(StaticSurfaceWorld(crate_only));
  EXPECT_TRUE(crate.min().isApprox(Eigen::Vector3d(0.0, -0.5, 0.0), 1e-6));
  EXPECT_TRUE(crate.max().isApprox(Eigen::Vector3d(2.0, 0.5, 3.0), 1e-6));
}

TEST(StaticSurfaceWorld, WritesSceneplyWithObjectIds) {
  const TempDir dir;
  const Scene scene = ParseScene(kTwoBoxes, "inline.yaml");
  WriteStaticSurfacePly(scene, dir.File("scene.ply"));
  const io::PlyMesh ply = io::ReadPly(dir.File("scene.ply"));
  EXPECT_EQ(ply.triangles.size(), 24u);
  ASSERT_EQ(ply.face_ids.size(), 24u);
  EXPECT_EQ(ply.face_ids.back(), 2);
  ASSERT_EQ(ply.colors.size(), ply.vertices.size());
  EXPECT_EQ(ply.colors.back(), io::PlyColor(51, 102, 153));
}

}  // namespace
}  // namespace rgbdlab::scenes
