#include "slam/registration/rgbd_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "scenes/builders/furniture.hpp"
#include "scenes/scene.hpp"
#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/rgbd_frames.hpp"
#include "tests/testing/synthetic_clouds.hpp"
#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::slam {
namespace {

using testing::PoseNear;
using testing::RejectsNaming;
using testing::YamlRoundTrips;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// DepthSigmaM's numbers below are worked by hand to 0.1 micrometre
constexpr double kHandRoundingM = 1e-7;
// noiseless frames: exact depth, so the alignment ends within a few of its 0.1 mm / 0.01 degree
// stopping steps of the truth
constexpr double kNoiselessTransTolM = 0.001;
constexpr double kNoiselessRotTolDeg = 0.05;
// a target point of exact depth is its pixel's true point to double rounding [m]
constexpr double kExactPointTolM = 1e-9;
// the free direction counts as held when the estimate along it is this close to where it
// should be [m], and as free when it is this far from the truth [m]
constexpr double kHeldTolM = 0.002;
constexpr double kFreeMinErrorM = 0.05;
// the depth camera's information in a free direction is below this fraction of its information
// in a constrained one [1]
constexpr double kFreeInformationRatio = 1e-5;

constexpr double kDeg = std::numbers::pi / 180.0;

// a translation and a rotation about `axis` through the camera, in the camera frame
Pose Motion(const Eigen::Vector3d& translation_m, const Eigen::Vector3d& axis, double angle_deg) {
  return testing::MakeOffset(translation_m, axis, angle_deg, Eigen::Vector3d::Zero());
}

// --- DepthNoiseModel -----------------------------------------------------------------------------

TEST(DepthNoiseModel, DefaultsAreValid) {
  const DepthNoiseModel noise;
  EXPECT_FALSE(noise.Validate());
  EXPECT_EQ(noise.axial_a_m, 0.0012);
  EXPECT_EQ(noise.axial_b_per_m, 0.0019);
  EXPECT_EQ(noise.axial_z0_m, 0.4);
  EXPECT_EQ(noise.disparity_step_per_m, 2.894e-3);
  EXPECT_EQ(noise.pixel_sigma_px, 1.0);
}

TEST(DepthNoiseModel, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(DepthNoiseModel{.axial_a_m = 0}, "DepthNoiseModel::axial_a_m"));
  EXPECT_TRUE(
      RejectsNaming(DepthNoiseModel{.axial_b_per_m = -1e-3}, "DepthNoiseModel::axial_b_per_m"));
  EXPECT_TRUE(RejectsNaming(DepthNoiseModel{.axial_z0_m = std::numeric_limits<double>::infinity()},
                            "DepthNoiseModel::axial_z0_m"));
  EXPECT_TRUE(RejectsNaming(DepthNoiseModel{.axial_z0_m = NAN}, "DepthNoiseModel::axial_z0_m"));
  EXPECT_TRUE(RejectsNaming(DepthNoiseModel{.disparity_step_per_m = -1e-3},
                            "DepthNoiseModel::disparity_step_per_m"));
  EXPECT_TRUE(
      RejectsNaming(DepthNoiseModel{.pixel_sigma_px = 0}, "DepthNoiseModel::pixel_sigma_px"));
}

TEST(DepthNoiseModel, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(DepthNoiseModel{}));
  EXPECT_TRUE(YamlRoundTrips(DepthNoiseModel{.axial_a_m = 0.002,
                                             .axial_b_per_m = 0.003,
                                             .axial_z0_m = 0.5,
                                             .disparity_step_per_m = 0.0,
                                             .pixel_sigma_px = 0.5}));
}

