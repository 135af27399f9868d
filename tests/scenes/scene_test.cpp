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

namespace rgbdlab::scenes {
namespace {

using ::testing::HasSubstr;

constexpr double kAreaTolM2 = 1e-5;
constexpr double kVolumeTolM3 = 1e-5;
constexpr double kPoseTolM = 1e-9;
constexpr double kAngleTolRad = 1e-9;

const char* const kShippedScenes[] = {
    "scenes/corridor.yaml",
    "scenes/lab_desk.yaml",
    "scenes/lab_large.yaml",
    "scenes/office_people.yaml",
};

// each shipped scene, loaded once for all tests
const Scene& Shipped(const std::string& path) {
  static std::map<std::string, Scene> scenes;
  auto it = scenes.find(path);
  if (it == scenes.end()) it = scenes.emplace(path, LoadScene(path)).first;
  return it->second;
}

// world-frame bounds of one object's mesh
Eigen::AlignedBox3d WorldBounds(const SceneObject& object) {
  return Bounds(TransformMesh(object.mesh, object.T_world_object));
}

// a scratch folder under the system temp dir, removed at the end of the test
class TempDir {
 public:
  TempDir() {
    path_ =
        std::filesystem::temp_directory_path() /
        ("rgbdlab_scene_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// the message of the exception that `f` throws, or "" if it does not throw
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string ParseError(const std::string& yaml) {
  return ErrorOf([&] { ParseScene(yaml, "inline.yaml"); });
}

constexpr const char* kTwoBoxes = R"(
name: two_boxes
objects:
  - {id: 1, name: floor, type: box, size_m: [4, 4, 0.1], pose: {xyz: [0, 0, -0.05]}}
  - id: 2
    name: crate
    type: box
    size_m: [1, 2, 3]
    pose: {xyz: [1, 0, 1.5], rpy_deg: [0, 0, 90]}
    material: {color: [0.2, 0.4, 0.6], texture: {generator: checkerboard, size_px: 32, cells: 4}}
)";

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

TEST(Primitives, BoxHasTheRightAreaVolumeAndOutwardNormals) {
  const Eigen::Vector3d size(1.0, 2.0, 3.0);
  const TriangleMesh box = MakeBox(size);
  EXPECT_EQ(box.triangles.size(), 12u);
  EXPECT_EQ(box.uvs.size(), box.vertices.size());
  EXPECT_NEAR(SurfaceArea(box), 2 * (1 * 2 + 2 * 3 + 1 * 3), kAreaTolM2);
  EXPECT_NEAR(EnclosedVolume(box), 6.0, kVolumeTolM3);
  for (size_t i = 0; i < box.triangles.size(); ++i) {
    // the box is centred on the origin, so outward normals point away from it
    const Eigen::Vector3i& t = box.triangles[i];
    const Eigen::Vector3d centroid =
        (box.vertices[t[0]] + box.vertices[t[1]] + box.vertices[t[2]]).cast<double>() / 3.0;
    EXPECT_GT(TriangleNormal(box, i).dot(centroid), 0.0) << "triangle " << i;
  }
  const Eigen::AlignedBox3d bounds = Bounds(box);
  EXPECT_TRUE(bounds.min().isApprox(-0.5 * size));
  EXPECT_TRUE(bounds.max().isApprox(0.5 * size));
}

TEST(Primitives, BoxUvsTileAtTheTextureScale) {
  // a 3 m tall face with 0.5 m per repeat spans v in [0, 6]
  const TriangleMesh box = MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0), UvMapping{.scale_m = 0.5});
  float max_v = 0.0f;
  for (const Eigen::Vector2f& uv : box.uvs) max_v = std::max(max_v, uv.y());
  EXPECT_FLOAT_EQ(max_v, 6.0f);
  const TriangleMesh fitted = MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0), UvMapping{.fit = true});
  for (const Eigen::Vector2f& uv : fitted.uvs) {
    EXPECT_GE(uv.minCoeff(), 0.0f);
    EXPECT_LE(uv.maxCoeff(), 1.0f);
  }
}

TEST(Primitives, ClosedShapesHaveOutwardNormalsAndNearAnalyticVolume) {
  const double r = 0.5, h = 2.0;
  const TriangleMesh cylinder = MakeCylinder(r, h, 64);
  const double polygon_area = 0.5 * 64 * r * r * std::sin(2 * std::numbers::pi / 64);
  EXPECT_NEAR(EnclosedVolume(cylinder), polygon_area * h, 1e-5);
  const TriangleMesh sphere = MakeSphere(r, 48);
  EXPECT_NEAR(EnclosedVolume(sphere), 4.0 / 3.0 * std::numbers::pi * r * r * r, 0.01);
  for (const TriangleMesh* mesh : {&cylinder, &sphere}) {
    for (size_t i = 0; i < mesh->triangles.size(); ++i) {
      const Eigen::Vector3i& t = mesh->triangles[i];
      const Eigen::Vector3d c =
          (mesh->vertices[t[0]] + mesh->vertices[t[1]] + mesh->vertices[t[2]]).cast<double>() / 3.0;
      ASSERT_GT(TriangleNormal(*mesh, i).dot(c), 0.0) << "triangle " << i;
    }
  }
  const TriangleMesh plane = MakePlane(Eigen::Vector2d(2.0, 3.0));
  EXPECT_NEAR(SurfaceArea(plane), 6.0, kAreaTolM2);
  EXPECT_GT(TriangleNormal(plane, 0).z(), 0.99);
}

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

