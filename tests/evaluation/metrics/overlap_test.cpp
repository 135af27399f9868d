// Tests of the overlap of consecutive truth frames against geometry worked out by hand: a static
// rig, a half turn and a turn in a box, a lateral shift in front of a wall, an occluder, and the
// batched sequence against pair by pair.

#include "evaluation/metrics/overlap.hpp"

#include <atomic>
#include <cmath>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::eval {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;
// the subsampled pixel grid makes a share exact only to about one sampled column
constexpr double kShareTol = 0.01;

// TUM's registered depth camera, 640 x 480
const CameraIntrinsics kK{
    .width = 640, .height = 480, .fx = 525, .fy = 525, .cx = 319.5, .cy = 239.5};

// a camera at `position` looking along world +x turned by `yaw` about world z (z up; camera x
// right, y down, z forward)
Pose Camera(const Eigen::Vector3d& position, double yaw_rad) {
  Eigen::Matrix3d R_world_forward;
  R_world_forward.col(0) = Eigen::Vector3d(0, -1, 0);
  R_world_forward.col(1) = Eigen::Vector3d(0, 0, -1);
  R_world_forward.col(2) = Eigen::Vector3d(1, 0, 0);
  Pose T = Pose::Identity();
  T.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_world_forward;
  T.translation() = position;
  return T;
}

// noise-free depth of the inside of the box [lo, hi] seen from a camera inside it
DepthImage BoxDepth(const Pose& T_world_camera,
                    const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi) {
  DepthImage depth{
      kK.width, kK.height, std::vector<float>(static_cast<size_t>(kK.width) * kK.height)};
  const Eigen::Vector3d o = T_world_camera.translation();
  for (int v = 0; v < kK.height; ++v) {
    for (int u = 0; u < kK.width; ++u) {
      // ray with camera z = 1, so its parameter at the wall is the depth
      const Eigen::Vector3d d =
          T_world_camera.linear() * Eigen::Vector3d((u - kK.cx) / kK.fx, (v - kK.cy) / kK.fy, 1.0);
      double t_exit = INFINITY;
      for (int a = 0; a < 3; ++a) {
        if (d[a] > 0) t_exit = std::min(t_exit, (hi[a] - o[a]) / d[a]);
        if (d[a] < 0) t_exit = std::min(t_exit, (lo[a] - o[a]) / d[a]);
      }
      depth.depth_m[static_cast<size_t>(v) * kK.width + u] = static_cast<float>(t_exit);
    }
  }
  return depth;
}

DepthImage Constant(float z) {
  return {kK.width, kK.height, std::vector<float>(static_cast<size_t>(kK.width) * kK.height, z)};
}

const Eigen::Vector3d kBoxLo(-5, -5, 0);
const Eigen::Vector3d kBoxHi(5, 5, 3);
const Eigen::Vector3d kBoxCentre(0, 0, 1.5);

TEST(OverlapConfig, DefaultsAreValid) {
  EXPECT_EQ(OverlapConfig{}.Validate(), std::nullopt);
}

TEST(OverlapConfig, RejectsInvalid) {
  OverlapConfig c;
  c.pixel_stride = 0;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("OverlapConfig::pixel_stride"));
  c = {};
  c.max_depth_difference_m = 0;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("OverlapConfig::max_depth_difference_m"));
  c = {};
  c.relative_depth_difference = -0.1;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("OverlapConfig::relative_depth_difference"));
  c = {};
  c.min_depth_m = 0;
  EXPECT_THAT(c.Validate().value_or(""), HasSubstr("OverlapConfig::min_depth_m"));
  EXPECT_THROW(CloudOverlap(Constant(1), Pose::Identity(), Constant(1), Pose::Identity(), kK, c),
               std::invalid_argument);
}

TEST(OverlapConfig, YamlRoundTrip) {
  const OverlapConfig c{.pixel_stride = 2,
                        .max_depth_difference_m = 0.05,
                        .relative_depth_difference = 0.02,
                        .min_depth_m = 0.1};
  OverlapConfig read;
  ReadConfig(ParseYaml(SaveYaml(c), "test"), "test", &read);
  EXPECT_EQ(read.pixel_stride, c.pixel_stride);
  EXPECT_EQ(read.max_depth_difference_m, c.max_depth_difference_m);
  EXPECT_EQ(read.relative_depth_difference, c.relative_depth_difference);
  EXPECT_EQ(read.min_depth_m, c.min_depth_m);
}

