#include "slam/backend/loop_closure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"
#include "slam/backend/graph_backend.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/rgbd_frames.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

using testing::PoseNear;
using testing::RejectsNaming;
using testing::YamlRoundTrips;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// a verified closure of two noiseless views ends within this of the truth (ICP on exact depth;
// the clouds are every second pixel, the ICP uses every fourth of those; it ends within 0.5 mm
// and 0.03 degrees)
constexpr double kLoopTransTolM = 0.002;
constexpr double kLoopRotTolDeg = 0.1;
// the twin station is this far along the corridor [m]
constexpr double kTwinDistanceM = rgbdlab::testing::kStationBX - rgbdlab::testing::kStationAX;

// a camera at `position` looking horizontally along yaw_deg (world z up)
Pose CameraAt(const Eigen::Vector3d& position, double yaw_deg) {
  const double yaw = yaw_deg * std::numbers::pi / 180.0;
  return rgbdlab::testing::LookAt(position,
                                  position + Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0));
}

// only the near candidates, up to `near`
LoopClosureConfig NearOnly(int near, int gap = 30) {
  LoopClosureConfig config;
  config.min_keyframe_gap = gap;
  config.max_near_candidates = near;
  config.random_candidates = 0;
  return config;
}

// --- LoopClosureConfig and BackendConfig ---------------------------------------------------------

TEST(LoopClosureConfig, DefaultsAreValid) {
  const LoopClosureConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.min_keyframe_gap, 30);
  EXPECT_EQ(c.search_radius_m, 1.5);
  EXPECT_EQ(c.max_view_angle_deg, 45.0);
  EXPECT_EQ(c.max_correction_m, 0.3);
  EXPECT_EQ(c.drift_per_m, 0.05);
  // the candidates' feature match asks for more inliers than the odometry's
  EXPECT_EQ(c.features.min_inliers, 40);
  EXPECT_GT(c.features.min_inliers, FeatureAlignmentConfig{}.min_inliers);
}

TEST(LoopClosureConfig, RejectsInvalid) {
  const auto rejects = [](auto edit, const std::string& field) {
    LoopClosureConfig config;
    edit(config);
    return RejectsNaming(config, field);
  };
  using C = LoopClosureConfig;
  EXPECT_TRUE(rejects([](C& c) { c.min_keyframe_gap = 0; }, "LoopClosureConfig::min_keyframe_gap"));
  EXPECT_TRUE(rejects([](C& c) { c.search_radius_m = -1; }, "LoopClosureConfig::search_radius_m"));
  EXPECT_TRUE(rejects([](C& c) { c.search_radius_m = NAN; }, "LoopClosureConfig::search_radius_m"));
  EXPECT_TRUE(
      rejects([](C& c) { c.max_view_angle_deg = 0; }, "LoopClosureConfig::max_view_angle_deg"));
  EXPECT_TRUE(
      rejects([](C& c) { c.max_view_angle_deg = 181; }, "LoopClosureConfig::max_view_angle_deg"));
  EXPECT_TRUE(
      rejects([](C& c) { c.max_near_candidates = -1; }, "LoopClosureConfig::max_near_candidates"));
  EXPECT_TRUE(
      rejects([](C& c) { c.random_candidates = -1; }, "LoopClosureConfig::random_candidates"));
  EXPECT_TRUE(rejects([](C& c) { c.features.min_inliers = 2; },
                      "LoopClosureConfig::features: FeatureAlignmentConfig::min_inliers"));
  EXPECT_TRUE(rejects([](C& c) { c.icp_point_stride = 0; }, "LoopClosureConfig::icp_point_stride"));
  EXPECT_TRUE(rejects([](C& c) { c.icp_gate_m = 0; }, "LoopClosureConfig::icp_gate_m"));
  EXPECT_TRUE(
      rejects([](C& c) { c.icp_max_iterations = 0; }, "LoopClosureConfig::icp_max_iterations"));
  EXPECT_TRUE(rejects([](C& c) { c.min_overlap = -0.1; }, "LoopClosureConfig::min_overlap"));
  EXPECT_TRUE(rejects([](C& c) { c.min_overlap = 1.1; }, "LoopClosureConfig::min_overlap"));
  EXPECT_TRUE(rejects([](C& c) { c.max_rmse_m = 0; }, "LoopClosureConfig::max_rmse_m"));
  EXPECT_TRUE(
      rejects([](C& c) { c.max_icp_correction_m = 0; }, "LoopClosureConfig::max_icp_correction_m"));
  EXPECT_TRUE(rejects([](C& c) { c.max_icp_correction_deg = 0; },
                      "LoopClosureConfig::max_icp_correction_deg"));
  EXPECT_TRUE(rejects([](C& c) { c.max_correction_m = 0; }, "LoopClosureConfig::max_correction_m"));
  EXPECT_TRUE(rejects([](C& c) { c.drift_per_m = -0.01; }, "LoopClosureConfig::drift_per_m"));
  EXPECT_TRUE(
      rejects([](C& c) { c.max_correction_deg = 0; }, "LoopClosureConfig::max_correction_deg"));
  EXPECT_TRUE(rejects([](C& c) { c.drift_deg_per_m = -1; }, "LoopClosureConfig::drift_deg_per_m"));
  EXPECT_TRUE(rejects([](C& c) { c.noise.axial_a_m = 0; },
                      "LoopClosureConfig::noise: DepthNoiseModel::axial_a_m"));
  // the stages check their config
  LoopClosureConfig invalid;
  invalid.icp_gate_m = 0;
  EXPECT_THROW(FindLoopCandidates(0, {Pose::Identity()}, invalid), std::invalid_argument);
}

