#include "evaluation/run/preview.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"

namespace rgbdlab::eval {
namespace {

cv::Mat RgbTile(const RgbImage& rgb, int width, int height) {
  if (rgb.width <= 0 || rgb.height <= 0)
    return cv::Mat(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat image(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat DepthTile(const DepthImage& depth, double max_depth_m) {
  cv::Mat scaled(depth.height, depth.width, CV_8UC1);
  cv::Mat invalid(depth.height, depth.width, CV_8UC1);
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.at(u, v);
      const double f = std::clamp((z - 0.5) / (max_depth_m - 0.5), 0.0, 1.0);
      scaled.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(255.0 * f);
      invalid.at<std::uint8_t>(v, u) = z > 0 ? 0 : 255;
    }
  }
  cv::Mat colored;
  cv::applyColorMap(scaled, colored, cv::COLORMAP_TURBO);
  colored.setTo(cv::Scalar(0, 0, 0), invalid);
  return colored;
}

// the depth tiles' colour scale: the turbo ramp from 0.5 m to max_depth_m with a tick and a label
// every metre, and black for no depth; `width` is the sheet's, the ramp spans its middle third
cv::Mat DepthBar(int width, double max_depth_m) {
  cv::Mat bar(44, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int x0 = width / 3 + 8;
  const int x1 = 2 * width / 3 - 8;
  if (x1 - x0 < 60) return bar;
  cv::Mat ramp(1, x1 - x0, CV_8UC1);
  for (int x = 0; x < ramp.cols; ++x) {
    ramp.at<std::uint8_t>(0, x) = static_cast<std::uint8_t>(255.0 * x / (ramp.cols - 1));
  }
  cv::Mat colored;
  cv::applyColorMap(ramp, colored, cv::COLORMAP_TURBO);
  cv::resize(colored, colored, {x1 - x0, 12}, 0, 0, cv::INTER_NEAREST);
  colored.copyTo(bar(cv::Rect(x0, 4, x1 - x0, 12)));
  const cv::Scalar black(0, 0, 0);
  const auto x_of = [&](double z) {
    return x0 + static_cast<int>(std::lround((z - 0.5) / (max_depth_m - 0.5) * (x1 - x0 - 1)));
  };
  for (double z = 1.0; z <= max_depth_m + 1e-9; z += 1.0) {
    cv::line(bar, {x_of(z), 16}, {x_of(z), 20}, black);
    char text[16];
    std::snprintf(text, sizeof text, "%g", z);
    cv::putText(bar, text, {x_of(z) - 4, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.35, black, 1);
  }
  cv::putText(bar, "depth [m]", {x1 + 6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1);
  cv::rectangle(bar, cv::Rect(x0 - 52, 4, 12, 12), black, cv::FILLED);
  cv::putText(bar, "none", {x0 - 36, 15}, cv::FONT_HERSHEY_SIMPLEX, 0.35, black, 1);
  return bar;
}

cv::Mat LabelTile(const LabelImage& labels, int width, int height) {
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  if (labels.ids.empty()) return out;
  for (int v = 0; v < labels.height; ++v) {
    for (int u = 0; u < labels.width; ++u) {
      const std::uint32_t id = labels.ids[static_cast<size_t>(v) * labels.width + u];
      if (id == 0) continue;
      // a fixed, well-spread colour per id
      const std::uint32_t h = id * 2654435761u;
      out.at<cv::Vec3b>(v, u) =
          cv::Vec3b(64 + (h & 0xBF), 64 + ((h >> 8) & 0xBF), 64 + ((h >> 16) & 0xBF));
    }
  }
  return out;
}

}  // namespace

void WritePreview(const std::string& path, const std::vector<Frame>& frames, double max_depth_m) {
  std::vector<cv::Mat> rows;
  for (const Frame& f : frames) {
    const int w = f.sensors.depth.width;
    const int h = f.sensors.depth.height;
    if (w <= 0 || h <= 0) continue;
    std::vector<cv::Mat> tiles = {RgbTile(f.sensors.rgb, w, h),
                                  DepthTile(f.sensors.depth, max_depth_m),
                                  LabelTile(f.truth.labels, w, h)};
    // half size, but at least a pixel: a 1x1 sensor still gets its (tiny) sheet
    const cv::Size half(std::max(1, w / 2), std::max(1, h / 2));
    for (cv::Mat& t : tiles) cv::resize(t, t, half, 0, 0, cv::INTER_AREA);
    const std::string caption = "frame " + std::to_string(f.sensors.index) +
                                "  t = " + io::FormatNsAsSeconds(f.sensors.stamp_ns) + " s";
    cv::putText(tiles[0], caption, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
    cv::putText(tiles[1], "depth", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
    cv::putText(tiles[2], "object ids", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
    cv::Mat row;
    cv::hconcat(tiles, row);
    rows.push_back(row);
  }
  if (rows.empty()) return;
  rows.push_back(DepthBar(rows.front().cols, max_depth_m));
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  std::vector<unsigned char> bytes;
  cv::imencode(".png", sheet, bytes);
  io::WriteFileAtomic(path, bytes);
}

}  // namespace rgbdlab::eval