TEST(DepthNoiseModel, DepthSigmaIsTheAxialSigmaAndTheQuantisationStepInQuadrature) {
  const DepthNoiseModel noise;
  // 1 m: axial 1.2 + 1.9 * 0.6^2 = 1.884 mm; quantisation 2.894e-3 * 1^2 / sqrt(12) = 0.8354 mm;
  // sqrt(1.884^2 + 0.8354^2) = 2.0609 mm
  EXPECT_NEAR(noise.DepthSigmaM(1.0), 2.0609e-3, kHandRoundingM);
  // 3 m: axial 1.2 + 1.9 * 2.6^2 = 14.044 mm; quantisation 2.894e-3 * 9 / sqrt(12) = 7.5188 mm;
  // sqrt(14.044^2 + 7.5188^2) = 15.9301 mm
  EXPECT_NEAR(noise.DepthSigmaM(3.0), 15.9301e-3, kHandRoundingM);
  // without quantisation, Nguyen's axial sigma alone; at z0 and without b, the constant a
  const DepthNoiseModel axial_only{.disparity_step_per_m = 0.0};
  EXPECT_NEAR(axial_only.DepthSigmaM(3.0), 14.044e-3, kHandRoundingM);
  EXPECT_NEAR(axial_only.DepthSigmaM(0.4), 1.2e-3, kHandRoundingM);
  const DepthNoiseModel constant{.axial_b_per_m = 0.0, .disparity_step_per_m = 0.0};
  EXPECT_NEAR(constant.DepthSigmaM(5.0), 1.2e-3, kHandRoundingM);
}

// --- RgbdAlignmentConfig -------------------------------------------------------------------------

TEST(RgbdAlignmentConfig, DefaultsAreValid) {
  const RgbdAlignmentConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.levels, 3);
  EXPECT_EQ(c.max_iterations, 15);
  EXPECT_EQ(c.gate_m, 0.05);
  EXPECT_EQ(c.huber_k, 1.345);
  EXPECT_EQ(c.feature_weight, 1.0);
}

TEST(RgbdAlignmentConfig, RejectsInvalid) {
  EXPECT_TRUE(
      RejectsNaming(RgbdAlignmentConfig{.levels = 0, .noise = {}}, "RgbdAlignmentConfig::levels"));
  EXPECT_TRUE(RejectsNaming(RgbdAlignmentConfig{.max_iterations = 0, .noise = {}},
                            "RgbdAlignmentConfig::max_iterations"));
  EXPECT_TRUE(
      RejectsNaming(RgbdAlignmentConfig{.gate_m = 0, .noise = {}}, "RgbdAlignmentConfig::gate_m"));
  EXPECT_TRUE(RejectsNaming(RgbdAlignmentConfig{.stop_translation_m = 0, .noise = {}},
                            "RgbdAlignmentConfig::stop_translation_m"));
  EXPECT_TRUE(RejectsNaming(RgbdAlignmentConfig{.stop_rotation_deg = -1, .noise = {}},
                            "RgbdAlignmentConfig::stop_rotation_deg"));
  EXPECT_TRUE(RejectsNaming(RgbdAlignmentConfig{.huber_k = 0, .noise = {}},
                            "RgbdAlignmentConfig::huber_k"));
  EXPECT_TRUE(RejectsNaming(RgbdAlignmentConfig{.feature_weight = -0.5, .noise = {}},
                            "RgbdAlignmentConfig::feature_weight"));
  EXPECT_TRUE(RejectsNaming(
      RgbdAlignmentConfig{.feature_weight = std::numeric_limits<double>::infinity(), .noise = {}},
      "RgbdAlignmentConfig::feature_weight"));
  EXPECT_TRUE(RejectsNaming(RgbdAlignmentConfig{.noise = {.pixel_sigma_px = 0}},
                            "RgbdAlignmentConfig::noise: DepthNoiseModel::pixel_sigma_px"));
}

TEST(RgbdAlignmentConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(RgbdAlignmentConfig{}));
  EXPECT_TRUE(YamlRoundTrips(RgbdAlignmentConfig{.levels = 2,
                                                 .max_iterations = 9,
                                                 .gate_m = 0.08,
                                                 .stop_translation_m = 5e-5,
                                                 .stop_rotation_deg = 0.02,
                                                 .huber_k = 2.0,
                                                 .feature_weight = 0.5,
                                                 .noise = {.axial_a_m = 0.002}}));
}

// --- AlignRgbd on noiseless Kinect frames --------------------------------------------------------