TEST(LoopClosureConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(LoopClosureConfig{}));
  LoopClosureConfig c;
  c.min_keyframe_gap = 12;
  c.search_radius_m = 2.5;
  c.max_view_angle_deg = 60;
  c.max_near_candidates = 5;
  c.random_candidates = 4;
  c.seed = 77;
  c.features.num_features = 800;
  c.icp_point_stride = 2;
  c.icp_gate_m = 0.08;
  c.icp_max_iterations = 20;
  c.min_overlap = 0.4;
  c.max_rmse_m = 0.02;
  c.max_icp_correction_m = 0.2;
  c.max_icp_correction_deg = 8;
  c.max_correction_m = 0.5;
  c.drift_per_m = 0.02;
  c.max_correction_deg = 5;
  c.drift_deg_per_m = 0.5;
  c.noise.pixel_sigma_px = 0.7;
  EXPECT_TRUE(YamlRoundTrips(c));
}

TEST(BackendConfig, DefaultsAreValid) {
  const BackendConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_FALSE(c.enabled);
  EXPECT_FALSE(c.wheel_odometry);
  EXPECT_EQ(c.information_scale, 0.01);
  EXPECT_EQ(c.max_loop_chi2, 100.0);
  EXPECT_EQ(c.apply_after_keyframes, 5);
}

