#include "sim/sensors/kinect.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/sensors/kinect_noise.hpp"
#include "sim/world/world_model.hpp"
#include "tests/testing/matchers.hpp"
#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::sim {
namespace {

using testing::Quad;
using testing::SceneOf;
using testing::StaticObject;
using testing::WallAt;

constexpr double kExactTolM = 1e-5;  // float ray casting of a plane
constexpr std::uint64_t kSeed = 42;
const Pose kAtOrigin = Pose::Identity();  // IR optical frame = world frame

KinectCapture CaptureOnce(const scenes::Scene& scene,
                          const KinectConfig& config,
                          int threads = 0,
                          std::uint64_t seed = kSeed,
                          const Pose& T_world_ir = kAtOrigin,
                          TimestampNs t_ns = 0) {
  const WorldModel world(scene);
  const KinectSensor kinect(config, world, threads);
  return kinect.Capture(T_world_ir, t_ns, seed, 0);
}

KinectConfig Unregistered(KinectConfig config) {
  config.register_depth = false;
  return config;
}

TEST(KinectSensor, NoiselessDepthOfAPlaneIsExact) {
  const auto scene = SceneOf({WallAt(2.0, 3)});
  const KinectCapture ir = CaptureOnce(scene, Unregistered(KinectConfig::Noiseless()));
  ASSERT_EQ(ir.depth.width, 640);
  ASSERT_EQ(ir.depth.height, 480);
  for (size_t i = 0; i < ir.depth.depth_m.size(); ++i) {
    ASSERT_NEAR(ir.depth.depth_m[i], 2.0, kExactTolM) << "pixel " << i;
    ASSERT_NEAR(ir.truth_depth.depth_m[i], 2.0, kExactTolM) << "pixel " << i;
    ASSERT_EQ(ir.labels.ids[i], 3);
  }
  EXPECT_TRUE(ir.T_ir_camera.isApprox(Pose::Identity()));
  EXPECT_DOUBLE_EQ(ir.intrinsics.fx, 594.21);

  // registered: z in the rgb camera, which sits 10.92 mm behind the ir camera
  const KinectConfig config = KinectConfig::Noiseless();
  const KinectCapture rgb = CaptureOnce(scene, config);
  const double z_rgb = 2.0 - config.T_ir_rgb.translation().z();
  EXPECT_DOUBLE_EQ(rgb.intrinsics.fx, 529.22);
  EXPECT_TRUE(rgb.T_ir_camera.isApprox(config.T_ir_rgb));
  for (size_t i = 0; i < rgb.depth.depth_m.size(); ++i) {
    ASSERT_NEAR(rgb.truth_depth.depth_m[i], z_rgb, kExactTolM);
    if (rgb.depth.depth_m[i] == 0.0f) continue;
    ASSERT_NEAR(rgb.depth.depth_m[i], z_rgb, kExactTolM);
  }
  // the rgb camera sees wider than the ir camera; where the ir view reaches, there are no holes
  for (int v = 60; v < 470; ++v) {
    for (int u = 40; u < 570; ++u) ASSERT_GT(rgb.depth.at(u, v), 0.0f) << u << ", " << v;
  }
}

TEST(KinectSensor, ShadowBehindABoxIsFocalTimesBaselineTimesInverseDepthStep) {
  // a plate right of the optical axis at z_fg, a wall at z_bg; the projector (+x) cannot light
  // a strip of wall left of the plate, f b (1/z_fg - 1/z_bg) px wide
  KinectConfig config = Unregistered(KinectConfig::Noiseless());
  config.projector_shadow = true;
  for (const auto& [z_fg, z_bg] : {std::pair{1.0, 3.0}, std::pair{1.5, 3.0}, std::pair{2.0, 5.0}}) {
    const float zf = static_cast<float>(z_fg);
    const auto plate =
        StaticObject(2, "plate", Quad({0.0f, -0.3f, zf}, {0.5f, 0, 0}, {0, 0.6f, 0}));
    const KinectCapture c = CaptureOnce(SceneOf({WallAt(z_bg, 1), plate}), config);
    const int v = 242;
    const auto at = [&](int u) {
      return c.depth.at(u, v);
    };
    int u_plate = 0;  // first plate pixel in the row
    while (u_plate < 640 && std::abs(at(u_plate) - z_fg) > 1e-3) ++u_plate;
    int shadow = 0;
    for (int u = u_plate - 1; u >= 0 && at(u) == 0.0f; --u) ++shadow;
    const double expected =
        config.ir_intrinsics.fx * config.projector_baseline_m * (1.0 / z_fg - 1.0 / z_bg);
    EXPECT_NEAR(shadow, expected, 1.0) << "z_fg " << z_fg << ", z_bg " << z_bg;
  }
}

TEST(KinectSensor, DepthStepsAreTheDisparityStepTimesZSquared) {
  KinectConfig config = Unregistered(KinectConfig::Noiseless());
  config.quantisation.enabled = true;
  for (const double z : {1.0, 2.0, 3.0, 4.0}) {
    // a plane z = Z + y / 2, so depth sweeps about +-20 % of Z over the image
    const float Z = static_cast<float>(z);
    const auto ramp =
        StaticObject(1, "ramp", Quad({-3 * Z, -Z, 0.5f * Z}, {6 * Z, 0, 0}, {0, 2 * Z, Z}));
    const KinectCapture c = CaptureOnce(SceneOf({ramp}), config);
    std::set<float> levels;
    for (const float d : c.depth.depth_m) {
      if (d > 0.9 * z && d < 1.1 * z) levels.insert(d);
    }
    ASSERT_GT(levels.size(), 5u);
    const double mean_step = (*levels.rbegin() - *levels.begin()) / (levels.size() - 1.0);
    EXPECT_NEAR(mean_step, 2.894e-3 * z * z, 0.02 * 2.894e-3 * z * z) << "at " << z << " m";
  }
}

TEST(KinectSensor, DepthNoiseOnAFrontoParallelWallHasNguyensSigma) {
  const KinectConfig config = Unregistered(KinectConfig{});
  for (const double z : {1.0, 2.0, 3.0}) {
    const KinectCapture c = CaptureOnce(SceneOf({WallAt(z)}), config);
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int v = 40; v < 440; ++v) {
      for (int u = 40; u < 600; ++u) {
        const double d = c.depth.at(u, v);
        if (d == 0.0) continue;
        sum += d;
        sum2 += d * d;
        ++n;
      }
    }
    ASSERT_GT(n, 200000);
    const double mean = sum / n;
    const double sigma = std::sqrt(sum2 / n - mean * mean);
    const double expected = AxialSigmaM(config.noise, z, 0.0);
    EXPECT_NEAR(sigma, expected, 0.15 * expected) << "at " << z << " m";
    EXPECT_NEAR(mean, z, 0.5 * expected) << "at " << z << " m";
  }
}

