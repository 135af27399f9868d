#include "slam/registration/feature_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "core/random.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

using testing::PoseNear;
using testing::RejectsNaming;

// a box room seen from inside: back wall, floor and two side walls, each with a random-block
// texture (two scales of random grey squares) fixed to the wall, so both views see the same
struct TexturedPlane {
  Eigen::Vector3d normal;  // n . X = offset in the world frame (camera 0: z forward, y down)
  double offset;
  int axis_a;  // texture coordinates: two world axes in the plane
  int axis_b;
};

const TexturedPlane kPlanes[] = {
    {{0, 0, 1}, 3.0, 0, 1},   // back wall z = 3
    {{0, 1, 0}, 1.2, 0, 2},   // floor y = 1.2
    {{1, 0, 0}, -1.6, 1, 2},  // left wall x = -1.6
    {{1, 0, 0}, 1.6, 1, 2},   // right wall x = 1.6
};

std::uint8_t BlockValue(double a, double b, double size, int plane) {
  const auto ia =
      static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(a / size)) + (1 << 20));
  const auto ib =
      static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(b / size)) + (1 << 20));
  return static_cast<std::uint8_t>(DeriveSeed(static_cast<std::uint64_t>(plane), ia, ib) & 0xFF);
}

// ray casts the room with a pinhole camera at T_world_camera
SensorFrame Render(const Pose& T_world_camera) {
  SensorFrame frame;
  const CameraIntrinsics& K = frame.intrinsics;  // Kinect v1 defaults, 640 x 480
  frame.depth.width = frame.rgb.width = K.width;
  frame.depth.height = frame.rgb.height = K.height;
  frame.depth.depth_m.assign(static_cast<size_t>(K.width) * K.height, 0.0f);
  frame.rgb.rgb.assign(static_cast<size_t>(K.width) * K.height * 3, 0);
  const Eigen::Vector3d o = T_world_camera.translation();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      // ray with unit camera-z, so the ray parameter is the depth
      const Eigen::Vector3d d =
          T_world_camera.linear() * Eigen::Vector3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      double best = std::numeric_limits<double>::infinity();
      int hit = -1;
      for (int p = 0; p < 4; ++p) {
        const double nd = kPlanes[p].normal.dot(d);
        if (std::abs(nd) < 1e-9) continue;
        const double t = (kPlanes[p].offset - kPlanes[p].normal.dot(o)) / nd;
        if (t > 0 && t < best) {
          best = t;
          hit = p;
        }
      }
      if (hit < 0) continue;
      const Eigen::Vector3d X = o + best * d;
      const double a = X[kPlanes[hit].axis_a];
      const double b = X[kPlanes[hit].axis_b];
      const int grey = (BlockValue(a, b, 0.09, hit) + BlockValue(a, b, 0.03, hit + 10)) / 2;
      const size_t i = static_cast<size_t>(v) * K.width + u;
      frame.depth.depth_m[i] = static_cast<float>(best);
      for (int c = 0; c < 3; ++c) frame.rgb.rgb[3 * i + c] = static_cast<std::uint8_t>(grey);
    }
  }
  return frame;
}

TEST(FeatureAlignmentConfig, DefaultsAreValid) {
  EXPECT_FALSE(FeatureAlignmentConfig{}.Validate());
}

TEST(FeatureAlignmentConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.num_features = 5},
                            "FeatureAlignmentConfig::num_features"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.ratio = 0}, "FeatureAlignmentConfig::ratio"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.min_depth_m = -1},
                            "FeatureAlignmentConfig::min_depth_m"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.min_depth_m = 2, .max_depth_m = 1},
                            "FeatureAlignmentConfig::max_depth_m"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.ransac_iterations = 0},
                            "FeatureAlignmentConfig::ransac_iterations"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.inlier_threshold_m = 0},
                            "FeatureAlignmentConfig::inlier_threshold_m"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.inlier_reference_depth_m = -1},
                            "FeatureAlignmentConfig::inlier_reference_depth_m"));
  EXPECT_TRUE(RejectsNaming(FeatureAlignmentConfig{.min_inliers = 2},
                            "FeatureAlignmentConfig::min_inliers"));
}