TEST(BackendConfig, RejectsInvalid) {
  const auto rejects = [](auto edit, const std::string& field) {
    BackendConfig config;
    edit(config);
    return RejectsNaming(config, field);
  };
  using C = BackendConfig;
  EXPECT_TRUE(rejects([](C& c) { c.loops.min_keyframe_gap = 0; },
                      "BackendConfig::loops: LoopClosureConfig::min_keyframe_gap"));
  EXPECT_TRUE(rejects([](C& c) { c.graph.max_iterations = 0; },
                      "BackendConfig::graph: PoseGraphConfig::max_iterations"));
  EXPECT_TRUE(rejects([](C& c) { c.information_scale = 0; }, "BackendConfig::information_scale"));
  EXPECT_TRUE(rejects([](C& c) { c.information_scale = std::numeric_limits<double>::infinity(); },
                      "BackendConfig::information_scale"));
  EXPECT_TRUE(rejects([](C& c) { c.odometry_sigma_m = 0; }, "BackendConfig::odometry_sigma_m"));
  EXPECT_TRUE(
      rejects([](C& c) { c.odometry_sigma_deg = -1; }, "BackendConfig::odometry_sigma_deg"));
  EXPECT_TRUE(rejects([](C& c) { c.occupancy.resolution_m = 0; }, "BackendConfig::occupancy"));
  EXPECT_TRUE(rejects([](C& c) { c.wheel_sigma_per_m = 0; }, "BackendConfig::wheel_sigma_per_m"));
  EXPECT_TRUE(
      rejects([](C& c) { c.wheel_sigma_deg_per_m = -1; }, "BackendConfig::wheel_sigma_deg_per_m"));
  EXPECT_TRUE(rejects([](C& c) { c.max_loop_chi2 = 0; }, "BackendConfig::max_loop_chi2"));
  EXPECT_TRUE(
      rejects([](C& c) { c.apply_after_keyframes = -1; }, "BackendConfig::apply_after_keyframes"));
  BackendConfig invalid;
  invalid.max_loop_chi2 = -1;
  EXPECT_THROW(GraphBackend backend(invalid), std::invalid_argument);
}

TEST(BackendConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(BackendConfig{}));
  BackendConfig c;
  c.enabled = true;
  c.loops.min_keyframe_gap = 10;
  c.loops.seed = 3;
  c.graph.max_iterations = 20;
  c.graph.loop_loss_scale = 0;
  c.information_scale = 0.1;
  c.wheel_odometry = true;
  c.wheel_sigma_per_m = 0.05;
  c.wheel_sigma_deg_per_m = 3;
  c.max_loop_chi2 = 30;
  c.apply_after_keyframes = 0;
  EXPECT_TRUE(YamlRoundTrips(c));
}

// --- FindLoopCandidates --------------------------------------------------------------------------

TEST(FindLoopCandidates, NoneWithinTheKeyframeGap) {
  // every keyframe at the same place, looking the same way
  const std::vector<Pose> poses(40, CameraAt({1, 2, 1}, 30));
  const LoopClosureConfig config;  // gap 30
  for (int current = 0; current < 30; ++current) {
    EXPECT_TRUE(FindLoopCandidates(current, poses, config).empty()) << "keyframe " << current;
  }
  EXPECT_EQ(FindLoopCandidates(30, poses, config), std::vector<int>{0});
  // near ones first (ties in index order), then the random ones, all at least the gap older
  const std::vector<int> candidates = FindLoopCandidates(35, poses, config);
  ASSERT_EQ(candidates.size(), 5u);  // 3 near + 2 random
  EXPECT_EQ(std::vector<int>(candidates.begin(), candidates.begin() + 3),
            (std::vector<int>{0, 1, 2}));
  for (const int k : candidates) EXPECT_LE(k, 35 - config.min_keyframe_gap);
  EXPECT_EQ(std::set<int>(candidates.begin(), candidates.end()).size(), candidates.size());
}

