#include "core/io/image_io.hpp"

#include <bit>
#include <cmath>
#include <csetjmp>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <png.h>
#include <zlib.h>

namespace rgbdlab::io {
namespace {

// libpng with one row filter and zlib strategy per kind of image, at zlib's fastest level:
// libpng's default tries all five filters on every row, which was most of a simulated frame's
// time. PNG stays lossless and the bytes deterministic whatever the choice.
struct PngFormat {
  int channels;   // 1 (grey) or 3 (RGB)
  int bit_depth;  // 8 or 16 (host-endian samples)
  int filter;     // PNG_FILTER_*
  int strategy;   // Z_* strategy of zlib
};
// camera images (noise everywhere): the row above predicts best, and run-length matching is
// as small as a full search at a third of the time
constexpr PngFormat kRgbFormat{3, 8, PNG_FILTER_UP, Z_RLE};
// depth and labels (flat regions, steps between them): the left neighbour predicts best
constexpr PngFormat kGrey16Format{1, 16, PNG_FILTER_SUB, Z_DEFAULT_STRATEGY};

void AppendBytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}

std::vector<unsigned char> EncodePng(
    const void* pixels, size_t samples, int width, int height, PngFormat format) {
  if (width <= 0 || height <= 0 ||
      samples != static_cast<size_t>(width) * static_cast<size_t>(height) * format.channels) {
    throw std::invalid_argument("PNG encoding: " + std::to_string(samples) + " samples for a " +
                                std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(format.channels) + " image");
  }
  const size_t row_bytes = static_cast<size_t>(width) * format.channels * (format.bit_depth / 8);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int v = 0; v < height; ++v) {
    rows[static_cast<size_t>(v)] =
        const_cast<png_bytep>(static_cast<const unsigned char*>(pixels) + v * row_bytes);
  }
  std::vector<unsigned char> bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png == nullptr ? nullptr : png_create_info_struct(png);
  // libpng reports errors by longjmp; nothing with a destructor is made after this point
  if (png == nullptr || info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG encoding failed");
  }
  png_set_write_fn(png, &bytes, AppendBytes, nullptr);
  png_set_IHDR(png,
               info,
               static_cast<png_uint_32>(width),
               static_cast<png_uint_32>(height),
               format.bit_depth,
               format.channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, format.filter);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, format.strategy);
  png_write_info(png, info);
  if (format.bit_depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

// a depth PNG's value for depth_m: on the 1/depth_scale grid, 0 where a PNG cannot hold it (no
// measurement, negative, NaN or beyond 65535)
std::uint16_t DepthPngValue(float depth_m, double depth_scale) {
  const double value = std::round(static_cast<double>(depth_m) * depth_scale);
  return value > 0.0 && value <= 65535.0 ? static_cast<std::uint16_t>(value) : 0;
}

// the depth that a depth PNG's value stands for
float DepthFromPngValue(std::uint16_t value, double inv_scale) {
  return static_cast<float>(value * inv_scale);
}

cv::Mat Read(const std::string& path, int flags) {
  cv::Mat mat;
  try {
    mat = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot decode image: " + e.what());
  }
  if (mat.empty()) throw std::runtime_error(path + ": missing, truncated or not an image");
  return mat;
}

}  // namespace

std::vector<unsigned char> EncodeRgbPng(const RgbImage& image) {
  return EncodePng(image.rgb.data(), image.rgb.size(), image.width, image.height, kRgbFormat);
}

std::vector<unsigned char> EncodeDepthPng(const DepthImage& image, double depth_scale) {
  std::vector<std::uint16_t> raw(image.depth_m.size());
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = DepthPngValue(image.depth_m[i], depth_scale);
  return EncodePng(raw.data(), raw.size(), image.width, image.height, kGrey16Format);
}

DepthImage QuantizeDepth(DepthImage image, double depth_scale) {
  const double inv_scale = 1.0 / depth_scale;
  for (float& d : image.depth_m) d = DepthFromPngValue(DepthPngValue(d, depth_scale), inv_scale);
  return image;
}

std::vector<unsigned char> EncodeLabelPng(const LabelImage& image) {
  return EncodePng(image.ids.data(), image.ids.size(), image.width, image.height, kGrey16Format);
}

RgbImage ReadRgbPng(const std::string& path) {
  const cv::Mat bgr = Read(path, cv::IMREAD_COLOR);
  RgbImage image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  image.rgb.resize(static_cast<size_t>(bgr.cols) * bgr.rows * 3);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, image.rgb.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return image;
}

DepthImage ReadDepthPng(const std::string& path, double depth_scale) {
  const cv::Mat raw = Read(path, cv::IMREAD_ANYDEPTH);
  if (raw.type() != CV_16UC1) {
    throw std::runtime_error(path + ": expected a 16-bit single-channel depth PNG");
  }
  DepthImage image;
  image.width = raw.cols;
  image.height = raw.rows;
  image.depth_m.resize(static_cast<size_t>(raw.cols) * raw.rows);
  const double inv_scale = 1.0 / depth_scale;
  for (int v = 0; v < raw.rows; ++v) {
    const auto* row = raw.ptr<std::uint16_t>(v);
    for (int u = 0; u < raw.cols; ++u) {
      image.depth_m[static_cast<size_t>(v) * raw.cols + u] = DepthFromPngValue(row[u], inv_scale);
    }
  }
  return image;
}

LabelImage ReadLabelPng(const std::string& path) {
  const cv::Mat raw = Read(path, cv::IMREAD_ANYDEPTH);
  if (raw.type() != CV_16UC1) throw std::runtime_error(path + ": expected a 16-bit label PNG");
  LabelImage image;
  image.width = raw.cols;
  image.height = raw.rows;
  image.ids.assign(raw.begin<std::uint16_t>(), raw.end<std::uint16_t>());
  return image;
}

}  // namespace rgbdlab::io
