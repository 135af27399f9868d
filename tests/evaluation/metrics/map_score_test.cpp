#include "evaluation/metrics/map_score.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::eval {
namespace {

constexpr double kSpacingM = 0.01;

// appends the quad c, c + a, c + a + b, c + b as two triangles of object `id`
void AddQuad(const Eigen::Vector3f& c,
             const Eigen::Vector3f& a,
             const Eigen::Vector3f& b,
             int id,
             SurfaceMesh* mesh) {
  const int v = static_cast<int>(mesh->vertices.size());
  mesh->vertices.insert(mesh->vertices.end(), {c, c + a, c + a + b, c + b});
  mesh->triangles.insert(mesh->triangles.end(), {{v, v + 1, v + 2}, {v, v + 2, v + 3}});
  mesh->object_ids.insert(mesh->object_ids.end(), {id, id});
}

// the six faces of the axis-aligned box lo..hi as object `id`
void AddBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, int id, SurfaceMesh* mesh) {
  const Eigen::Vector3f d = hi - lo;
  const Eigen::Vector3f x(d.x(), 0, 0), y(0, d.y(), 0), z(0, 0, d.z());
  AddQuad(lo, x, y, id, mesh);      // floor
  AddQuad(lo + z, x, y, id, mesh);  // ceiling
  AddQuad(lo, x, z, id, mesh);      // wall y = lo
  AddQuad(lo + y, x, z, id, mesh);  // wall y = hi
  AddQuad(lo, y, z, id, mesh);      // wall x = lo
  AddQuad(lo + x, y, z, id, mesh);  // wall x = hi
}

// a 4 m x 3 m x 2.5 m room, object 1
SurfaceMesh Room() {
  SurfaceMesh mesh;
  AddBox({0, 0, 0}, {4, 3, 2.5f}, 1, &mesh);
  return mesh;
}

// noise-free depth of the inside of an axis-aligned box, seen by a camera inside it
DepthImage RenderBoxInterior(const Eigen::Vector3d& lo,
                             const Eigen::Vector3d& hi,
                             const CameraIntrinsics& K,
                             const Pose& T_world_camera) {
  DepthImage depth;
  depth.width = K.width;
  depth.height = K.height;
  depth.depth_m.resize(static_cast<size_t>(K.width) * K.height);
  const Eigen::Vector3d o = T_world_camera.translation();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      // the ray with camera z = 1, so the ray parameter is the depth
      const Eigen::Vector3d d =
          T_world_camera.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      double t = INFINITY;
      for (int k = 0; k < 3; ++k) {
        if (d[k] > 0) t = std::min(t, (hi[k] - o[k]) / d[k]);
        if (d[k] < 0) t = std::min(t, (lo[k] - o[k]) / d[k]);
      }
      depth.depth_m[static_cast<size_t>(v) * K.width + u] = static_cast<float>(t);
    }
  }
  return depth;
}

// a camera at `position_world` looking horizontally along yaw (z forward, y down, world z up)
Pose HorizontalCamera(const Eigen::Vector3d& position_world, double yaw_rad) {
  Eigen::Matrix3d R_world_optical;
  R_world_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z -> world x, x -> -y, y -> -z
  Pose T = Pose::Identity();
  T.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_world_optical;
  T.translation() = position_world;
  return T;
}

PointCloud BackProject(const DepthImage& depth,
                       const CameraIntrinsics& K,
                       const Pose& T_world_camera) {
  PointCloud points;
  for (int v = 0; v < K.height; v += 2) {
    for (int u = 0; u < K.width; u += 2) {
      const double z = depth.at(u, v);
      if (z <= 0) continue;
      points.push_back(T_world_camera *
                       Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z));
    }
  }
  return points;
}

