#include "sim/sensors/kinect_rgb_camera.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "sim/world/world_model.hpp"
#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::sim::kinect {
namespace {

TEST(RgbRowNoise, HasSigmaPerChannelAndZeroMean) {
  const float sigma = 2.0f;
  const int width = 640;
  std::vector<std::uint64_t> words(width);
  std::vector<float> noise(3 * width);
  double sum = 0.0, sum2 = 0.0, largest = 0.0;
  int n = 0;
  for (std::uint64_t row = 0; row < 200; ++row) {
    RgbRowNoise(1000 + row, sigma, width, words.data(), noise.data());
    for (const float x : noise) {
      sum += x;
      sum2 += static_cast<double>(x) * x;
      largest = std::max(largest, std::abs(static_cast<double>(x)));
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.01 * sigma);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), sigma, 0.01 * sigma);
  // a sum of three 7-bit uniforms ends 190.5 / 64 sigma from its mean
  EXPECT_LE(largest, 190.5 / 63.9981 * sigma + 1e-4);
  // another row seed, other noise; the same seed, the same noise
  std::vector<float> again(3 * width), other(3 * width);
  RgbRowNoise(1000 + 199, sigma, width, words.data(), again.data());
  RgbRowNoise(7, sigma, width, words.data(), other.data());
  EXPECT_EQ(again, noise);
  EXPECT_NE(other, noise);
}

TEST(ToBytes, ClampsAndRoundsHalfUp) {
  const std::vector<float> in = {-5.0f,
                                 0.0f,
                                 0.49f,
                                 0.5f,
                                 1.5f,
                                 127.49f,
                                 127.5f,
                                 254.5f,
                                 254.51f,
                                 255.0f,
                                 300.0f,
                                 12.0f,
                                 99.9f};
  const std::vector<std::uint8_t> expected = {0, 0, 0, 1, 2, 127, 128, 255, 255, 255, 255, 12, 100};
  std::vector<std::uint8_t> out(in.size());
  ToBytes(in.data(), static_cast<int>(in.size()), out.data());
  EXPECT_EQ(out, expected);
}

// the rgb camera at the origin facing a grey wall at 2 m, lit at `light_deg` from the optical
// axis (from behind the camera)
struct WallCapture {
  RgbImage rgb;
  std::vector<float> z;
  std::vector<std::uint16_t> ids;
};
WallCapture LitWall(double light_deg, double rgb_sigma) {
  scenes::SceneObject wall = testing::WallAt(2.0, 4);
  wall.material.diffuse_rgb = {0.4f, 0.6f, 0.2f};
  scenes::Scene scene = testing::SceneOf({wall});
  const double a = light_deg * std::numbers::pi / 180.0;
  scene.light_dir_world = Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));  // towards +z
  scene.ambient = 0.35;
  const WorldModel world(scene);
  const WorldSnapshot snapshot = world.SceneAt(0);
  KinectConfig config;
  config.noise.rgb_sigma = rgb_sigma;
  const size_t n = static_cast<size_t>(config.rgb_intrinsics.width) * config.rgb_intrinsics.height;
  WallCapture c{{}, std::vector<float>(n), std::vector<std::uint16_t>(n)};
  tbb::task_arena arena(2);
  CastRgbRays(config, snapshot, Pose::Identity(), 17, arena, &c.rgb, c.z.data(), c.ids.data());
  return c;
}

TEST(CastRgbRays, WallIsAlbedoTimesLambertianLight) {
  for (const double light_deg : {0.0, 60.0}) {
    const WallCapture c = LitWall(light_deg, 0.0);
    ASSERT_EQ(c.rgb.width, 640);
    ASSERT_EQ(c.rgb.height, 480);
    // 255 (ambient + (1 - ambient) cos), times the albedo, rounded
    const double light = 255.0 * (0.35 + 0.65 * std::cos(light_deg * std::numbers::pi / 180.0));
    const double albedo[3] = {0.4, 0.6, 0.2};
    for (size_t i = 0; i < c.z.size(); ++i) {
      ASSERT_NEAR(c.z[i], 2.0, 1e-5) << i;
      ASSERT_EQ(c.ids[i], 4);
      for (int k = 0; k < 3; ++k) {
        ASSERT_NEAR(c.rgb.rgb[3 * i + k], light * albedo[k], 0.5 + 1e-3) << i << ", channel " << k;
      }
    }
  }
}

TEST(CastRgbRays, SensorNoiseHasRgbSigma) {
  const WallCapture noisy = LitWall(0.0, 3.0);
  for (int k = 0; k < 3; ++k) {
    double sum = 0.0, sum2 = 0.0;
    const size_t n = noisy.rgb.rgb.size() / 3;
    for (size_t i = 0; i < n; ++i) {
      const double x = noisy.rgb.rgb[3 * i + k];
      sum += x;
      sum2 += x * x;
    }
    const double mean = sum / n;
    // the levels' rounding adds about 1/12 to the variance
    EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), std::sqrt(9.0 + 1.0 / 12.0), 0.05) << k;
  }
}

}  // namespace
}  // namespace rgbdlab::sim::kinect