TEST(KinectSensor, NoReturnBeyondTheMaximumIncidence) {
  const KinectConfig config = Unregistered(KinectConfig{});
  for (const double tilt_deg : {70.0, 85.0}) {
    // a plane through (0, 0, 2) whose normal is tilted by tilt_deg from the optical axis
    const double t = tilt_deg * std::numbers::pi / 180.0;
    const Eigen::Vector3f along(
        static_cast<float>(std::cos(t)), 0, static_cast<float>(std::sin(t)));
    const auto plane = StaticObject(
        1, "tilted", Quad(Eigen::Vector3f(0, -3, 2) - 4.0f * along, 8.0f * along, {0, 6, 0}));
    const KinectCapture c = CaptureOnce(SceneOf({plane}), config);
    // the central pixel sees the plane at about tilt_deg incidence
    const float centre = c.depth.at(339, 242);
    if (tilt_deg < config.max_incidence_deg) {
      EXPECT_GT(centre, 0.0f) << tilt_deg;
    } else {
      EXPECT_EQ(centre, 0.0f) << tilt_deg;
    }
  }
}

TEST(KinectSensor, EdgesOfAPlateLoseAndMixPixels) {
  const auto plate =
      StaticObject(2, "plate", Quad({-0.3f, -0.3f, 1.5f}, {0.6f, 0, 0}, {0, 0.6f, 0}));
  const auto scene = SceneOf({WallAt(3.0, 1), plate});
  KinectConfig config = Unregistered(KinectConfig::Noiseless());
  config.edges.enabled = true;
  const KinectCapture exact = CaptureOnce(scene, Unregistered(KinectConfig::Noiseless()));
  const KinectCapture edges = CaptureOnce(scene, config);
  int holes = 0, mixed = 0;
  for (size_t i = 0; i < exact.depth.depth_m.size(); ++i) {
    const float a = exact.depth.depth_m[i], b = edges.depth.depth_m[i];
    if (a > 0.0f && b == 0.0f) ++holes;
    if (b > 1.6f && b < 2.9f) ++mixed;  // between the plate and the wall
  }
  // the plate's outline is about 4 x 240 px; one hole pixel on each side of it, some mixed
  EXPECT_GT(holes, 4 * 200);
  EXPECT_LT(holes, 4 * 240 * 4);
  EXPECT_GT(mixed, 50);
}