TEST(CloudOverlap, StaticRigOverlapsFully) {
  const Pose T = Camera(kBoxCentre, 0.3);
  const DepthImage depth = BoxDepth(T, kBoxLo, kBoxHi);
  EXPECT_DOUBLE_EQ(CloudOverlap(depth, T, depth, T, kK), 1.0);
}

TEST(CloudOverlap, HalfTurnInABoxHasNoOverlap) {
  const Pose T_prev = Camera(kBoxCentre, 0.0);
  const Pose T = Camera(kBoxCentre, 180 * kDeg);
  EXPECT_EQ(
      CloudOverlap(BoxDepth(T, kBoxLo, kBoxHi), T, BoxDepth(T_prev, kBoxLo, kBoxHi), T_prev, kK),
      0.0);
}

TEST(CloudOverlap, LateralShiftInFrontOfAWallLosesTheShiftedColumns) {
  // a wall 2 m ahead, the camera 0.5 m to the right of the previous one: the columns within
  // fx s / d = 131 px of the right edge see wall the previous frame did not
  constexpr double kWallM = 2.0;
  constexpr double kShiftM = 0.5;
  const Pose T_prev = Pose::Identity();
  Pose T = Pose::Identity();
  T.translation().x() = kShiftM;
  const double expected = 1.0 - kK.fx * kShiftM / (kWallM * kK.width);
  EXPECT_NEAR(CloudOverlap(Constant(kWallM), T, Constant(kWallM), T_prev, kK), expected, kShareTol);
  // and the other way round the same share
  EXPECT_NEAR(CloudOverlap(Constant(kWallM), T_prev, Constant(kWallM), T, kK), expected, kShareTol);
}

TEST(CloudOverlap, MovingForwardKeepsEverythingInViewAndBackwardLosesTheBorder) {
  // towards a wall 3 m ahead by 1 m: everything now seen was seen; backwards from 2 m to 3 m,
  // only the middle (2/3 of each side) was
  const Pose T_far = Pose::Identity();
  Pose T_near = Pose::Identity();
  T_near.translation().z() = 1.0;
  EXPECT_DOUBLE_EQ(CloudOverlap(Constant(2), T_near, Constant(3), T_far, kK), 1.0);
  EXPECT_NEAR(
      CloudOverlap(Constant(3), T_far, Constant(2), T_near, kK), (2.0 / 3) * (2.0 / 3), kShareTol);
}

TEST(CloudOverlap, TurnInABoxKeepsTheRaysThatStayInTheFieldOfView) {
  // a turn of 20 deg about the vertical (paper 001 Table 5.3: 20 deg at 1 fps) inside a box:
  // every ray that stays in the previous field of view hits the same wall point
  const double yaw = 20 * kDeg;
  const Pose T_prev = Camera(kBoxCentre, 0.0);
  const Pose T = Camera(kBoxCentre, yaw);
  const OverlapConfig config;
  long inside = 0;
  long all = 0;
  const Eigen::Matrix3d R_prev_camera = (T_prev.inverse() * T).linear();
  for (int v = 0; v < kK.height; v += config.pixel_stride) {
    for (int u = 0; u < kK.width; u += config.pixel_stride) {
      const Eigen::Vector3d r =
          R_prev_camera * Eigen::Vector3d((u - kK.cx) / kK.fx, (v - kK.cy) / kK.fy, 1);
      ++all;
      if (r.z() <= 0) continue;
      const double u_prev = kK.fx * r.x() / r.z() + kK.cx;
      const double v_prev = kK.fy * r.y() / r.z() + kK.cy;
      inside +=
          u_prev > -0.5 && u_prev < kK.width - 0.5 && v_prev > -0.5 && v_prev < kK.height - 0.5;
    }
  }
  const double overlap =
      CloudOverlap(BoxDepth(T, kBoxLo, kBoxHi), T, BoxDepth(T_prev, kBoxLo, kBoxHi), T_prev, kK);
  EXPECT_NEAR(overlap, static_cast<double>(inside) / all, 0.002);
  // the paper's estimate of the overlapped width, (tan 29 + tan(29 - 20)) / (2 tan 29), for a
  // 58 deg field of view (this camera's is 62.7 deg)
  const double half_fov = std::atan(kK.width / (2 * kK.fx));
  EXPECT_NEAR(
      overlap, (std::tan(half_fov) + std::tan(half_fov - yaw)) / (2 * std::tan(half_fov)), 0.03);
}