TEST(Textures, AreDeterministicAndDependOnTheSeed) {
  for (const std::string& generator : TextureGeneratorNames()) {
    SCOPED_TRACE(generator);
    TextureSpec spec;
    spec.generator = generator;
    spec.size_px = 64;
    spec.seed = 5;
    const RgbImage a = GenerateTexture(spec);
    const RgbImage b = GenerateTexture(spec);
    EXPECT_EQ(a.width, 64);
    EXPECT_EQ(a.rgb.size(), 64u * 64u * 3u);
    EXPECT_EQ(a.rgb, b.rgb);
    // not a flat colour
    EXPECT_NE(*std::min_element(a.rgb.begin(), a.rgb.end()),
              *std::max_element(a.rgb.begin(), a.rgb.end()));
  }
  TextureSpec poster;
  poster.generator = "poster";
  poster.size_px = 64;
  poster.seed = 1;
  const RgbImage p1 = GenerateTexture(poster);
  poster.seed = 2;
  EXPECT_NE(GenerateTexture(poster).rgb, p1.rgb);
  poster.generator = "marble";
  EXPECT_THROW(GenerateTexture(poster), std::invalid_argument);
}

TEST(Textures, LoadsAnImageFileAsRgb) {
  const TempDir dir;
  // a 16 x 16 red and blue checkerboard, written as PPM by the test
  TextureSpec spec;
  spec.generator = "checkerboard";
  spec.size_px = 16;
  spec.cells = 2;
  spec.color_a = Eigen::Vector3d(1.0, 0.0, 0.0);
  spec.color_b = Eigen::Vector3d(0.0, 0.0, 1.0);
  const RgbImage generated = GenerateTexture(spec);
  const std::string ppm = dir.File("checker.ppm");
  {
    std::ofstream out(ppm, std::ios::binary);
    out << "P6\n16 16\n255\n";
    out.write(reinterpret_cast<const char*>(generated.rgb.data()),
              static_cast<std::streamsize>(generated.rgb.size()));
  }
  const RgbImage loaded = LoadTextureImage(ppm);
  EXPECT_EQ(loaded.width, 16);
  EXPECT_EQ(loaded.rgb, generated.rgb);
  EXPECT_THAT(ErrorOf([&] { LoadTextureImage(dir.File("none.png")); }), HasSubstr("none.png"));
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

TEST(TextureSpec, DefaultsAreValidOnceAGeneratorIsNamed) {
  TextureSpec spec;
  EXPECT_TRUE(spec.Validate().has_value());  // neither generator nor file
  spec.generator = "tiles";
  EXPECT_FALSE(spec.Validate().has_value());
}

TEST(TextureSpec, RejectsInvalid) {
  const auto invalid = [](auto change) {
    TextureSpec spec;
    spec.generator = "noise";
    change(&spec);
    return spec.Validate().has_value();
  };
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->file = "a.png"; }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->generator = "marble"; }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->size_px = 8; }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->cells = 0; }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->seed = -2; }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->color_a = Eigen::Vector3d(2, 0, 0); }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->color_b = Eigen::Vector3d(-1, 0, 0); }));
  EXPECT_TRUE(invalid([](TextureSpec* s) { s->contrast = 1.5; }));
}