// depth frames of the noiseless Kinect (depth in the IR camera) in a scene; the world frame is
// the scene's
class NoiselessKinect {
 public:
  explicit NoiselessKinect(const scenes::Scene& scene)
      : world_(scene), kinect_(Unregistered(), world_) {}
  SensorFrame Capture(const Pose& T_world_ir) const {
    return rgbdlab::testing::CaptureSensorFrame(kinect_, T_world_ir, 0);
  }

 private:
  static sim::KinectConfig Unregistered() {
    sim::KinectConfig config = sim::KinectConfig::Noiseless();
    config.register_depth = false;
    return config;
  }
  sim::WorldModel world_;
  sim::KinectSensor kinect_;
};

// the reference frame as AlignRgbd's target: its organised cloud with normals
IcpTarget TargetOf(const SensorFrame& frame) {
  return IcpTarget(DepthToOrganizedCloud(frame), frame.intrinsics, FastIcpConfig{});
}

// the source frame's cloud, every second pixel (the odometry's filtered cloud has about as many)
PointCloud SourceOf(const SensorFrame& frame) {
  return DepthToCloud(frame, {.pixel_stride = 2});
}

// a 4 m x 3 m x 2.5 m room with a ceiling (every direction constrained), seen from near one
// corner towards the opposite one, floor and three walls in view
const NoiselessKinect& BoxRoomKinect() {
  static const NoiselessKinect kinect(
      rgbdlab::testing::SceneOf(scenes::BoxRoom({.size_m = {4.0, 3.0, 2.5}}, 1)));
  return kinect;
}

Pose BoxRoomCamera() {
  return rgbdlab::testing::LookAt({-1.0, -0.6, 1.2}, {2.0, 1.5, 0.4});
}

// the motion between the frames (T_target_source, camera frame) and the error of the guess
struct MotionCase {
  Eigen::Vector3d translation_m;
  Eigen::Vector3d axis;
  double angle_deg;
  Eigen::Vector3d guess_error_m;
  Eigen::Vector3d guess_error_axis;
  double guess_error_deg;
};

const MotionCase kMotions[] = {
    {{0.04, -0.01, 0.03}, {0.1, 1.0, 0.2}, 3.0, {0.02, 0.0, -0.015}, {1, 0, 0}, 1.5},
    {{-0.03, 0.02, -0.05}, {1.0, 0.2, -0.3}, 2.0, {-0.01, 0.02, 0.01}, {0, 1, 0.3}, 1.0},
    {{0.0, 0.0, 0.08}, {0.0, 0.3, 1.0}, 4.0, {0.03, -0.01, 0.0}, {0.2, 0, 1}, 2.0},
};

class AlignRgbdRecovers : public ::testing::TestWithParam<int> {};

TEST_P(AlignRgbdRecovers, AKnownMotionInABoxRoomFromAPerturbedGuess) {
  const MotionCase& m = kMotions[GetParam()];
  const Pose truth = Motion(m.translation_m, m.axis, m.angle_deg);
  const Pose guess = truth * Motion(m.guess_error_m, m.guess_error_axis, m.guess_error_deg);
  const SensorFrame target_frame = BoxRoomKinect().Capture(BoxRoomCamera());
  const SensorFrame source_frame = BoxRoomKinect().Capture(BoxRoomCamera() * truth);
  const PointCloud source = SourceOf(source_frame);
  ASSERT_GT(source.size(), 50000u);

  const RgbdAlignmentResult r = AlignRgbd(source, TargetOf(target_frame), guess);
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_TRUE(r.converged) << r.iterations << " iterations";
  EXPECT_TRUE(PoseNear(r.T_target_source, truth, kNoiselessTransTolM, kNoiselessRotTolDeg));
  // the guess itself was not good enough: the test can fail
  EXPECT_FALSE(PoseNear(guess, truth, kNoiselessTransTolM, kNoiselessRotTolDeg));
  // nearly every point of the source has its pair, and the planes fit to float precision
  EXPECT_GT(r.inlier_ratio, 0.9);
  EXPECT_LT(r.rmse_m, 1e-3);
  EXPECT_GT(r.correspondences, 0.9 * static_cast<double>(source.size()));
  // a closed room constrains every direction: the information is positive definite
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eigen(r.information);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Motions, AlignRgbdRecovers, ::testing::Values(0, 1, 2));