// a board of 9 x 7 squares with a light margin of one square, on a 1.1 m x 0.9 m plate
std::shared_ptr<const RgbImage> BoardWithMargin(int square_px) {
  auto image = std::make_shared<RgbImage>();
  image->width = 11 * square_px;
  image->height = 9 * square_px;
  image->rgb.assign(3 * static_cast<size_t>(image->width) * image->height, 235);
  for (int y = square_px; y < 8 * square_px; ++y) {
    for (int x = square_px; x < 10 * square_px; ++x) {
      if ((x / square_px + y / square_px) % 2 != 0) continue;
      for (int k = 0; k < 3; ++k)
        image->rgb[3 * (static_cast<size_t>(y) * image->width + x) + k] = 20;
    }
  }
  return image;
}

TEST(KinectSensor, CheckerboardCornersLandOnTheSamePixelsInRegisteredDepthAndRgb) {
  const float s = 0.1f;  // square [m]
  const Eigen::Vector3f corner(-0.55f, -0.45f, 2.0f);
  auto plate = StaticObject(2, "board", Quad(corner, {11 * s, 0, 0}, {0, 9 * s, 0}));
  plate.material.texture = BoardWithMargin(16);
  auto wall = WallAt(3.0, 1);
  wall.material.diffuse_rgb = {0.45f, 0.45f, 0.45f};
  const KinectConfig config = KinectConfig::Noiseless();  // registered
  const KinectCapture c = CaptureOnce(SceneOf({wall, plate}), config);
  const CameraIntrinsics& K = c.intrinsics;
  const Pose T_rgb_ir = config.T_ir_rgb.inverse();
  const auto project = [&](const Eigen::Vector3f& p_ir) {
    const Eigen::Vector3d p = T_rgb_ir * p_ir.cast<double>();
    return Eigen::Vector2d(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
  };

  // the rgb image's inner corners, found by OpenCV, are where the geometry projects them
  cv::Mat rgb(c.rgb.height, c.rgb.width, CV_8UC3, const_cast<std::uint8_t*>(c.rgb.rgb.data()));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  std::vector<cv::Point2f> found;
  ASSERT_TRUE(cv::findChessboardCorners(gray, cv::Size(8, 6), found));
  cv::cornerSubPix(gray,
                   found,
                   cv::Size(5, 5),
                   cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  std::vector<Eigen::Vector2d> expected;
  for (int j = 2; j <= 7; ++j) {
    for (int i = 2; i <= 9; ++i)
      expected.push_back(project(corner + Eigen::Vector3f(i * s, j * s, 0)));
  }
  for (const cv::Point2f& f : found) {
    double best = 1e9;
    for (const auto& e : expected) best = std::min(best, (e - Eigen::Vector2d(f.x, f.y)).norm());
    EXPECT_LT(best, 1.0) << "corner at " << f.x << ", " << f.y;
  }

  // the board's outer corners, extrapolated from the rgb corners, bound the plate in depth
  int u_min = K.width, u_max = -1, v_min = K.height, v_max = -1;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const float d = c.depth.at(u, v);
      if (d <= 0.0f || d > 2.5f) continue;
      u_min = std::min(u_min, u);
      u_max = std::max(u_max, u);
      v_min = std::min(v_min, v);
      v_max = std::max(v_max, v);
    }
  }
  // the grid of found corners: lowest and highest image coordinates, one square per 7 and 5 steps
  float fu0 = 1e9f, fu1 = -1e9f, fv0 = 1e9f, fv1 = -1e9f;
  for (const cv::Point2f& f : found) {
    fu0 = std::min(fu0, f.x);
    fu1 = std::max(fu1, f.x);
    fv0 = std::min(fv0, f.y);
    fv1 = std::max(fv1, f.y);
  }
  // the plate spans 11 squares, the inner corners 7: two squares more on each side
  const double square_u = (fu1 - fu0) / 7.0, square_v = (fv1 - fv0) / 5.0;
  const double left = fu0 - 2 * square_u, right = fu1 + 2 * square_u;
  const double top = fv0 - 2 * square_v, bottom = fv1 + 2 * square_v;
  // pixel centres inside the edge: the first lies within one pixel of it
  EXPECT_NEAR(u_min, left, 1.0);
  EXPECT_NEAR(u_max, right, 1.0);
  EXPECT_NEAR(v_min, top, 1.0);
  EXPECT_NEAR(v_max, bottom, 1.0);
  // and the labels agree with the depth
  EXPECT_EQ(c.labels.ids[static_cast<size_t>(v_min + 2) * K.width + u_min + 2], 2);
}