TEST(CloudOverlap, OccludedPixelsDoNotOverlap) {
  // same pose; the previous frame has something 1 m in front of the 2 m wall over rows and
  // columns [98, 202): the sampled pixels behind it (26 x 26 of 160 x 120) are hidden
  const DepthImage current = Constant(2.0f);
  DepthImage prev = Constant(2.0f);
  for (int v = 98; v < 202; ++v) {
    for (int u = 98; u < 202; ++u) prev.depth_m[static_cast<size_t>(v) * kK.width + u] = 1.0f;
  }
  EXPECT_DOUBLE_EQ(CloudOverlap(current, Pose::Identity(), prev, Pose::Identity(), kK),
                   1.0 - 26.0 * 26.0 / (160.0 * 120.0));
  // and where the previous frame has no depth at all, nothing overlaps
  EXPECT_EQ(CloudOverlap(current, Pose::Identity(), Constant(0), Pose::Identity(), kK), 0.0);
}

TEST(CloudOverlap, DepthWithinTheToleranceAgrees) {
  // 2 m against 2.03 m: inside 0.02 + 0.01 * 2 = 0.04 m; against 2.05 m: outside
  EXPECT_DOUBLE_EQ(
      CloudOverlap(Constant(2.03f), Pose::Identity(), Constant(2.0f), Pose::Identity(), kK), 1.0);
  EXPECT_EQ(CloudOverlap(Constant(2.05f), Pose::Identity(), Constant(2.0f), Pose::Identity(), kK),
            0.0);
}

TEST(CloudOverlap, NoValidPixelIsNaNAndWrongSizesThrow) {
  EXPECT_TRUE(
      std::isnan(CloudOverlap(Constant(0), Pose::Identity(), Constant(2), Pose::Identity(), kK)));
  DepthImage small{4, 3, std::vector<float>(12, 1.0f)};
  EXPECT_THROW(CloudOverlap(small, Pose::Identity(), Constant(2), Pose::Identity(), kK),
               std::invalid_argument);
}

TEST(SummarizeOverlaps, LeavesOutNaNsAndIsNaNWithoutPairs) {
  const OverlapStats s = SummarizeOverlaps({0.5, NAN, 1.0, 0.75});
  EXPECT_EQ(s.pairs, 3);
  EXPECT_DOUBLE_EQ(s.mean, 0.75);
  EXPECT_DOUBLE_EQ(s.min, 0.5);
  EXPECT_DOUBLE_EQ(s.median, 0.75);
  EXPECT_DOUBLE_EQ(s.max, 1.0);
  EXPECT_EQ(s.values.size(), 4u);
  const OverlapStats none = SummarizeOverlaps({});
  EXPECT_EQ(none.pairs, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(SequenceOverlap, BatchedSequenceEqualsPairByPair) {
  // 40 frames turning 3 deg each (over the 32-frame batch boundary), each loaded once
  std::vector<Pose> poses;
  for (int i = 0; i < 40; ++i)
    poses.push_back(Camera(kBoxCentre + Eigen::Vector3d(0.02 * i, 0, 0), 3 * kDeg * i));
  std::vector<std::atomic<int>> loads(poses.size());
  const auto load = [&](size_t i) {
    ++loads[i];
    return BoxDepth(poses[i], kBoxLo, kBoxHi);
  };
  const OverlapStats s = SequenceOverlap(poses, load, kK);
  ASSERT_EQ(s.values.size(), poses.size() - 1);
  EXPECT_EQ(s.pairs, 39);
  for (size_t i = 1; i < poses.size(); ++i) {
    EXPECT_EQ(s.values[i - 1],
              CloudOverlap(BoxDepth(poses[i], kBoxLo, kBoxHi),
                           poses[i],
                           BoxDepth(poses[i - 1], kBoxLo, kBoxHi),
                           poses[i - 1],
                           kK))
        << "pair " << i;
    EXPECT_GT(s.values[i - 1], 0.85) << "pair " << i;
  }
  for (size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(loads[i].load(), 1) << "frame " << i;
  EXPECT_EQ(SequenceOverlap({poses[0]}, load, kK).pairs, 0);
  EXPECT_EQ(SequenceOverlap({}, load, kK).pairs, 0);
}

}  // namespace
}  // namespace rgbdlab::eval
