// The headless renderer against the pinhole it is given (where a point or a triangle must land),
// its shading formula and clip plane, the viridis end colours, and `rgbdlab render` end to end.

#include "evaluation/render/map_picture.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/ply_io.hpp"
#include "tests/testing/command.hpp"

namespace rgbdlab::render {
namespace {

namespace fs = std::filesystem;
using Rgb = std::array<std::uint8_t, 3>;

Rgb PixelAt(const RgbImage& image, const Eigen::Vector2f& px) {
  const int col = static_cast<int>(std::floor(px.x()));
  const int row = static_cast<int>(std::floor(px.y()));
  const size_t i = 3 * (static_cast<size_t>(row) * image.width + col);
  return {image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]};
}

View LookingDown() {
  View v;
  v.eye = {0, 0, 5};
  v.target = {0, 0, 0};
  v.width_px = 160;
  v.height_px = 120;
  return v;
}

// a square of side 2 m at height z, as two triangles
void AddSquare(Drawing* d, float z, Rgb colour) {
  const Eigen::Vector3f a(-1, -1, z), b(1, -1, z), c(1, 1, z), e(-1, 1, z);
  d->triangle_vertices.insert(d->triangle_vertices.end(), {a, b, c, a, c, e});
  d->triangle_colors.insert(d->triangle_colors.end(), {colour, colour});
}

TEST(View, ProjectsTheTargetToTheImageCentreAndKeepsXRightOfIt) {
  const View v = LookingDown();
  const Eigen::Vector2f centre = v.Project({0, 0, 0});
  EXPECT_NEAR(centre.x(), 80.0f, 1e-3f);
  EXPECT_NEAR(centre.y(), 60.0f, 1e-3f);
  // looking down with the world's y up in the image (the up vector falls back to +y)
  const Eigen::Vector2f right = v.Project({1, 0, 0});
  const Eigen::Vector2f up = v.Project({0, 1, 0});
  EXPECT_GT(right.x(), centre.x());
  EXPECT_LT(up.y(), centre.y());
  // the pinhole: 1 m at 5 m with a 50 degree vertical field of 120 px
  const float f_px = 60.0f / std::tan(25.0f * static_cast<float>(M_PI) / 180.0f);
  EXPECT_NEAR(right.x() - centre.x(), f_px / 5.0f, 1e-3f);
}

TEST(HeadlessGl, DrawsATriangleFacingTheLightInItsOwnColourAndLeavesTheRestBackground) {
  const View v = LookingDown();
  Drawing d;
  d.light_dir = {0, 0, -1};  // straight onto the square: Lambert 1, so the colour itself
  AddSquare(&d, 0.0f, {200, 100, 50});
  HeadlessGl gl(v.width_px, v.height_px);
  const RgbImage image = gl.Render(d, v);
  ASSERT_EQ(image.width, 160);
  ASSERT_EQ(image.height, 120);
  EXPECT_EQ(PixelAt(image, v.Project({0.5f, 0.5f, 0})), (Rgb{200, 100, 50}));
  EXPECT_EQ(PixelAt(image, v.Project({1.5f, 0.0f, 0})), d.background);
}

TEST(HeadlessGl, ShadesByLambertWithAmbient) {
  const View v = LookingDown();
  Drawing d;
  d.light_dir = {1, 0, -1};  // 45 degrees off the normal
  d.ambient = 0.2f;
  AddSquare(&d, 0.0f, {200, 200, 200});
  HeadlessGl gl(v.width_px, v.height_px);
  const RgbImage image = gl.Render(d, v);
  const int expected = static_cast<int>(std::lround(200.0 * (0.2 + 0.8 * std::sqrt(0.5))));
  EXPECT_EQ(PixelAt(image, v.Project({0, 0, 0}))[0], expected);
}

TEST(HeadlessGl, KeepsTheNearerSurfaceAndDropsWhatIsAboveTheClipHeight) {
  const View v = LookingDown();
  Drawing d;
  d.light_dir = {0, 0, -1};
  AddSquare(&d, 0.0f, {0, 0, 255});
  AddSquare(&d, 1.0f, {255, 0, 0});  // nearer the camera: hides the blue one
  HeadlessGl gl(v.width_px, v.height_px);
  EXPECT_EQ(PixelAt(gl.Render(d, v), v.Project({0, 0, 1})), (Rgb{255, 0, 0}));
  d.keep_half_spaces = {{0, 0, -1, 0.5f}};  // below 0.5 m: the red square is cut away
  EXPECT_EQ(PixelAt(gl.Render(d, v), v.Project({0, 0, 0})), (Rgb{0, 0, 255}));
}

TEST(HeadlessGl, DrawsEachPointWhereThePinholeProjectsIt) {
  const View v = LookingDown();
  Drawing d;
  d.point_size_px = 3.0f;
  const std::vector<Eigen::Vector3f> points = {{0.3f, -0.7f, 0.2f}, {-1.1f, 0.4f, 0.0f}};
  d.points = points;
  d.point_colors = {Rgb{10, 20, 30}, Rgb{40, 50, 60}};
  HeadlessGl gl(v.width_px, v.height_px);
  const RgbImage image = gl.Render(d, v);
  EXPECT_EQ(PixelAt(image, v.Project(points[0])), d.point_colors[0]);
  EXPECT_EQ(PixelAt(image, v.Project(points[1])), d.point_colors[1]);
}

TEST(HeadlessGl, RefusesAViewOfAnotherSizeAndColoursThatDoNotMatch) {
  HeadlessGl gl(64, 64);
  Drawing d;
  View v = LookingDown();
  EXPECT_THROW(gl.Render(d, v), std::invalid_argument);
  v.width_px = v.height_px = 64;
  d.points = {{0, 0, 0}};
  EXPECT_THROW(gl.Render(d, v), std::invalid_argument);
}

TEST(ErrorColor, RunsFromViridisDarkPurpleToYellowAndClips) {
  // matplotlib's viridis: (0.267, 0.005, 0.329) at 0 and (0.993, 0.906, 0.144) at 1
  const Rgb low = ErrorColor(0.0, 0.1);
  const Rgb high = ErrorColor(0.1, 0.1);
  const Rgb expected_low{68, 1, 84}, expected_high{253, 231, 37};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(low[c], expected_low[c], 2);
    EXPECT_NEAR(high[c], expected_high[c], 2);
  }
  EXPECT_EQ(ErrorColor(0.5, 0.1), high);
  EXPECT_EQ(ErrorColor(std::nan(""), 0.1), high);
  EXPECT_EQ(ErrorColor(-1.0, 0.1), low);
}