scenes::Scene CorridorWithWalker() {
  scenes::Scene scene = testing::Corridor();
  scenes::SceneObject walker =
      StaticObject(99, "walker", testing::Box({-0.2f, -0.25f, 0.0f}, {0.2f, 0.25f, 1.8f}));
  walker.dynamic = true;
  Pose a = Pose::Identity(), b = Pose::Identity();
  a.translation() = Eigen::Vector3d(3.0, 0.3, 0.0);
  b.translation() = Eigen::Vector3d(6.0, -0.3, 0.0);
  walker.T_world_object = a;
  walker.path = {{0.0, a}, {3.0, b}, {6.0, a}};
  scene.objects.push_back(walker);
  return scene;
}

TEST(KinectSensor, OutputIsByteIdenticalAtOneAndTwoThreads) {
  const auto scene = CorridorWithWalker();
  const WorldModel world(scene);
  const KinectConfig config;
  const KinectSensor one(config, world, 1);
  const KinectSensor two(config, world, 2);
  const Pose T_world_ir = testing::CorridorCamera();
  const TimestampNs t_ns = 1'000'000'000;
  const KinectCapture a = one.Capture(T_world_ir, t_ns, kSeed, 7);
  const KinectCapture b = two.Capture(T_world_ir, t_ns, kSeed, 7);
  EXPECT_TRUE(testing::SameDepth(a.depth, b.depth));
  EXPECT_TRUE(testing::SameDepth(a.truth_depth, b.truth_depth));
  EXPECT_TRUE(testing::SameBytes(a.rgb.rgb, b.rgb.rgb));
  EXPECT_TRUE(testing::SameBytes(a.labels.ids, b.labels.ids));
  // the walker is in view, and another seed or frame gives other noise
  EXPECT_NE(std::count(a.labels.ids.begin(), a.labels.ids.end(), 99), 0);
  const KinectCapture other = two.Capture(T_world_ir, t_ns, kSeed, 8);
  EXPECT_FALSE(testing::SameDepth(a.depth, other.depth));
  EXPECT_TRUE(testing::SameDepth(a.truth_depth, other.truth_depth));
}

TEST(KinectSensor, RejectsAnInvalidConfig) {
  const WorldModel world(SceneOf({WallAt(2.0)}));
  KinectConfig config;
  config.min_depth_m = -1.0;
  EXPECT_THROW(KinectSensor(config, world), std::invalid_argument);
  EXPECT_THROW(KinectSensor(KinectConfig{}, world, -1), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::sim
