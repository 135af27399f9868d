#include "evaluation/metrics/map_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/geometry/embree_scene.hpp"
#include "core/geometry/kd_tree.hpp"

namespace rgbdlab::eval {

bool SurfaceMesh::IsDynamic(size_t t) const {
  const int id = object_ids.empty() ? 0 : object_ids[t];
  return std::find(dynamic_object_ids.begin(), dynamic_object_ids.end(), id) !=
         dynamic_object_ids.end();
}

std::optional<std::string> SurfaceSamplingConfig::Validate() const {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    return "SurfaceSamplingConfig::spacing_m must be > 0";
  }
  return std::nullopt;
}

std::optional<std::string> ObservationConfig::Validate() const {
  if (!(max_depth_difference_m > 0.0)) {
    return "ObservationConfig::max_depth_difference_m must be > 0";
  }
  if (!(min_range_m >= 0.0)) return "ObservationConfig::min_range_m must be >= 0";
  if (!(max_range_m > min_range_m)) return "ObservationConfig::max_range_m must be > min_range_m";
  return std::nullopt;
}

std::optional<std::string> MapScoreConfig::Validate() const {
  if (!(tau_m > 0.0) || !std::isfinite(tau_m)) return "MapScoreConfig::tau_m must be > 0";
  return std::nullopt;
}

namespace {

void CheckMesh(const SurfaceMesh& mesh) {
  if (!mesh.object_ids.empty() && mesh.object_ids.size() != mesh.triangles.size()) {
    throw std::invalid_argument("SurfaceMesh: " + std::to_string(mesh.object_ids.size()) +
                                " object ids for " + std::to_string(mesh.triangles.size()) +
                                " triangles");
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (v < 0 || v >= n) {
        throw std::invalid_argument("SurfaceMesh: triangle " + std::to_string(t) +
                                    " has vertex index " + std::to_string(v) + " outside [0, " +
                                    std::to_string(n) + ")");
      }
    }
  }
}

double Median(std::vector<float> values) {
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

}  // namespace

SurfaceSamples SampleSurface(const SurfaceMesh& mesh, const SurfaceSamplingConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  CheckMesh(mesh);
  const double h = config.spacing_m;
  SurfaceSamples samples;
  // reserve what the area asks for, so that millions of samples are not copied as they grow
  double area = 0.0;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
    area += 0.5 * (mesh.vertices[tri[1]].cast<double>() - a)
                      .cross(mesh.vertices[tri[2]].cast<double>() - a)
                      .norm();
  }
  const size_t expected = static_cast<size_t>(std::min(1.05 * area / (h * h), 1e9)) + 16;
  samples.points_world.reserve(expected);
  samples.triangle_ids.reserve(expected);
  double carry = 0.0;  // area of lattice-less triangles not yet paid with a centroid, in cells
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (!config.include_dynamic && mesh.IsDynamic(t)) continue;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    Eigen::Vector3d v[3];
    for (int k = 0; k < 3; ++k) v[k] = mesh.vertices[tri[k]].cast<double>();

    // lay the lattice along the longest edge v[k] -> v[k+1], apex v[k+2]
    int k = 0;
    double longest = -1.0;
    for (int e = 0; e < 3; ++e) {
      const double length = (v[(e + 1) % 3] - v[e]).norm();
      if (length > longest) {
        longest = length;
        k = e;
      }
    }
    const Eigen::Vector3d& origin = v[k];
    const Eigen::Vector3d base = v[(k + 1) % 3] - origin;
    const Eigen::Vector3d apex = v[(k + 2) % 3] - origin;
    const double length = base.norm();
    if (!(length > 0.0)) continue;
    const Eigen::Vector3d u = base / length;
    const double s = apex.dot(u);  // in [0, length], as the base is the longest edge
    const Eigen::Vector3d up = apex - s * u;
    const double height = up.norm();
    if (!(height > 1e-12 * length)) continue;
    const Eigen::Vector3d w = up / height;

    // rows y = (j + 0.5) h below the apex; in row y the triangle spans x in [y s / H, L - y (L - s)
    // / H]
    const size_t before = samples.points_world.size();
    for (int j = 0; (j + 0.5) * h < height; ++j) {
      const double y = (j + 0.5) * h;
      const double x_min = y * s / height;
      const double x_max = length - y * (length - s) / height;
      const int i_first = static_cast<int>(std::ceil(x_min / h - 0.5));
      for (int i = std::max(i_first, 0); (i + 0.5) * h <= x_max; ++i) {
        samples.points_world.push_back(origin + (i + 0.5) * h * u + y * w);
        samples.triangle_ids.push_back(static_cast<int>(t));
      }
    }
    if (samples.points_world.size() == before) {
      // too small for the lattice: pay its area with centroids
      carry += 0.5 * length * height / (h * h);
      if (carry >= 1.0) {
        carry -= 1.0;
        samples.points_world.push_back((v[0] + v[1] + v[2]) / 3.0);
        samples.triangle_ids.push_back(static_cast<int>(t));
      }
    }
  }
  return samples;
}