// the target lies on the surface the camera saw: on exact depth (the noiseless Kinect's depth is
// the ray's true depth) every target point is its pixel's true 3D point, at the room's creases
// too, where a target smoothed over the normals' window would leave the surface
TEST(AlignRgbd, TheTargetIsTheSurfaceSeenAcrossCreases) {
  const SensorFrame frame = BoxRoomKinect().Capture(BoxRoomCamera());
  const IcpTarget target = TargetOf(frame);
  const CameraIntrinsics& K = frame.intrinsics;
  int checked = 0;
  double max_error_m = 0.0;
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const int k = target.PointAt(u, v);
      if (k < 0) continue;
      const Eigen::Vector3d truth = BackProject(K, u, v, frame.depth.at(u, v));
      max_error_m = std::max(max_error_m, (target.points()[k] - truth).norm());
      ++checked;
    }
  }
  EXPECT_GT(checked, K.width * K.height * 8 / 10);
  EXPECT_LT(max_error_m, kExactPointTolM);
}

TEST(AlignRgbd, IsIndependentOfThreadCount) {
  const Pose truth = Motion({0.04, -0.01, 0.03}, {0.1, 1.0, 0.2}, 3.0);
  const SensorFrame target_frame = BoxRoomKinect().Capture(BoxRoomCamera());
  const PointCloud source = SourceOf(BoxRoomKinect().Capture(BoxRoomCamera() * truth));
  const IcpTarget target = TargetOf(target_frame);
  const RgbdAlignmentResult many = AlignRgbd(source, target, Pose::Identity());
  RgbdAlignmentResult one;
  tbb::task_arena(1).execute([&] { one = AlignRgbd(source, target, Pose::Identity()); });
  EXPECT_EQ(one.iterations, many.iterations);
  EXPECT_TRUE(one.T_target_source.matrix() == many.T_target_source.matrix());
  EXPECT_TRUE(one.information == many.information);
  EXPECT_EQ(one.rmse_m, many.rmse_m);
}

// --- the degenerate corridor: two walls and a floor, no end within range ------------------------

// in the camera's optical frame (x right, y down, z forward): walls at x = +-1.1 m, the floor
// 1.2 m below the camera, 60 m long, so the Kinect's 8 m range never sees an end: the dense
// term holds x, y and the three rotations, and leaves z, the corridor's axis, free
const NoiselessKinect& CorridorKinect() {
  using rgbdlab::testing::Quad;
  using rgbdlab::testing::StaticObject;
  static const NoiselessKinect kinect(rgbdlab::testing::SceneOf({
      StaticObject(1, "left_wall", Quad({-1.1f, -1.5f, -1.0f}, {0, 0, 60.0f}, {0, 2.7f, 0})),
      StaticObject(2, "right_wall", Quad({1.1f, -1.5f, -1.0f}, {0, 2.7f, 0}, {0, 0, 60.0f})),
      StaticObject(3, "floor", Quad({-1.1f, 1.2f, -1.0f}, {2.2f, 0, 0}, {0, 0, 60.0f})),
  }));
  return kinect;
}

// the source camera 10 cm further down the corridor, 2 cm aside, turned 1.5 degrees
Pose CorridorTruth() {
  return Motion({0.02, -0.01, 0.10}, {0.1, 1.0, 0.0}, 1.5);
}

struct CorridorPair {
  PointCloud source;
  IcpTarget target;
};

const CorridorPair& Corridor() {
  static const CorridorPair pair = [] {
    const SensorFrame target_frame = CorridorKinect().Capture(Pose::Identity());
    const SensorFrame source_frame = CorridorKinect().Capture(CorridorTruth());
    return CorridorPair{SourceOf(source_frame), TargetOf(target_frame)};
  }();
  return pair;
}

// the guess: the frame has not moved
const Pose kCorridorGuess = Pose::Identity();