TEST(TextureSpec, YamlRoundTrip) {
  TextureSpec spec;
  spec.generator = "brick";
  spec.seed = 9;
  spec.cells = 12;
  spec.color_a = Eigen::Vector3d(0.5, 0.25, 0.125);
  spec.contrast = 0.75;
  TextureSpec back;
  ReadConfig(ParseYaml(SaveYaml(spec), "saved.yaml"), "saved.yaml", &back);
  EXPECT_EQ(back.generator, "brick");
  EXPECT_EQ(back.seed, 9);
  EXPECT_EQ(back.cells, 12);
  EXPECT_EQ(back.color_a, spec.color_a);
  EXPECT_EQ(back.color_b, spec.color_b);
  EXPECT_EQ(back.contrast, 0.75);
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

// ---- errors name the file and the key ----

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

// ---- motion ----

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

// ---- static surface ----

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

// ---- PLY and OBJ ----

TEST(Ply, MeshRoundTripsThroughBinaryFile) {
  const TempDir dir;
  const TriangleMesh box = TransformMesh(MakeBox(Eigen::Vector3d(1, 2, 3)),
                                         Eigen::Isometry3d(Eigen::Translation3d(0.5, -1, 2)));
  io::WritePlyMesh(dir.File("box.ply"), box.vertices, box.triangles);
  const io::PlyMesh back = io::ReadPly(dir.File("box.ply"));
  EXPECT_EQ(back.vertices, box.vertices);
  EXPECT_EQ(back.triangles, box.triangles);
  EXPECT_TRUE(back.colors.empty());
  // through the scene mesh loader too
  EXPECT_NEAR(EnclosedVolume(LoadMeshFile(dir.File("box.ply"))), 6.0, kVolumeTolM3);
}

TEST(Ply, PointsWithColoursRoundTrip) {
  const TempDir dir;
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1.5, -2.25, 3}, {1e-3, 4, -5}};
  const std::vector<io::PlyColor> colors = {{255, 0, 0}, {0, 255, 0}, {1, 2, 3}};
  io::WritePlyPoints(dir.File("cloud.ply"), points, colors);
  const io::PlyMesh back = io::ReadPly(dir.File("cloud.ply"));
  ASSERT_EQ(back.vertices.size(), 3u);
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_TRUE(back.vertices[i].isApprox(points[i].cast<float>()));
    EXPECT_EQ(back.colors[i], colors[i]);
  }
  EXPECT_TRUE(back.triangles.empty());
  EXPECT_THAT(ErrorOf([&] {
                io::WritePlyPoints(dir.File("bad.ply"), points, {{1, 2, 3}});
              }),
              HasSubstr("bad.ply"));
}

TEST(Ply, ReadsAsciiWithExtraPropertiesAndQuads) {
  const TempDir dir;
  io::WriteFileAtomic(dir.File("quad.ply"), R"(ply
format ascii 1.0
comment a unit square as one quad
element vertex 4
property double x
property double y
property double z
property float nx
property uchar red
property uchar green
property uchar blue
element face 1
property list uchar uint vertex_index
element edge 1
property int vertex1
property int vertex2
end_header
0 0 0 0.5 10 20 30
1 0 0 0.5 10 20 30
1 1 0 0.5 10 20 30
0 1 0 0.5 10 20 30
4 0 1 2 3
0 1
)");
  const io::PlyMesh mesh = io::ReadPly(dir.File("quad.ply"));
  ASSERT_EQ(mesh.vertices.size(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(mesh.colors[2], io::PlyColor(10, 20, 30));
}

TEST(Ply, TruncatedOrMalformedFileIsAnErrorNamingTheFile) {
  const TempDir dir;
  const TriangleMesh box = MakeBox(Eigen::Vector3d(1, 1, 1));
  io::WritePlyMesh(dir.File("box.ply"), box.vertices, box.triangles);
  const std::string bytes = io::ReadTextFile(dir.File("box.ply"));
  io::WriteFileAtomic(dir.File("truncated.ply"), bytes.substr(0, bytes.size() - 7));
  const std::string truncated = ErrorOf([&] { io::ReadPly(dir.File("truncated.ply")); });
  EXPECT_THAT(truncated, HasSubstr("truncated.ply"));
  EXPECT_THAT(truncated, HasSubstr("truncated"));
  io::WriteFileAtomic(dir.File("header.ply"), bytes.substr(0, 40));
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("header.ply")); }), HasSubstr("header.ply"));
  io::WriteFileAtomic(dir.File("big.ply"), "ply\nformat binary_big_endian 1.0\nend_header\n");
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("big.ply")); }), HasSubstr("big.ply"));
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("missing.ply")); }), HasSubstr("missing.ply"));
  io::WriteFileAtomic(
      dir.File("index.ply"),
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n3 0 1 2\n");
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("index.ply")); }), HasSubstr("out of range"));
}

TEST(Ply, EveryTruncationOfABinaryFileIsAnError) {
  const TempDir dir;
  io::PlyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  mesh.triangles = {{0, 1, 2}};
  mesh.face_ids = {42};
  io::WritePlyMesh(dir.File("tri.ply"), mesh);
  const std::string bytes = io::ReadTextFile(dir.File("tri.ply"));
  EXPECT_EQ(io::ReadPly(dir.File("tri.ply")).face_ids, std::vector<std::uint16_t>{42});
  for (size_t length = 0; length < bytes.size(); ++length) {
    io::WriteFileAtomic(dir.File("cut.ply"), bytes.substr(0, length));
    EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("cut.ply")); }), HasSubstr("cut.ply"))
        << "length " << length;
  }
}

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