namespace {

// std::lround for |x| < 2^31, without its libm call: the fraction x - trunc(x) is exact
long RoundHalfAway(double x) {
  const auto whole = static_cast<long>(x);
  const double fraction = x - static_cast<double>(whole);
  return whole + (fraction >= 0.5 ? 1 : 0) - (fraction <= -0.5 ? 1 : 0);
}

}  // namespace

SampleChunks ChunkSamples(const PointCloud& samples_world) {
  SampleChunks chunks;
  const size_t n = samples_world.size();
  const size_t num_chunks = (n + SampleChunks::kSize - 1) / SampleChunks::kSize;
  chunks.centers.resize(num_chunks);
  chunks.radii.resize(num_chunks);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, num_chunks), [&](const auto& r) {
    for (size_t c = r.begin(); c < r.end(); ++c) {
      const size_t begin = c * SampleChunks::kSize;
      const size_t end = std::min(n, begin + SampleChunks::kSize);
      Eigen::Vector3d lo = samples_world[begin];
      Eigen::Vector3d hi = lo;
      for (size_t i = begin + 1; i < end; ++i) {
        lo = lo.cwiseMin(samples_world[i]);
        hi = hi.cwiseMax(samples_world[i]);
      }
      chunks.centers[c] = 0.5 * (lo + hi);
      // the margin covers the rounding of the centre
      chunks.radii[c] = 0.5 * (hi - lo).norm() * (1.0 + 1e-9) + 1e-9;
    }
  });
  return chunks;
}