// a 4 x 3 x 2.5 m room (floor, four walls, ceiling) and a map of points on its floor
io::PlyMesh Room() {
  io::PlyMesh m;
  const float X = 2, Y = 1.5f, Z = 2.5f;
  const auto quad =
      [&](Eigen::Vector3f a, Eigen::Vector3f b, Eigen::Vector3f c, Eigen::Vector3f d) {
        const int i = static_cast<int>(m.vertices.size());
        m.vertices.insert(m.vertices.end(), {a, b, c, d});
        m.triangles.emplace_back(i, i + 1, i + 2);
        m.triangles.emplace_back(i, i + 2, i + 3);
      };
  quad({-X, -Y, 0}, {X, -Y, 0}, {X, Y, 0}, {-X, Y, 0});
  quad({-X, -Y, Z}, {X, -Y, Z}, {X, Y, Z}, {-X, Y, Z});
  quad({-X, -Y, 0}, {X, -Y, 0}, {X, -Y, Z}, {-X, -Y, Z});
  quad({-X, Y, 0}, {X, Y, 0}, {X, Y, Z}, {-X, Y, Z});
  quad({-X, -Y, 0}, {-X, Y, 0}, {-X, Y, Z}, {-X, -Y, Z});
  quad({X, -Y, 0}, {X, Y, 0}, {X, Y, Z}, {X, -Y, Z});
  return m;
}

io::PlyMesh FloorMap(float distance_m) {
  io::PlyMesh m;
  for (float x = -1.9f; x < 1.9f; x += 0.02f) {
    for (float y = -1.4f; y < 1.4f; y += 0.02f) {
      m.vertices.emplace_back(x, y, 0.0f);
      m.distances.push_back(distance_m);
    }
  }
  return m;
}

