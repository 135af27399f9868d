#include "evaluation/render/map_picture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace rgbdlab::render {
namespace {

constexpr int kBarHeightPx = 56;
constexpr std::array<std::uint8_t, 3> kSceneGrey{200, 200, 200};

// the scene's bounding box inside the cuts, and the half-spaces that keep it
struct Extent {
  Eigen::Vector3f min;
  Eigen::Vector3f max;
  std::vector<Eigen::Vector4f> keep;
};

Extent SceneExtent(const io::PlyMesh& scene, double cut_below_top_m) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f);
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(-1e30f);
  for (const Eigen::Vector3f& v : scene.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const auto cut = static_cast<float>(cut_below_top_m);
  // below the ceiling, and beyond the -x and -y walls (the eye is on that corner's side)
  const std::vector<Eigen::Vector4f> keep = {
      {0, 0, -1, hi.z() - cut}, {1, 0, 0, -(lo.x() + cut)}, {0, 1, 0, -(lo.y() + cut)}};
  hi.z() = std::max(lo.z(), hi.z() - cut);
  return {lo, hi, keep};
}

// a horizontal viridis ramp with its end labels, the full picture's width
void DrawColourBar(cv::Mat* bar, double clip_cm) {
  bar->setTo(cv::Scalar(255, 255, 255));
  const int x0 = bar->cols / 4;
  const int x1 = bar->cols - bar->cols / 4;
  for (int x = x0; x < x1; ++x) {
    const double d_m = 0.01 * clip_cm * (x - x0) / std::max(1, x1 - x0 - 1);
    const auto c = ErrorColor(d_m, 0.01 * clip_cm);
    cv::line(*bar, {x, 6}, {x, 24}, cv::Scalar(c[0], c[1], c[2]));
  }
  const cv::Scalar black(0, 0, 0);
  const auto label = [&](const std::string& text, int x) {
    cv::putText(*bar, text, {x, 44}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_8);
  };
  label("0 cm", x0 - 12);
  char top[32];
  std::snprintf(top, sizeof top, ">= %g cm", clip_cm);
  label(top, x1 - 30);
  label("map: distance to the true surface", bar->cols / 2 - 130);
}

}  // namespace

std::optional<std::string> MapPictureConfig::Validate() const {
  if (!(clip_error_cm > 0.0)) return "clip_error_cm must be > 0";
  if (panel_width_px < 64 || panel_width_px > 4096) return "panel_width_px must be in [64, 4096]";
  if (panel_height_px < 64 || panel_height_px > 4096) {
    return "panel_height_px must be in [64, 4096]";
  }
  if (!(fov_y_deg > 1.0 && fov_y_deg < 170.0)) return "fov_y_deg must be in (1, 170)";
  if (!(cut_below_top_m >= 0.0)) return "cut_below_top_m must be >= 0";
  if (!(point_size_px >= 1.0f && point_size_px <= 64.0f)) return "point_size_px must be in [1, 64]";
  return std::nullopt;
}

std::array<std::uint8_t, 3> ErrorColor(double distance_m, double clip_m) {
  // OpenCV's viridis, once: level -> RGB
  static const std::array<std::array<std::uint8_t, 3>, 256> kViridis = [] {
    cv::Mat levels(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) levels.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat bgr;
    cv::applyColorMap(levels, bgr, cv::COLORMAP_VIRIDIS);
    std::array<std::array<std::uint8_t, 3>, 256> table{};
    for (int i = 0; i < 256; ++i) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(0, i);
      table[i] = {c[2], c[1], c[0]};
    }
    return table;
  }();
  const double share = std::isfinite(distance_m) ? std::clamp(distance_m / clip_m, 0.0, 1.0) : 1.0;
  return kViridis[static_cast<size_t>(std::lround(255.0 * share))];
}

