#include "scenes/textures.hpp"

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
#include "tests/scenes/scene_testing.hpp"

namespace rgbdlab::scenes {
namespace {

using ::testing::HasSubstr;
using namespace scene_testing;  // NOLINT(google-build-using-namespace)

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

}  // namespace
}  // namespace rgbdlab::scenes