// the error of an estimate along the corridor's axis (target camera z) [m]
double AxisError(const Pose& estimate, const Pose& expected) {
  return std::abs(estimate.translation().z() - expected.translation().z());
}

TEST(AlignRgbd, TheCorridorLeavesItsAxisFreeWithoutFeaturesOrPrior) {
  const CorridorPair& pair = Corridor();
  ASSERT_GT(pair.source.size(), 30000u);
  // the information of the dense pairs at the truth (one linearisation there): the walls and the
  // floor give next to none along z and a lot across it (what there is comes from the normals
  // where the image-normal window straddles a wall-floor corner)
  const RgbdAlignmentConfig once{.levels = 1, .max_iterations = 1, .noise = {}};
  const RgbdAlignmentResult at_truth = AlignRgbd(pair.source, pair.target, CorridorTruth(), once);
  const Matrix6d& information = at_truth.information;
  EXPECT_LT(information(5, 5), kFreeInformationRatio * information(3, 3));
  EXPECT_LT(information(5, 5), kFreeInformationRatio * information(4, 4));
  // so the alignment does not find z: it ends anywhere along the axis
  const RgbdAlignmentResult r = AlignRgbd(pair.source, pair.target, kCorridorGuess);
  EXPECT_GT(AxisError(r.T_target_source, CorridorTruth()), kFreeMinErrorM)
      << "z " << r.T_target_source.translation().z();
}

TEST(AlignRgbd, FeaturePairsHoldTheCorridorsAxis) {
  const CorridorPair& pair = Corridor();
  // a few exact correspondences (source-camera points and where the truth puts them), spread
  // over the image at 2 to 6 m
  const PointCloud feature_source = {{-0.8, 0.5, 2.0},
                                     {0.7, -0.4, 2.5},
                                     {0.3, 0.9, 3.0},
                                     {-0.5, -0.6, 4.0},
                                     {0.9, 0.2, 5.0},
                                     {-1.0, 1.0, 3.5},
                                     {1.0, 1.0, 2.2},
                                     {-0.9, -0.9, 2.8},
                                     {0.6, 0.6, 6.0},
                                     {-0.2, 0.4, 2.4}};
  const PointCloud feature_target = testing::Transformed(feature_source, CorridorTruth());
  const RgbdAlignmentResult r = AlignRgbd(
      pair.source, pair.target, kCorridorGuess, {}, &feature_source, &feature_target, nullptr);
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(PoseNear(r.T_target_source, CorridorTruth(), kHeldTolM, kNoiselessRotTolDeg));
  EXPECT_LT(AxisError(r.T_target_source, CorridorTruth()), kHeldTolM);
  // the features' information is in the result's
  EXPECT_GT(r.information(5, 5), 1000.0);

  // with feature_weight 0 they count for nothing, and the axis is free again
  const RgbdAlignmentResult ignored =
      AlignRgbd(pair.source,
                pair.target,
                kCorridorGuess,
                RgbdAlignmentConfig{.feature_weight = 0.0, .noise = {}},
                &feature_source,
                &feature_target,
                nullptr);
  EXPECT_GT(AxisError(ignored.T_target_source, CorridorTruth()), kFreeMinErrorM);
}