bool HasColour(const RgbImage& image, int col0, int col1, Rgb colour, int tolerance) {
  for (int r = 0; r < image.height; ++r) {
    for (int c = col0; c < col1; ++c) {
      const size_t i = 3 * (static_cast<size_t>(r) * image.width + c);
      bool same = true;
      for (int k = 0; k < 3; ++k)
        same = same && std::abs(image.rgb[i + k] - colour[k]) <= tolerance;
      if (same) return true;
    }
  }
  return false;
}

TEST(MapBesideScene, DrawsTheMapInItsErrorColourBesideTheGreyScene) {
  MapPictureConfig config;
  config.panel_width_px = 320;
  config.panel_height_px = 240;
  const RgbImage good = MapBesideScene(FloorMap(0.0f), Room(), config);
  ASSERT_EQ(good.width, 640);
  ASSERT_GT(good.height, 240);
  // the map panel shows the floor points in viridis(0), and no worse colour
  EXPECT_TRUE(HasColour(good, 0, 320, ErrorColor(0.0, 0.1), 0));
  EXPECT_FALSE(HasColour(good, 0, 320, ErrorColor(0.1, 0.1), 0));
  const RgbImage bad = MapBesideScene(FloorMap(0.2f), Room(), config);
  EXPECT_TRUE(HasColour(bad, 0, 320, ErrorColor(0.1, 0.1), 0));
  // the scene panel: grey, no map colours
  EXPECT_FALSE(HasColour(good, 320, 640, ErrorColor(0.0, 0.1), 0));
  // the same inputs, the same bytes
  EXPECT_EQ(MapBesideScene(FloorMap(0.0f), Room(), config).rgb, good.rgb);
}

TEST(MapBesideScene, RefusesAMapWithoutDistancesAndASceneWithoutFaces) {
  io::PlyMesh map = FloorMap(0.0f);
  map.distances.clear();
  EXPECT_THROW(MapBesideScene(map, Room()), std::invalid_argument);
  EXPECT_THROW(MapBesideScene(FloorMap(0.0f), io::PlyMesh{}), std::invalid_argument);
}

TEST(RenderCommand, WritesThePngAndRefusesWhatIsNotAPictureOutput) {
  const fs::path dir = fs::temp_directory_path() / ("render_command_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // a map_error.ply as evaluate writes it: x y z distance floats
  const fs::path map = dir / "map_error.ply";
  {
    const io::PlyMesh floor = FloorMap(0.03f);
    std::ofstream out(map, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\nelement vertex " << floor.vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty float distance\n"
           "end_header\n";
    for (size_t i = 0; i < floor.vertices.size(); ++i) {
      out.write(reinterpret_cast<const char*>(floor.vertices[i].data()), 12);
      out.write(reinterpret_cast<const char*>(&floor.distances[i]), 4);
    }
  }
  const fs::path scene = dir / "scene.ply";
  io::WritePlyMesh(scene.string(), Room());
  const fs::path png = dir / "picture.png";
  const auto ok = test::RunRgbdlab("render " + map.string() + " " + scene.string() + " -o " +
                                   png.string() + " --width 200 --height 150");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const RgbImage picture = io::ReadRgbPng(png.string());
  EXPECT_EQ(picture.width, 400);
  EXPECT_TRUE(HasColour(picture, 0, 200, ErrorColor(0.03, 0.1), 0));
  // the scene as the map: no distances; a text file as -o; a folder as -o
  EXPECT_NE(test::RunRgbdlab("render " + scene.string() + " " + scene.string() + " -o " +
                             (dir / "x.png").string())
                .exit_code,
            0);
  std::ofstream(dir / "notes.png") << "my notes";
  const auto refused = test::RunRgbdlab("render " + map.string() + " " + scene.string() + " -o " +
                                        (dir / "notes.png").string());
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("not a PNG"), std::string::npos) << refused.output;
  EXPECT_EQ(io::ReadTextFile((dir / "notes.png").string()), "my notes");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rgbdlab::render