TEST(FindLoopCandidates, NearOnesComeNearestFirstWithinTheRadius) {
  // keyframe 40 at the origin; keyframes 0..9 at these distances along x, 10..30 100 m away,
  // 31..39 (within the gap) on top of it
  const double distances_m[10] = {1.2, 0.3, 2.0, 0.7, 1.6, 0.1, 1.45, 3.0, 0.5, 1.5};
  std::vector<Pose> poses;
  for (const double d : distances_m) poses.push_back(CameraAt({d, 0, 0}, 0));
  for (int k = 10; k <= 30; ++k) poses.push_back(CameraAt({100.0 + k, 0, 0}, 0));
  for (int k = 31; k <= 40; ++k) poses.push_back(CameraAt({0, 0, 0}, 0));
  ASSERT_EQ(poses.size(), 41u);
  // within 1.5 m, by distance: 5 (0.1), 1 (0.3), 8 (0.5), 3 (0.7), 0 (1.2), 6 (1.45), 9 (1.5)
  EXPECT_EQ(FindLoopCandidates(40, poses, NearOnly(10)), (std::vector<int>{5, 1, 8, 3, 0, 6, 9}));
  EXPECT_EQ(FindLoopCandidates(40, poses, NearOnly(3)), (std::vector<int>{5, 1, 8}));
  EXPECT_TRUE(FindLoopCandidates(40, poses, NearOnly(0)).empty());
  LoopClosureConfig wider = NearOnly(10);
  wider.search_radius_m = 2.0;
  EXPECT_EQ(FindLoopCandidates(40, poses, wider), (std::vector<int>{5, 1, 8, 3, 0, 6, 9, 4, 2}));
}