void MarkObservedInView(const PointCloud& samples_world,
                        const SampleChunks& chunks,
                        const DepthImage& truth_depth,
                        const CameraIntrinsics& K,
                        const Pose& T_world_camera,
                        const ObservationConfig& config,
                        std::vector<std::uint8_t>* observed) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (truth_depth.width != K.width || truth_depth.height != K.height ||
      truth_depth.depth_m.size() != static_cast<size_t>(K.width) * K.height) {
    throw std::invalid_argument("MarkObservedInView: depth image is " +
                                std::to_string(truth_depth.width) + "x" +
                                std::to_string(truth_depth.height) + " but the intrinsics are " +
                                std::to_string(K.width) + "x" + std::to_string(K.height));
  }
  if (observed->empty()) observed->assign(samples_world.size(), 0);
  if (observed->size() != samples_world.size()) {
    throw std::invalid_argument("MarkObservedInView: observed has " +
                                std::to_string(observed->size()) + " entries for " +
                                std::to_string(samples_world.size()) + " samples");
  }
  const size_t num_chunks = chunks.centers.size();
  if (num_chunks != (samples_world.size() + SampleChunks::kSize - 1) / SampleChunks::kSize ||
      chunks.radii.size() != num_chunks) {
    throw std::invalid_argument("MarkObservedInView: " + std::to_string(num_chunks) +
                                " chunks for " + std::to_string(samples_world.size()) + " samples");
  }
  const Pose T_camera_world = T_world_camera.inverse();
  // the four planes through the camera centre that bound the pixels' rays, a pixel wider on
  // each side than the image (u = -0.5 .. W - 0.5 round into it), unit normals pointing in
  const auto plane = [](double a, double b, double c) {
    return Eigen::Vector3d(a, b, c).normalized();
  };
  const Eigen::Vector3d sides[4] = {plane(K.fx, 0.0, K.cx + 1.5),
                                    plane(-K.fx, 0.0, K.width + 0.5 - K.cx),
                                    plane(0.0, K.fy, K.cy + 1.5),
                                    plane(0.0, -K.fy, K.height + 0.5 - K.cy)};
  // true when no sample of the chunk can be seen: all behind the near limit or the camera,
  // beyond the far limit, or outside one of the planes
  const auto hidden = [&](size_t c) {
    const Eigen::Vector3d center = T_camera_world * chunks.centers[c];
    const double radius = chunks.radii[c];
    if (center.z() + radius <= std::max(config.min_range_m, 0.0)) return true;
    if (center.z() - radius > config.max_range_m) return true;
    for (const Eigen::Vector3d& n : sides) {
      if (n.dot(center) + radius < 0.0) return true;
    }
    return false;
  };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, num_chunks, 16), [&](const auto& r) {
    for (size_t c = r.begin(); c < r.end(); ++c) {
      if (hidden(c)) continue;
      const size_t end = std::min(samples_world.size(), (c + 1) * SampleChunks::kSize);
      for (size_t i = c * SampleChunks::kSize; i < end; ++i) {
        if ((*observed)[i] != 0) continue;
        const Eigen::Vector3d p = T_camera_world * samples_world[i];
        const double z = p.z();
        if (!(z > config.min_range_m) || z > config.max_range_m || z <= 0.0) continue;
        // nearest pixel centre (pixel centres at integer coordinates); only (-1, size) can
        // round into the image
        const double x = K.fx * p.x() / z + K.cx;
        const double y = K.fy * p.y() / z + K.cy;
        if (!(x > -1.0 && x < K.width && y > -1.0 && y < K.height)) continue;
        const long u = RoundHalfAway(x);
        const long v = RoundHalfAway(y);
        if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
        const float depth = truth_depth.at(static_cast<int>(u), static_cast<int>(v));
        if (depth > 0.0f && std::abs(depth - z) < config.max_depth_difference_m) {
          (*observed)[i] = 1;
        }
      }
    }
  });
}

void MarkObservedInView(const PointCloud& samples_world,
                        const DepthImage& truth_depth,
                        const CameraIntrinsics& K,
                        const Pose& T_world_camera,
                        const ObservationConfig& config,
                        std::vector<std::uint8_t>* observed) {
  MarkObservedInView(
      samples_world, ChunkSamples(samples_world), truth_depth, K, T_world_camera, config, observed);
}

void MarkObservedWhere(const PointCloud& samples_world,
                       const std::function<bool(const Eigen::Vector3d&)>& seen,
                       std::vector<std::uint8_t>* observed) {
  if (observed->empty()) observed->assign(samples_world.size(), 0);
  if (observed->size() != samples_world.size()) {
    throw std::invalid_argument("MarkObservedWhere: observed has " +
                                std::to_string(observed->size()) + " entries for " +
                                std::to_string(samples_world.size()) + " samples");
  }
  for (size_t i = 0; i < samples_world.size(); ++i) {
    if (seen(samples_world[i])) (*observed)[i] = 1;
  }
}

PointCloud SelectObserved(const PointCloud& samples_world,
                          const std::vector<std::uint8_t>& observed) {
  if (observed.size() != samples_world.size()) {
    throw std::invalid_argument("SelectObserved: observed has " + std::to_string(observed.size()) +
                                " entries for " + std::to_string(samples_world.size()) +
                                " samples");
  }
  PointCloud out;
  for (size_t i = 0; i < samples_world.size(); ++i) {
    if (observed[i] != 0) out.push_back(samples_world[i]);
  }
  return out;
}