TEST(FeatureAlignmentConfig, YamlRoundTrip) {
  EXPECT_TRUE(testing::YamlRoundTrips(
      FeatureAlignmentConfig{.num_features = 700, .ratio = 0.7, .cross_check = true, .seed = 5}));
}

class FeatureAlignment : public ::testing::TestWithParam<bool> {};

TEST_P(FeatureAlignment, RecoversKnownTransformOfATexturedPair) {
  const Pose T_world_target = Pose::Identity();
  const Pose T_world_source = testing::MakeOffset(Eigen::Vector3d(0.06, -0.02, 0.04),
                                                  Eigen::Vector3d(0.2, 1.0, 0.1),
                                                  4.0,
                                                  Eigen::Vector3d::Zero());
  const Pose truth = T_world_target.inverse() * T_world_source;
  const SensorFrame target = Render(T_world_target);
  const SensorFrame source = Render(T_world_source);

  const FeatureAlignmentResult r = AlignFeatures(source, target, {.cross_check = GetParam()});
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_GT(r.keypoints_source, 300);
  EXPECT_GT(r.inliers, 50);
  EXPECT_LT(r.inlier_rmse_m, 0.01);
  EXPECT_TRUE(PoseNear(r.T_target_source, truth, 0.01, 0.5));
  // seeded: the same answer twice
  const FeatureAlignmentResult again = AlignFeatures(source, target, {.cross_check = GetParam()});
  EXPECT_TRUE(again.T_target_source.matrix() == r.T_target_source.matrix());
}

INSTANTIATE_TEST_SUITE_P(RatioAndCrossCheck, FeatureAlignment, ::testing::Values(false, true));

TEST(AlignFeatures, FeatureSetsGiveTheFrameResultAndItsInliers) {
  const Pose truth = testing::MakeOffset(
      Eigen::Vector3d(0.05, 0.0, 0.03), Eigen::Vector3d::UnitY(), 3.0, Eigen::Vector3d::Zero());
  const SensorFrame target = Render(Pose::Identity());
  const SensorFrame source = Render(truth);
  const FeatureSet source_set = DetectFeatures(source);
  const FeatureSet target_set = DetectFeatures(target);
  EXPECT_EQ(source_set.descriptors.size(), source_set.points.size() * FeatureSet::kDescriptorBytes);

  const FeatureAlignmentResult from_sets = AlignFeatures(source_set, target_set);
  const FeatureAlignmentResult from_frames = AlignFeatures(source, target);
  ASSERT_TRUE(from_sets.success) << from_sets.message;
  EXPECT_TRUE(from_sets.T_target_source.matrix() == from_frames.T_target_source.matrix());
  EXPECT_EQ(from_sets.inliers, from_frames.inliers);
  // the inlier pairs are matches of the true transform (3 cm, grown with the square of the
  // farther depth beyond 2 m)
  ASSERT_EQ(from_sets.inlier_source.size(), static_cast<size_t>(from_sets.inliers));
  ASSERT_EQ(from_sets.inlier_target.size(), from_sets.inlier_source.size());
  const FeatureAlignmentConfig defaults;
  for (size_t i = 0; i < from_sets.inlier_source.size(); ++i) {
    const double z = std::max(from_sets.inlier_source[i].z(), from_sets.inlier_target[i].z());
    const double ratio = z / defaults.inlier_reference_depth_m;
    EXPECT_LT((truth * from_sets.inlier_source[i] - from_sets.inlier_target[i]).norm(),
              defaults.inlier_threshold_m * std::max(1.0, ratio * ratio));
  }
  // a set whose descriptors do not match its points is refused
  FeatureSet broken = source_set;
  broken.descriptors.pop_back();
  EXPECT_THROW(AlignFeatures(broken, target_set), std::invalid_argument);
}

TEST(AlignFeatures, FailsAsDataOnATexturelessImage) {
  const SensorFrame target = Render(Pose::Identity());
  SensorFrame blank = target;
  std::fill(blank.rgb.rgb.begin(), blank.rgb.rgb.end(), 128);
  const FeatureAlignmentResult r = AlignFeatures(blank, target);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.message.empty());
}

TEST(AlignFeatures, ThrowsWithoutRgb) {
  SensorFrame frame = Render(Pose::Identity());
  SensorFrame no_rgb = frame;
  no_rgb.rgb = {};
  EXPECT_THROW(AlignFeatures(no_rgb, frame), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::slam