TEST(FindLoopCandidates, KeepsOnlyKeyframesThatLookTheSameWay) {
  // keyframes 0..6 where keyframe 40 is, looking along these yaws; keyframe 40 along 0
  const double yaws_deg[7] = {0, 30, 44, 46, 90, 180, -40};
  std::vector<Pose> poses;
  for (const double yaw : yaws_deg) poses.push_back(CameraAt({2, 1, 1.2}, yaw));
  while (poses.size() < 40) poses.push_back(CameraAt({50, 50, 1.2}, 0));
  poses.push_back(CameraAt({2, 1, 1.2}, 0));
  EXPECT_EQ(FindLoopCandidates(40, poses, NearOnly(10)), (std::vector<int>{0, 1, 2, 6}));
  LoopClosureConfig any = NearOnly(10);
  any.max_view_angle_deg = 180;
  EXPECT_EQ(FindLoopCandidates(40, poses, any), (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
}

TEST(FindLoopCandidates, TheRandomSampleIsSeeded) {
  // 200 keyframes along a line 10 m apart, keyframes 0..4 within a metre of keyframe 199
  std::vector<Pose> poses;
  for (int k = 0; k < 200; ++k) poses.push_back(CameraAt({10.0 * k, 0, 0}, 0));
  for (int k = 0; k < 5; ++k) poses[k] = CameraAt({1990.0 + 0.1 * (k + 1), 0, 0}, 0);
  LoopClosureConfig config;
  config.random_candidates = 5;
  const int current = 199;
  const int last_older = current - config.min_keyframe_gap;

  const std::vector<int> first = FindLoopCandidates(current, poses, config);
  ASSERT_EQ(first.size(), 8u);
  EXPECT_EQ(std::vector<int>(first.begin(), first.begin() + 3), (std::vector<int>{0, 1, 2}));
  for (const int k : first) {
    EXPECT_GE(k, 0);
    EXPECT_LE(k, last_older);
  }
  EXPECT_EQ(std::set<int>(first.begin(), first.end()).size(), first.size()) << "a repeat";
  // the same seed, the same candidates
  EXPECT_EQ(FindLoopCandidates(current, poses, config), first);
  // other seeds, or another keyframe, draw others
  int differing = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    LoopClosureConfig other = config;
    other.seed = seed;
    const std::vector<int> candidates = FindLoopCandidates(current, poses, other);
    ASSERT_EQ(candidates.size(), first.size());
    EXPECT_EQ(std::vector<int>(candidates.begin(), candidates.begin() + 3),
              (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(std::set<int>(candidates.begin(), candidates.end()).size(), candidates.size());
    differing += candidates != first ? 1 : 0;
  }
  EXPECT_GE(differing, 4);
  // the seed is mixed with the keyframe: the next keyframe draws other older ones
  LoopClosureConfig random_only = config;
  random_only.max_near_candidates = 0;
  EXPECT_NE(FindLoopCandidates(current, poses, random_only),
            FindLoopCandidates(current - 1, poses, random_only));
  // fewer keyframes than asked for: all of them, once
  std::vector<Pose> few(poses.begin(), poses.begin() + 34);
  config.random_candidates = 50;
  const std::vector<int> all = FindLoopCandidates(33, few, config);
  EXPECT_EQ(std::set<int>(all.begin(), all.end()), (std::set<int>{0, 1, 2, 3}));
  EXPECT_EQ(all.size(), 4u);
}

TEST(FindLoopCandidates, ThrowsOnAKeyframeOutOfRange) {
  const std::vector<Pose> poses(3, Pose::Identity());
  EXPECT_THROW(FindLoopCandidates(-1, poses, LoopClosureConfig{}), std::invalid_argument);
  EXPECT_THROW(FindLoopCandidates(3, poses, LoopClosureConfig{}), std::invalid_argument);
}

// --- VerifyLoop on simulated keyframes -----------------------------------------------------------

// the keyframes of the twin-station corridor (noiseless Kinect, depth registered to RGB): the
// station A view, a second view of station A, the same second view of station B 4 m further on,
// and a view of the bare wall between them; with their cameras' true poses
struct TwinKeyframes {
  Keyframe a;
  Keyframe a_again;
  Keyframe b_again;
  Keyframe bare_wall;
  Pose T_world_a;
  Pose T_world_a_again;
  Pose T_world_b_again;
};

// the second view: 8 cm and 4 degrees from the station camera (its own frame)
Pose SecondView() {
  return testing::MakeOffset(
      Eigen::Vector3d(0.06, -0.02, 0.05), Eigen::Vector3d(0.2, 1.0, 0.1), 4.0, {0, 0, 0});
}

const TwinKeyframes& Twins() {
  static const TwinKeyframes twins = [] {
    using rgbdlab::testing::CaptureSensorFrame;
    using rgbdlab::testing::MakeKeyframe;
    using rgbdlab::testing::StationCamera;
    const sim::WorldModel world(rgbdlab::testing::TwinStations());
    const sim::KinectSensor kinect(sim::KinectConfig::Noiseless(), world);
    TwinKeyframes t;
    const double xa = rgbdlab::testing::kStationAX;
    const double xb = rgbdlab::testing::kStationBX;
    t.a = MakeKeyframe(CaptureSensorFrame(kinect, StationCamera(xa), 0, &t.T_world_a));
    t.a_again = MakeKeyframe(
        CaptureSensorFrame(kinect, StationCamera(xa) * SecondView(), 1, &t.T_world_a_again));
    t.b_again = MakeKeyframe(
        CaptureSensorFrame(kinect, StationCamera(xb) * SecondView(), 2, &t.T_world_b_again));
    t.bare_wall = MakeKeyframe(CaptureSensorFrame(kinect, StationCamera(0.5 * (xa + xb)), 3));
    return t;
  }();
  return twins;
}

TEST(VerifyLoop, AcceptsTwoViewsOfOnePlaceWithTheirTrueRelativePose) {
  const TwinKeyframes& t = Twins();
  ASSERT_TRUE(t.a.features && t.a_again.features);
  ASSERT_GT(t.a.features->points.size(), 200u);
  const Pose truth = t.T_world_a.inverse() * t.T_world_a_again;
  // the odometry's estimate has drifted 5 cm and 2 degrees over 10 m
  const Pose estimate =
      truth * testing::MakeOffset(
                  Eigen::Vector3d(0.03, 0.03, -0.03), Eigen::Vector3d(0, 1, 0.2), 2.0, {0, 0, 0});
  const LoopClosure loop = VerifyLoop(t.a, t.a_again, 3, 40, estimate, 10.0, LoopClosureConfig{});
  EXPECT_TRUE(loop.accepted) << loop.verdict;
  EXPECT_EQ(loop.verdict, "accepted");
  EXPECT_EQ(loop.from, 3);
  EXPECT_EQ(loop.to, 40);
  EXPECT_TRUE(PoseNear(loop.T_from_to, truth, kLoopTransTolM, kLoopRotTolDeg));
  EXPECT_FALSE(PoseNear(estimate, truth, kLoopTransTolM, kLoopRotTolDeg));
  EXPECT_GE(loop.feature_inliers, LoopClosureConfig{}.features.min_inliers);
  EXPECT_GT(loop.overlap, 0.7);
  EXPECT_LT(loop.rmse_m, 0.002);
  // the fit pins every direction: a positive definite, symmetric information
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(loop.information);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
  EXPECT_TRUE(loop.information.isApprox(loop.information.transpose()));
}

TEST(VerifyLoop, RejectsTheTwinStationOnTheDriftBound) {
  const TwinKeyframes& t = Twins();
  // the keyframes are of the twin stations, 4 m apart, and the estimate knows it (the truth,
  // over a 4 m path)
  const Pose truth = t.T_world_a.inverse() * t.T_world_b_again;
  ASSERT_NEAR(truth.translation().norm(), kTwinDistanceM, 0.2);
  // what the two views alone say: the second view of station A
  const Pose T_aliased = t.T_world_a.inverse() * t.T_world_a_again;
  const double path_m = kTwinDistanceM;

  // the naive match: features and ICP agree on the aliased pose, fit and overlap are perfect
  LoopClosureConfig unbounded;
  unbounded.max_correction_m = 1e6;
  const LoopClosure naive = VerifyLoop(t.a, t.b_again, 0, 40, truth, path_m, unbounded);
  EXPECT_TRUE(naive.accepted) << naive.verdict;
  EXPECT_TRUE(PoseNear(naive.T_from_to, T_aliased, kLoopTransTolM, kLoopRotTolDeg));
  EXPECT_GT(testing::TranslationError(naive.T_from_to, truth), kTwinDistanceM - 0.2);

  // the bound: 0.3 m + 5 % of 4 m, far below the 4 m correction
  const LoopClosure bounded = VerifyLoop(t.a, t.b_again, 0, 40, truth, path_m, LoopClosureConfig{});
  EXPECT_FALSE(bounded.accepted);
  EXPECT_NE(bounded.verdict.find("drift bound"), std::string::npos) << bounded.verdict;
  // the same fit, refused only for the correction
  EXPECT_EQ(bounded.feature_inliers, naive.feature_inliers);
  EXPECT_EQ(bounded.overlap, naive.overlap);

  // after 80 m of path the odometry may have drifted 0.3 + 0.05 * 80 = 4.3 m: then the bound
  // cannot tell the twins apart
  EXPECT_TRUE(VerifyLoop(t.a, t.b_again, 0, 40, truth, 80.0, LoopClosureConfig{}).accepted);
}

TEST(VerifyLoop, RefusesKeyframesWithoutFeaturesOrTheirMatch) {
  const TwinKeyframes& t = Twins();
  const Pose truth = t.T_world_a.inverse() * t.T_world_a_again;
  Keyframe no_features = t.a_again;
  no_features.features.reset();
  const LoopClosure none = VerifyLoop(t.a, no_features, 0, 40, truth, 1.0, LoopClosureConfig{});
  EXPECT_FALSE(none.accepted);
  EXPECT_EQ(none.verdict, "no features");
  EXPECT_TRUE(none.T_from_to.matrix() == truth.matrix());
  // the bare wall has no texture: too few matches for the 40 inliers a loop needs
  const LoopClosure bare = VerifyLoop(t.a, t.bare_wall, 0, 40, truth, 1.0, LoopClosureConfig{});
  EXPECT_FALSE(bare.accepted);
  EXPECT_EQ(bare.verdict.rfind("features: ", 0), 0u) << bare.verdict;
  // an invalid config throws
  LoopClosureConfig invalid;
  invalid.min_overlap = 2;
  EXPECT_THROW(VerifyLoop(t.a, t.a_again, 0, 40, truth, 1.0, invalid), std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::slam