MapScore ScoreMap(const SurfaceMesh& mesh,
                  const PointCloud& observed_samples_world,
                  const PointCloud& map_points_world,
                  const MapScoreConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  CheckMesh(mesh);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  MapScore score;
  score.tau_m = config.tau_m;
  score.points = static_cast<int>(map_points_world.size());
  score.observed_samples = static_cast<int>(observed_samples_world.size());

  // accuracy and precision: each map point's closest point on the true surface
  std::vector<std::uint8_t> precise(map_points_world.size(), 0);
  std::vector<std::uint8_t> ghost(map_points_world.size(), 0);
  score.distances_m.assign(map_points_world.size(), std::numeric_limits<float>::infinity());
  if (!map_points_world.empty() && !mesh.triangles.empty()) {
    std::vector<std::uint8_t> dynamic(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) dynamic[t] = mesh.IsDynamic(t) ? 1 : 0;

    const geometry::TriangleMeshScene surface(mesh.vertices, mesh.triangles);
    const float tau = static_cast<float>(config.tau_m);
    const float first_radius = 4.0f * tau;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, map_points_world.size(), 1024), [&](const auto& r) {
          for (size_t i = r.begin(); i < r.end(); ++i) {
            const Eigen::Vector3f p = map_points_world[i].cast<float>();
            // search near the point first, where a good map's surface is; only points with
            // nothing within that radius search the whole scene
            geometry::ClosestTriangle closest = surface.Closest(p, first_radius);
            if (closest.triangle < 0) {
              closest = surface.Closest(p, std::numeric_limits<float>::infinity());
            }
            score.distances_m[i] = closest.distance_m;
            const bool on_dynamic = closest.triangle >= 0 && dynamic[closest.triangle];
            ghost[i] = on_dynamic ? 1 : 0;
            precise[i] = !on_dynamic && closest.distance_m <= tau ? 1 : 0;
          }
        });
    surface.ThrowIfError("ScoreMap: the closest-point queries");
  }
  size_t precise_count = 0;
  double distance_sum = 0.0;
  for (size_t i = 0; i < map_points_world.size(); ++i) {
    precise_count += precise[i];
    score.ghost_points += ghost[i];
    distance_sum += score.distances_m[i];
  }
  if (map_points_world.empty()) {
    score.precision = score.accuracy_mean_m = score.accuracy_median_m = kNan;
  } else {
    score.precision = static_cast<double>(precise_count) / static_cast<double>(score.points);
    score.accuracy_mean_m = distance_sum / static_cast<double>(score.points);
    score.accuracy_median_m = Median(score.distances_m);
  }

  // recall: observed samples with a map point within tau
  if (observed_samples_world.empty()) {
    score.recall = kNan;
  } else if (map_points_world.empty()) {
    score.recall = 0.0;
  } else {
    const geometry::KdTree tree(map_points_world);
    const double tau_sq = config.tau_m * config.tau_m;
    std::vector<std::uint8_t> matched(observed_samples_world.size(), 0);
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, observed_samples_world.size(), 4096), [&](const auto& r) {
          for (size_t i = r.begin(); i < r.end(); ++i) {
            matched[i] = tree.Nearest(observed_samples_world[i], tau_sq, nullptr) >= 0;
          }
        });
    size_t matched_count = 0;
    for (const std::uint8_t m : matched) matched_count += m;
    score.recall =
        static_cast<double>(matched_count) / static_cast<double>(observed_samples_world.size());
  }

  // F-score
  if (std::isnan(score.precision) || std::isnan(score.recall)) {
    score.fscore = kNan;
  } else if (score.precision + score.recall == 0.0) {
    score.fscore = 0.0;
  } else {
    score.fscore = 2.0 * score.precision * score.recall / (score.precision + score.recall);
  }
  return score;
}

}  // namespace rgbdlab::eval