TEST(AlignRgbd, APriorHoldsTheCorridorsAxisAtItsMean) {
  const CorridorPair& pair = Corridor();
  // the prior (5 mm and 0.5 degrees: stiff enough that the little the corners' normals say
  // along the axis moves it by well under a millimetre) is 3 cm off the truth across the
  // corridor and 5 cm along it; the guess is 15 cm from the prior along it
  PosePrior prior;
  prior.T_target_source = CorridorTruth();
  prior.T_target_source.translation() += Eigen::Vector3d(0.03, 0.0, 0.05);
  const double sigma_rotation_rad = 0.5 * kDeg;
  const double sigma_translation_m = 0.005;
  prior.information.diagonal() << Eigen::Vector3d::Constant(
      1.0 / (sigma_rotation_rad * sigma_rotation_rad)),
      Eigen::Vector3d::Constant(1.0 / (sigma_translation_m * sigma_translation_m));

  const RgbdAlignmentResult r =
      AlignRgbd(pair.source, pair.target, kCorridorGuess, {}, nullptr, nullptr, &prior);
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_TRUE(r.converged);
  // along the axis, where only the prior speaks, the result is the prior's mean ...
  EXPECT_LT(AxisError(r.T_target_source, prior.T_target_source), kHeldTolM)
      << "z " << r.T_target_source.translation().z() << ", prior "
      << prior.T_target_source.translation().z();
  // ... and neither the guess nor the truth
  EXPECT_GT(AxisError(r.T_target_source, kCorridorGuess), kFreeMinErrorM);
  EXPECT_GT(AxisError(r.T_target_source, CorridorTruth()), 0.5 * 0.05);
  // across it the surfaces outweigh the prior by orders of magnitude: the truth
  const Eigen::Vector2d across_error =
      (r.T_target_source.translation() - CorridorTruth().translation()).head<2>();
  EXPECT_LT(across_error.norm(), kNoiselessTransTolM);
  EXPECT_LT(testing::RotationErrorDeg(r.T_target_source, CorridorTruth()), kNoiselessRotTolDeg);
  // the result's information is the data's alone (a back end adds the prior's no second time):
  // along the axis far below the prior's
  EXPECT_LT(r.information(5, 5), 0.01 / (sigma_translation_m * sigma_translation_m));
}

// --- failures and bad input ----------------------------------------------------------------------

TEST(AlignRgbd, FailsAsDataWithoutPoints) {
  const CorridorPair& pair = Corridor();
  const Pose guess = Motion({0.01, 0.0, 0.0}, {0, 1, 0}, 0.5);
  const RgbdAlignmentResult empty = AlignRgbd({}, pair.target, guess);
  EXPECT_FALSE(empty.message.empty());
  EXPECT_EQ(empty.iterations, -1);
  EXPECT_FALSE(empty.converged);
  EXPECT_TRUE(empty.T_target_source.matrix() == guess.matrix());

  // a source 20 m to the side projects outside the target image: no pairs
  const PointCloud away =
      testing::Transformed(pair.source, Pose(Eigen::Translation3d(20.0, 0.0, 0.0)));
  const RgbdAlignmentResult none = AlignRgbd(away, pair.target, Pose::Identity());
  EXPECT_FALSE(none.message.empty());
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.correspondences, 0);
}

TEST(AlignRgbd, ThrowsOnBadInput) {
  const CorridorPair& pair = Corridor();
  const PointCloud three = {{0, 0, 2}, {0.5, 0, 2}, {0, 0.5, 3}};
  const PointCloud two = {{0, 0, 2}, {0.5, 0, 2}};
  const Pose guess = Pose::Identity();
  // feature pairs of different lengths, or one side only
  EXPECT_THROW(AlignRgbd(pair.source, pair.target, guess, {}, &three, &two), std::invalid_argument);
  EXPECT_THROW(AlignRgbd(pair.source, pair.target, guess, {}, &three, nullptr),
               std::invalid_argument);
  EXPECT_THROW(AlignRgbd(pair.source, pair.target, guess, {}, nullptr, &three),
               std::invalid_argument);
  // a target without pixels (a plain cloud with a k-d tree), or with pixels but no normals
  const IcpTarget no_pixels(pair.source, FastIcpConfig{});
  EXPECT_FALSE(no_pixels.has_pixels());
  EXPECT_THROW(AlignRgbd(pair.source, no_pixels, guess), std::invalid_argument);
  const SensorFrame frame = CorridorKinect().Capture(Pose::Identity());
  const IcpTarget no_normals(DepthToPixelCloud(frame, {.pixel_stride = 4}),
                             frame.intrinsics,
                             FastIcpConfig{.metric = "point_to_point"});
  EXPECT_TRUE(no_normals.has_pixels());
  EXPECT_THROW(AlignRgbd(pair.source, no_normals, guess), std::invalid_argument);
  // an invalid config
  EXPECT_THROW(AlignRgbd(pair.source, pair.target, guess, {.levels = 0, .noise = {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rgbdlab::slam