View OverviewOf(const Eigen::Vector3f& box_min,
                const Eigen::Vector3f& box_max,
                int width_px,
                int height_px,
                double fov_y_deg) {
  const Eigen::Vector3f centre = 0.5f * (box_min + box_max);
  const float radius = std::max(0.5f * (box_max - box_min).norm(), 0.1f);
  // far enough that a sphere around the box fits the narrower field of view
  const double aspect = static_cast<double>(width_px) / height_px;
  const double half_fov = 0.5 * fov_y_deg * M_PI / 180.0;
  const double narrow = aspect >= 1.0 ? half_fov : std::atan(std::tan(half_fov) * aspect);
  const float distance = radius / static_cast<float>(std::sin(narrow));
  const Eigen::Vector3f direction = Eigen::Vector3f(-0.55f, -0.75f, 0.95f).normalized();
  View view;
  view.target = centre;
  view.eye = centre + distance * direction;
  view.fov_y_deg = static_cast<float>(fov_y_deg);
  view.near_m = std::max(0.01f, distance - 2.0f * radius);
  view.far_m = distance + 2.0f * radius;
  view.width_px = width_px;
  view.height_px = height_px;
  return view;
}

RgbImage MapBesideScene(const io::PlyMesh& map_error,
                        const io::PlyMesh& scene,
                        const MapPictureConfig& config) {
  if (auto error = config.Validate()) throw std::invalid_argument("map picture: " + *error);
  if (map_error.distances.size() != map_error.vertices.size()) {
    throw std::invalid_argument("map picture: the map has no 'distance' for each point");
  }
  if (scene.triangles.empty()) throw std::invalid_argument("map picture: the scene has no faces");

  const Extent extent = SceneExtent(scene, config.cut_below_top_m);
  const View view = OverviewOf(
      extent.min, extent.max, config.panel_width_px, config.panel_height_px, config.fov_y_deg);
  Drawing map;
  map.point_size_px = config.point_size_px;
  map.keep_half_spaces = extent.keep;
  // the worst points last, so that they are seen where points overlap at equal depth
  std::vector<size_t> order(map_error.vertices.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return map_error.distances[a] < map_error.distances[b];
  });
  for (size_t i : order) {
    map.points.push_back(map_error.vertices[i]);
    map.point_colors.push_back(ErrorColor(map_error.distances[i], 0.01 * config.clip_error_cm));
  }
  Drawing truth;
  truth.keep_half_spaces = extent.keep;
  for (const Eigen::Vector3i& t : scene.triangles) {
    for (int k = 0; k < 3; ++k) truth.triangle_vertices.push_back(scene.vertices[t[k]]);
    truth.triangle_colors.push_back(kSceneGrey);
  }

  HeadlessGl gl(config.panel_width_px, config.panel_height_px);
  const RgbImage left = gl.Render(map, view);
  const RgbImage right = gl.Render(truth, view);
  const int w = config.panel_width_px;
  const int h = config.panel_height_px;
  cv::Mat picture(h + kBarHeightPx, 2 * w, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat(h, w, CV_8UC3, const_cast<std::uint8_t*>(left.rgb.data()))
      .copyTo(picture(cv::Rect(0, 0, w, h)));
  cv::Mat(h, w, CV_8UC3, const_cast<std::uint8_t*>(right.rgb.data()))
      .copyTo(picture(cv::Rect(w, 0, w, h)));
  cv::Mat bar = picture(cv::Rect(0, h, 2 * w, kBarHeightPx));
  DrawColourBar(&bar, config.clip_error_cm);
  const cv::Scalar black(0, 0, 0);
  cv::putText(
      picture, "reconstructed map", {12, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_8);
  cv::putText(
      picture, "true scene", {w + 12, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_8);

  RgbImage out;
  out.width = picture.cols;
  out.height = picture.rows;
  out.rgb.assign(picture.data, picture.data + picture.total() * 3);
  return out;
}

}  // namespace rgbdlab::render
