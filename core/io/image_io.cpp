#include "core/io/image_io.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace rgbdlab::io {
namespace {

std::vector<unsigned char> Encode(const cv::Mat& mat) {
  std::vector<unsigned char> bytes;
  // level 1: the fastest zlib level; PNG stays lossless and deterministic
  if (!cv::imencode(".png", mat, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
    throw std::runtime_error("PNG encoding failed");
  }
  return bytes;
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
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return Encode(bgr);
}

std::vector<unsigned char> EncodeDepthPng(const DepthImage& image, double depth_scale) {
  cv::Mat depth(image.height, image.width, CV_16UC1);
  for (int v = 0; v < image.height; ++v) {
    auto* row = depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < image.width; ++u) {
      const double value = std::round(static_cast<double>(image.at(u, v)) * depth_scale);
      row[u] = value > 0.0 && value <= 65535.0 ? static_cast<std::uint16_t>(value) : 0;
    }
  }
  return Encode(depth);
}

std::vector<unsigned char> EncodeLabelPng(const LabelImage& image) {
  cv::Mat labels(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.ids.data()));
  return Encode(labels);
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
      image.depth_m[static_cast<size_t>(v) * raw.cols + u] = static_cast<float>(row[u] * inv_scale);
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