TEST(MapScoreConfig, DefaultsAreValid) {
  EXPECT_EQ(MapScoreConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(SurfaceSamplingConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(ObservationConfig{}.Validate(), std::nullopt);
}

TEST(MapScoreConfig, RejectsInvalid) {
  EXPECT_NE(MapScoreConfig{.tau_m = 0.0}.Validate(), std::nullopt);
  EXPECT_NE(SurfaceSamplingConfig{.spacing_m = -1.0}.Validate(), std::nullopt);
  EXPECT_NE(ObservationConfig{.max_depth_difference_m = 0.0}.Validate(), std::nullopt);
  EXPECT_NE((ObservationConfig{.min_range_m = 2.0, .max_range_m = 1.0}.Validate()), std::nullopt);
  EXPECT_THROW(ScoreMap(Room(), {}, {}, MapScoreConfig{.tau_m = -1.0}), std::invalid_argument);
  SurfaceMesh bad = Room();
  bad.triangles[3][1] = 99;
  EXPECT_THROW(SampleSurface(bad), std::invalid_argument);
}

TEST(MapScoreConfig, YamlRoundTrip) {
  const MapScoreConfig c{.tau_m = 0.1};
  MapScoreConfig read;
  ReadConfig(ParseYaml(SaveYaml(c), "test"), "test", &read);
  EXPECT_EQ(read.tau_m, c.tau_m);
  const ObservationConfig o{.max_depth_difference_m = 0.03, .min_range_m = 0.5, .max_range_m = 4.0};
  ObservationConfig read_o;
  ReadConfig(ParseYaml(SaveYaml(o), "test"), "test", &read_o);
  EXPECT_EQ(read_o.max_depth_difference_m, o.max_depth_difference_m);
  EXPECT_EQ(read_o.min_range_m, o.min_range_m);
  EXPECT_EQ(read_o.max_range_m, o.max_range_m);
  const SurfaceSamplingConfig sampling{.spacing_m = 0.02, .include_dynamic = true};
  SurfaceSamplingConfig read_s;
  ReadConfig(ParseYaml(SaveYaml(sampling), "test"), "test", &read_s);
  EXPECT_EQ(read_s.spacing_m, sampling.spacing_m);
  EXPECT_EQ(read_s.include_dynamic, sampling.include_dynamic);
}

TEST(SampleSurface, IsUniformAtTheSpacingAndDeterministic) {
  SurfaceMesh square;
  AddQuad({0, 0, 1}, {1, 0, 0}, {0, 1, 0}, 1, &square);
  const SurfaceSamples samples = SampleSurface(square);
  // 1 m^2 at 1 cm: 10000 samples, give or take the diagonal seam
  EXPECT_NEAR(static_cast<double>(samples.points_world.size()), 1e4, 150);
  ASSERT_EQ(samples.triangle_ids.size(), samples.points_world.size());
  for (const Eigen::Vector3d& p : samples.points_world) {
    EXPECT_NEAR(p.z(), 1.0, 1e-12);
    ASSERT_TRUE(p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 1);
  }
  // each 10 cm x 10 cm patch holds about 100 samples
  int in_patch = 0;
  for (const Eigen::Vector3d& p : samples.points_world) {
    in_patch += (p.x() >= 0.3 && p.x() < 0.4 && p.y() >= 0.6 && p.y() < 0.7) ? 1 : 0;
  }
  EXPECT_NEAR(in_patch, 100, 12);
  EXPECT_EQ(SampleSurface(square).points_world, samples.points_world);
  // a wide corridor wall in two long thin triangles is sampled at the same density
  SurfaceMesh wall;
  AddQuad({0, 0, 0}, {30, 0, 0}, {0, 0, 2.8f}, 1, &wall);
  EXPECT_NEAR(static_cast<double>(SampleSurface(wall).points_world.size()),
              30 * 2.8 / 1e-4,
              30 * 2.8 / 1e-4 * 0.01);
}

TEST(SampleSurface, TinyTrianglesShareCentroids) {
  // 10000 triangles of 0.5 mm^2 each: 5e-3 m^2 in all, 50 cells of 1 cm^2
  SurfaceMesh fine;
  for (int i = 0; i < 10000; ++i) {
    const float x = 0.002f * static_cast<float>(i);
    AddQuad({x, 0, 0}, {0.001f, 0, 0}, {0, 0.001f, 0}, 1, &fine);
  }
  fine.triangles.resize(10000);
  fine.object_ids.resize(10000);
  EXPECT_NEAR(static_cast<double>(SampleSurface(fine).points_world.size()), 50, 1);
}

TEST(SampleSurface, SkipsDynamicObjectsUnlessAsked) {
  SurfaceMesh mesh = Room();
  AddBox({1, 1, 0}, {1.5f, 1.3f, 1.8f}, 7, &mesh);  // a person
  mesh.dynamic_object_ids = {7};
  const size_t room_only = SampleSurface(Room()).points_world.size();
  EXPECT_EQ(SampleSurface(mesh).points_world.size(), room_only);
  EXPECT_GT(SampleSurface(mesh, {.include_dynamic = true}).points_world.size(), room_only);
}

TEST(ScoreMap, ExactSurfaceSamplesScorePerfectly) {
  const SurfaceMesh room = Room();
  const PointCloud samples = SampleSurface(room).points_world;
  const MapScore score = ScoreMap(room, samples, samples);
  EXPECT_EQ(score.points, static_cast<int>(samples.size()));
  EXPECT_DOUBLE_EQ(score.precision, 1.0);
  EXPECT_DOUBLE_EQ(score.recall, 1.0);
  EXPECT_DOUBLE_EQ(score.fscore, 1.0);
  EXPECT_LT(score.accuracy_mean_m, 1e-6);
  EXPECT_LT(score.accuracy_median_m, 1e-6);
  EXPECT_EQ(score.ghost_points, 0);
}

TEST(ScoreMap, MapShiftedOffTheSurfaceIsImprecise) {
  // a floor, and its samples lifted by 10 cm: nothing within 5 cm, every distance 10 cm
  SurfaceMesh floor;
  AddQuad({0, 0, 0}, {2, 0, 0}, {0, 2, 0}, 1, &floor);
  const PointCloud samples = SampleSurface(floor).points_world;
  PointCloud lifted = samples;
  for (Eigen::Vector3d& p : lifted) p.z() += 0.10;
  const MapScore score = ScoreMap(floor, samples, lifted);
  EXPECT_EQ(score.precision, 0.0);
  EXPECT_EQ(score.recall, 0.0);
  EXPECT_EQ(score.fscore, 0.0);
  EXPECT_NEAR(score.accuracy_mean_m, 0.10, 1e-6);
  EXPECT_NEAR(score.accuracy_median_m, 0.10, 1e-6);
  // a whole room moved by 10 cm diagonally: each face is 5.8 cm away, only edges come close
  const SurfaceMesh room = Room();
  const PointCloud room_samples = SampleSurface(room).points_world;
  PointCloud moved = room_samples;
  for (Eigen::Vector3d& p : moved) p += Eigen::Vector3d(0.1, 0.1, 0.1) / std::sqrt(3.0);
  const MapScore room_score = ScoreMap(room, room_samples, moved);
  EXPECT_LT(room_score.precision, 0.05);
  EXPECT_GT(ScoreMap(room, room_samples, moved, {.tau_m = 0.06}).precision, 0.95);
}

TEST(ScoreMap, HalfTheRoomGivesHalfTheRecall) {
  const SurfaceMesh room = Room();
  const PointCloud samples = SampleSurface(room).points_world;
  PointCloud half;
  for (const Eigen::Vector3d& p : samples) {
    if (p.x() < 2.0) half.push_back(p);
  }
  const MapScore score = ScoreMap(room, samples, half);
  EXPECT_DOUBLE_EQ(score.precision, 1.0);
  // the 5 cm band beyond x = 2 also counts
  EXPECT_NEAR(score.recall, 0.5, 0.02);
  EXPECT_NEAR(score.fscore, 2 * score.recall / (1 + score.recall), 1e-12);
}

TEST(ScoreMap, PointsOnDynamicObjectsAreGhosts) {
  SurfaceMesh mesh = Room();
  AddBox({1, 1, 0}, {1.5f, 1.3f, 1.8f}, 7, &mesh);
  mesh.dynamic_object_ids = {7};
  const PointCloud room_samples = SampleSurface(mesh).points_world;
  PointCloud map = room_samples;
  SurfaceMesh person;
  AddBox({1, 1, 0}, {1.5f, 1.3f, 1.8f}, 7, &person);
  const PointCloud person_samples = SampleSurface(person).points_world;
  map.insert(map.end(), person_samples.begin(), person_samples.end());
  const MapScore score = ScoreMap(mesh, room_samples, map);
  // the person's floor face lies on the floor, so those points may be found on either
  EXPECT_NEAR(score.ghost_points, static_cast<double>(person_samples.size()), 0.5 * 0.3 / 1e-4);
  EXPECT_LT(score.precision, 1.0 - 0.9 * person_samples.size() / static_cast<double>(map.size()));
  EXPECT_DOUBLE_EQ(score.recall, 1.0);
}

TEST(ScoreMap, EmptyInputsAreNotComputable) {
  const SurfaceMesh room = Room();
  const PointCloud samples = SampleSurface(room).points_world;
  const MapScore empty_map = ScoreMap(room, samples, {});
  EXPECT_TRUE(std::isnan(empty_map.precision));
  EXPECT_TRUE(std::isnan(empty_map.accuracy_mean_m));
  EXPECT_EQ(empty_map.recall, 0.0);
  EXPECT_TRUE(std::isnan(ScoreMap(room, {}, samples).recall));
}

TEST(MarkObserved, ViewSeesWhatProjectsIntoItsImage) {
  const SurfaceMesh room = Room();
  const PointCloud samples = SampleSurface(room).points_world;
  const CameraIntrinsics K;
  const Pose T_world_camera = HorizontalCamera({2.0, 1.5, 1.2}, 0.3);
  const DepthImage depth = RenderBoxInterior({0, 0, 0}, {4, 3, 2.5}, K, T_world_camera);
  std::vector<std::uint8_t> observed;
  MarkObservedInView(samples, depth, K, T_world_camera, {}, &observed);
  // in an empty box nothing is occluded: seen <=> projects into the image
  const Pose T_camera_world = T_world_camera.inverse();
  std::vector<std::uint8_t> in_image;
  MarkObservedWhere(
      samples,
      [&](const Eigen::Vector3d& p_world) {
        const Eigen::Vector3d p = T_camera_world * p_world;
        const double u = K.fx * p.x() / p.z() + K.cx;
        const double v = K.fy * p.y() / p.z() + K.cy;
        return p.z() > 0 && u >= -0.5 && v >= -0.5 && u < K.width - 0.5 && v < K.height - 0.5;
      },
      &in_image);
  int seen = 0;
  int projected = 0;
  int disagree = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    seen += observed[i];
    projected += in_image[i];
    disagree += observed[i] != in_image[i] ? 1 : 0;
  }
  EXPECT_GT(seen, 30000);  // about 3.6 m^2 of wall 2 m ahead, and some floor and ceiling
  EXPECT_LT(disagree, 0.01 * projected);  // grazing corners, where the nearest pixel misses
  // a closer max range sees less
  std::vector<std::uint8_t> near;
  MarkObservedInView(samples, depth, K, T_world_camera, {.max_range_m = 1.5}, &near);
  int seen_near = 0;
  for (const std::uint8_t n : near) seen_near += n;
  EXPECT_LT(seen_near, seen);
  EXPECT_EQ(SelectObserved(samples, observed).size(), static_cast<size_t>(seen));
  EXPECT_THROW(MarkObservedInView(samples, DepthImage{}, K, T_world_camera, {}, &observed),
               std::invalid_argument);
}

TEST(MarkObserved, ChunksItCannotSeeChangeNothing) {
  // the rule sample by sample, without chunks, against the chunked marking, for views that
  // see much, little (a near range limit, a corner close up) and nothing (all behind)
  const SurfaceMesh room = Room();
  const PointCloud samples = SampleSurface(room).points_world;
  const SampleChunks chunks = ChunkSamples(samples);
  const CameraIntrinsics K;
  struct View {
    Eigen::Vector3d position;
    double yaw;
    ObservationConfig config;
  };
  const View views[] = {{{2.0, 1.5, 1.2}, 0.3, {}},
                        {{2.0, 1.5, 1.2}, 2.2, {.min_range_m = 0.8, .max_range_m = 2.0}},
                        {{0.3, 0.3, 0.5}, 3.9, {}},
                        {{3.9, 2.9, 2.4}, 0.8, {.max_range_m = 0.4}}};
  for (const View& view : views) {
    const Pose T_world_camera = HorizontalCamera(view.position, view.yaw);
    const DepthImage depth = RenderBoxInterior({0, 0, 0}, {4, 3, 2.5}, K, T_world_camera);
    std::vector<std::uint8_t> chunked;
    MarkObservedInView(samples, chunks, depth, K, T_world_camera, view.config, &chunked);
    const Pose T_camera_world = T_world_camera.inverse();
    std::vector<std::uint8_t> each;
    MarkObservedWhere(
        samples,
        [&](const Eigen::Vector3d& p_world) {
          const Eigen::Vector3d p = T_camera_world * p_world;
          const double z = p.z();
          if (!(z > view.config.min_range_m) || z > view.config.max_range_m) return false;
          const long u = std::lround(K.fx * p.x() / z + K.cx);
          const long v = std::lround(K.fy * p.y() / z + K.cy);
          if (u < 0 || v < 0 || u >= K.width || v >= K.height) return false;
          const float d = depth.at(static_cast<int>(u), static_cast<int>(v));
          return d > 0.0f && std::abs(d - z) < view.config.max_depth_difference_m;
        },
        &each);
    ASSERT_EQ(chunked, each) << "view at " << view.position.transpose();
  }
  // chunks of other samples are an error
  const Pose T_world_camera = HorizontalCamera({2.0, 1.5, 1.2}, 0.0);
  const DepthImage depth = RenderBoxInterior({0, 0, 0}, {4, 3, 2.5}, K, T_world_camera);
  std::vector<std::uint8_t> observed;
  EXPECT_THROW(MarkObservedInView(samples, SampleChunks{}, depth, K, T_world_camera, {}, &observed),
               std::invalid_argument);
}

TEST(ScoreMap, ScanOfHalfTheRoomHasIntegrityOneHalf) {
  // the truth camera turns a full circle in the middle of the room; the scan kept only the
  // frames of the first half turn (plus half a field of view)
  const SurfaceMesh room = Room();
  const PointCloud samples = SampleSurface(room).points_world;
  const CameraIntrinsics K;
  constexpr int kViews = 16;
  std::vector<std::uint8_t> observed;
  PointCloud scan;
  for (int i = 0; i < kViews; ++i) {
    const Pose T_world_camera =
        HorizontalCamera({2.0, 1.5, 1.2}, 2.0 * std::numbers::pi * i / kViews);
    const DepthImage depth = RenderBoxInterior({0, 0, 0}, {4, 3, 2.5}, K, T_world_camera);
    MarkObservedInView(samples, depth, K, T_world_camera, {}, &observed);
    if (i < kViews / 2) {
      const PointCloud points = BackProject(depth, K, T_world_camera);
      scan.insert(scan.end(), points.begin(), points.end());
    }
  }
  const PointCloud seen = SelectObserved(samples, observed);
  const MapScore score = ScoreMap(room, seen, scan);
  EXPECT_GT(score.precision, 0.999);
  EXPECT_LT(score.accuracy_mean_m, 1e-4);
  // half a turn plus half the 57 deg field of view: about 0.58 of the seen surface
  EXPECT_NEAR(score.recall, 0.5, 0.1);
  EXPECT_EQ(score.observed_samples, static_cast<int>(seen.size()));
}

}  // namespace
}  // namespace rgbdlab::eval
