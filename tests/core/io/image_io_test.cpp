#include "core/io/image_io.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;

// written by rgbdlab's encoder (libpng), read back by OpenCV's decoder
fs::path Write(const std::string& name, const std::vector<unsigned char>& bytes) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_image_io_test";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  WriteFileAtomic(path.string(), std::string(bytes.begin(), bytes.end()));
  return path;
}

TEST(ImagePng, RgbDepthAndLabelsRoundTripExactlyThroughOpenCv) {
  const int w = 37, h = 11;  // odd sizes: no row padding assumed
  RgbImage rgb{w, h, std::vector<std::uint8_t>(3 * w * h)};
  for (size_t i = 0; i < rgb.rgb.size(); ++i) rgb.rgb[i] = static_cast<std::uint8_t>(i * 37 % 251);
  DepthImage depth{w, h, std::vector<float>(w * h)};
  LabelImage labels{w, h, std::vector<std::uint16_t>(w * h)};
  for (int i = 0; i < w * h; ++i) {
    depth.depth_m[i] = i % 7 == 0 ? 0.0f : 0.5f + 0.0002f * static_cast<float>(i * 13 % 40000);
    labels.ids[i] = static_cast<std::uint16_t>(i * 977 % 65536);  // high bytes too
  }
  const RgbImage rgb_back = ReadRgbPng(Write("rgb.png", EncodeRgbPng(rgb)).string());
  EXPECT_EQ(rgb_back.width, w);
  EXPECT_EQ(rgb_back.rgb, rgb.rgb);
  const DepthImage depth_back = ReadDepthPng(Write("depth.png", EncodeDepthPng(depth)).string());
  ASSERT_EQ(depth_back.depth_m.size(), depth.depth_m.size());
  for (int i = 0; i < w * h; ++i) {
    EXPECT_NEAR(depth_back.depth_m[i], depth.depth_m[i], 0.5 / kTumDepthScale) << i;
  }
  EXPECT_EQ(ReadLabelPng(Write("labels.png", EncodeLabelPng(labels)).string()).ids, labels.ids);
  // the same pixels give the same bytes
  EXPECT_EQ(EncodeRgbPng(rgb), EncodeRgbPng(rgb));
}

TEST(ImagePng, QuantizeDepthIsExactlyWhatADepthPngGivesBack) {
  const int w = 29, h = 7;
  DepthImage depth{w, h, std::vector<float>(w * h)};
  for (int i = 0; i < w * h; ++i) depth.depth_m[i] = 0.3f + 0.000611f * static_cast<float>(i * 17);
  depth.depth_m[1] = -0.5f;  // none of these fits a PNG: 0
  depth.depth_m[2] = std::nanf("");
  depth.depth_m[3] = 13.2f;                 // beyond 65535 / 5000 m
  depth.depth_m[4] = 0.5f * 0.5f / 5000.f;  // rounds to the 0 of no measurement
  const DepthImage quantized = QuantizeDepth(depth);
  const DepthImage back = ReadDepthPng(Write("quantized.png", EncodeDepthPng(depth)).string());
  EXPECT_EQ(quantized.depth_m, back.depth_m);
  EXPECT_NE(quantized.depth_m[5], depth.depth_m[5]);
  EXPECT_EQ(quantized.depth_m[2], 0.0f);
  EXPECT_EQ(quantized.depth_m[3], 0.0f);
  // a depth already on the grid stays
  EXPECT_EQ(QuantizeDepth(quantized).depth_m, quantized.depth_m);
}

TEST(ImagePng, AnImageWhosePixelsDoNotMatchItsSizeIsAnError) {
  const RgbImage short_rgb{4, 3, std::vector<std::uint8_t>(35)};
  EXPECT_THROW(EncodeRgbPng(short_rgb), std::invalid_argument);
  const LabelImage empty{0, 0, {}};
  EXPECT_THROW(EncodeLabelPng(empty), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::io
