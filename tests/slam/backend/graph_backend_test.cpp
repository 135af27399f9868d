#include "slam/backend/graph_backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/random.hpp"
#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"
#include "tests/testing/rgbd_frames.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// the loop: kLoopKeyframes keyframes on a circle, then the revisit of keyframe 0's place, then
// kAfterKeyframes more along the circle again
constexpr int kLoopKeyframes = 32;
constexpr int kRevisit = kLoopKeyframes;
constexpr int kAfterKeyframes = 7;
constexpr int kKeyframes = kLoopKeyframes + 1 + kAfterKeyframes;
constexpr double kCircleRadiusM = 1.5;  // 29 cm and 11.25 degrees per keyframe

// the odometry's error per keyframe: a bias (it turns 0.3 degrees too far and moves 5 mm too far
// right) and seeded noise (2 mm and 0.05 degrees per axis)
constexpr double kBiasDeg = 0.3;
constexpr double kBiasM = 0.005;
constexpr double kNoiseM = 0.002;
constexpr double kNoiseDeg = 0.05;
// the sigmas that the keyframes' alignment informations claim, once the back end has scaled them
constexpr double kOdometrySigmaM = 0.01;
constexpr double kOdometrySigmaDeg = 0.5;

// the closure fixes the revisit to within its ICP's error of keyframe 0 (0.5 mm on these
// noiseless views, see loop_closure_test), and the optimisation spreads the drift over the loop
constexpr double kRevisitTolM = 0.005;
constexpr double kRevisitTolDeg = 0.1;

Pose RotationAboutY(double angle_rad) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return T;
}

// the camera turned by angle_rad about the vertical (optical y) line kCircleRadiusM to its
// right: at 2 pi it is back where it started
Pose OnTheCircle(double angle_rad) {
  const Eigen::Translation3d centre(kCircleRadiusM, 0.0, 0.0);
  return centre * RotationAboutY(angle_rad) * centre.inverse();
}

// what a back end is given, and the truth
struct Sequence {
  std::vector<Keyframe> keyframes;  // as the odometry delivers them
  std::vector<Pose> T_map_truth;    // the keyframes' true poses, map = keyframe 0's camera
};

// the keyframes of a loop through the twin-station corridor: keyframe 0 is the station A view
// and the revisit a second view of it (both simulated: features and clouds); the keyframes
// between them and after carry their odometry only. `revisit_features`: false leaves the revisit
// without features, so no loop can close
Sequence MakeSequence(bool revisit_features = true) {
  using rgbdlab::testing::CaptureSensorFrame;
  using rgbdlab::testing::StationCamera;
  const sim::WorldModel world(rgbdlab::testing::TwinStations());
  const sim::KinectSensor kinect(sim::KinectConfig::Noiseless(), world);
  const double xa = rgbdlab::testing::kStationAX;
  const Pose second_view = testing::MakeOffset(
      Eigen::Vector3d(0.06, -0.02, 0.05), Eigen::Vector3d(0.2, 1.0, 0.1), 4.0, {0, 0, 0});
  Pose T_world_first;
  Pose T_world_revisit;
  const SensorFrame first = CaptureSensorFrame(kinect, StationCamera(xa), 0, &T_world_first);
  const SensorFrame revisit =
      CaptureSensorFrame(kinect, StationCamera(xa) * second_view, kRevisit, &T_world_revisit);

  Sequence s;
  for (int i = 0; i < kKeyframes; ++i) {
    const int on_circle = i < kRevisit ? i : i - kRevisit;
    s.T_map_truth.push_back(i == kRevisit
                                ? T_world_first.inverse() * T_world_revisit
                                : OnTheCircle(2.0 * std::numbers::pi * on_circle / kLoopKeyframes));
  }
  const double scale = BackendConfig{}.information_scale;
  Rng rng(11);
  for (int i = 0; i < kKeyframes; ++i) {
    Keyframe keyframe;
    keyframe.frame_index = static_cast<std::uint64_t>(i);
    if (i == 0) {
      keyframe = rgbdlab::testing::MakeKeyframe(first);
    } else {
      if (i == kRevisit && revisit_features) keyframe = rgbdlab::testing::MakeKeyframe(revisit);
      // the measured motion: the true one, biased and noisy
      const Pose truth = s.T_map_truth[i - 1].inverse() * s.T_map_truth[i];
      const Eigen::Vector3d dt(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
      const Eigen::Vector3d dr(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
      Pose error = RotationAboutY(kBiasDeg * kDeg);
      error.translation() = Eigen::Vector3d(kBiasM, 0, 0) + kNoiseM * dt;
      error.linear() = error.linear() *
                       Eigen::AngleAxisd(kNoiseDeg * kDeg * dr.norm(), dr.normalized()).matrix();
      keyframe.T_previous_keyframe = truth * error;
      keyframe.T_map_camera = s.keyframes.back().T_map_camera * keyframe.T_previous_keyframe;
      // the alignment's information before the back end scales it
      keyframe.information =
          IsotropicInformation(kOdometrySigmaM, kOdometrySigmaDeg * kDeg) / scale;
    }
    keyframe.frame_index = static_cast<std::uint64_t>(i);
    keyframe.stamp_ns = static_cast<TimestampNs>(i) * 500'000'000;
    s.keyframes.push_back(std::move(keyframe));
  }
  return s;
}

const Sequence& Loop() {
  static const Sequence sequence = MakeSequence();
  return sequence;
}

BackendConfig LoopBackend() {
  BackendConfig config;
  config.enabled = true;
  config.loops.min_keyframe_gap = 10;
  return config;
}

// the back end's poses after feeding it the keyframes one by one (as the pipeline does) and
// Finish(), and how many optimisations had joined after each keyframe
struct BackendRun {
  std::vector<Pose> poses;
  std::vector<LoopClosure> loops;
  int optimisations = 0;
  std::vector<int> optimisations_after;  // after each AddKeyframe
};

BackendRun RunBackend(const Sequence& s, const BackendConfig& config) {
  GraphBackend backend(config);
  BackendRun run;
  std::vector<Keyframe> so_far;
  for (const Keyframe& keyframe : s.keyframes) {
    so_far.push_back(keyframe);
    backend.AddKeyframe(so_far);
    run.optimisations_after.push_back(backend.optimisations());
  }
  backend.Finish();
  run.poses = backend.poses();
  run.loops = backend.loops();
  run.optimisations = backend.optimisations();
  return run;
}

double MaxTranslationError(const std::vector<Pose>& poses, const std::vector<Pose>& truth) {
  double worst = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    worst = std::max(worst, testing::TranslationError(poses[i], truth[i]));
  }
  return worst;
}

double MaxRotationErrorDeg(const std::vector<Pose>& poses, const std::vector<Pose>& truth) {
  double worst = 0.0;
  for (size_t i = 0; i < poses.size(); ++i) {
    worst = std::max(worst, testing::RotationErrorDeg(poses[i], truth[i]));
  }
  return worst;
}

std::vector<Pose> OdometryPoses(const Sequence& s) {
  std::vector<Pose> poses;
  for (const Keyframe& keyframe : s.keyframes) poses.push_back(keyframe.T_map_camera);
  return poses;
}

// poses with the same bytes; names the first that differs
::testing::AssertionResult SamePoses(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << a.size() << " poses vs " << b.size();
  }
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(a[i].matrix().data(), b[i].matrix().data(), 16 * sizeof(double)) != 0) {
      return ::testing::AssertionFailure()
             << "pose " << i << " differs by " << testing::TranslationError(a[i], b[i]) << " m";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(GraphBackend, ClosesTheLoopAndPullsTheDriftedPosesTowardsTruth) {
  const Sequence& s = Loop();
  const std::vector<Pose> odometry = OdometryPoses(s);
  // the odometry has drifted well beyond what the test asks of the back end
  const double drift_m = testing::TranslationError(odometry[kRevisit], s.T_map_truth[kRevisit]);
  ASSERT_GT(drift_m, 0.15);
  ASSERT_LT(drift_m, LoopBackend().loops.search_radius_m);

  const BackendRun run = RunBackend(s, LoopBackend());
  ASSERT_EQ(run.poses.size(), static_cast<size_t>(kKeyframes));
  // one closure accepted, between keyframe 0 and the revisit; the others had no features
  std::vector<LoopClosure> accepted;
  for (const LoopClosure& loop : run.loops) {
    if (loop.accepted) {
      accepted.push_back(loop);
    } else {
      EXPECT_EQ(loop.verdict, "no features") << loop.from << " -> " << loop.to;
    }
  }
  ASSERT_EQ(accepted.size(), 1u);
  EXPECT_EQ(accepted[0].from, 0);
  EXPECT_EQ(accepted[0].to, kRevisit);
  EXPECT_EQ(run.optimisations, 1);

  // keyframe 0 stays the origin; the revisit sits where the closure puts it
  EXPECT_TRUE(run.poses[0].matrix() == odometry[0].matrix());
  EXPECT_TRUE(testing::PoseNear(
      run.poses[kRevisit], s.T_map_truth[kRevisit], kRevisitTolM, kRevisitTolDeg));
  // every pose moves towards the truth: the worst error at least halves, the keyframes after
  // the revisit too (chained from the optimised graph)
  const double before_m = MaxTranslationError(odometry, s.T_map_truth);
  const double after_m = MaxTranslationError(run.poses, s.T_map_truth);
  EXPECT_LT(after_m, 0.5 * before_m) << "before " << before_m << " m, after " << after_m << " m";
  const double before_deg = MaxRotationErrorDeg(odometry, s.T_map_truth);
  const double after_deg = MaxRotationErrorDeg(run.poses, s.T_map_truth);
  EXPECT_LT(after_deg, 0.5 * before_deg) << "before " << before_deg << ", after " << after_deg;
  for (int i = kRevisit + 1; i < kKeyframes; ++i) {
    EXPECT_LT(testing::TranslationError(run.poses[i], s.T_map_truth[i]),
              0.5 * testing::TranslationError(odometry[i], s.T_map_truth[i]))
        << "keyframe " << i;
  }
}

TEST(GraphBackend, WithoutARevisitKeepsTheOdometry) {
  const Sequence s = MakeSequence(false);
  const BackendRun run = RunBackend(s, LoopBackend());
  EXPECT_EQ(run.optimisations, 0);
  EXPECT_TRUE(std::none_of(
      run.loops.begin(), run.loops.end(), [](const LoopClosure& l) { return l.accepted; }));
  EXPECT_FALSE(run.loops.empty());  // candidates were tried
  // the nodes are the odometry chain (up to the chaining's rounding)
  const std::vector<Pose> odometry = OdometryPoses(s);
  for (int i = 0; i < kKeyframes; ++i) {
    EXPECT_TRUE(testing::PoseNear(run.poses[i], odometry[i], 1e-9, 1e-9)) << "keyframe " << i;
  }
}

TEST(GraphBackend, TheOptimisationJoinsAFixedNumberOfKeyframesAfterTheClosure) {
  const Sequence& s = Loop();
  for (const int after : {0, 2, 5}) {
    BackendConfig config = LoopBackend();
    config.apply_after_keyframes = after;
    const BackendRun run = RunBackend(s, config);
    for (int i = 0; i < kKeyframes; ++i) {
      // joined at the keyframe `after` keyframes past the revisit (0: the next one)
      const int expected = i >= kRevisit + std::max(after, 1) ? 1 : 0;
      EXPECT_EQ(run.optimisations_after[i], expected) << "keyframe " << i << ", after " << after;
    }
  }
}

TEST(GraphBackend, GivesTheSameBytesTwiceAndOnOneThread) {
  const Sequence& s = Loop();
  const BackendRun first = RunBackend(s, LoopBackend());
  const BackendRun second = RunBackend(s, LoopBackend());
  BackendRun one_thread;
  {
    const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    one_thread = RunBackend(s, LoopBackend());
  }
  ASSERT_EQ(first.optimisations, 1);
  EXPECT_TRUE(SamePoses(first.poses, second.poses));
  EXPECT_TRUE(SamePoses(first.poses, one_thread.poses));
  ASSERT_EQ(first.loops.size(), one_thread.loops.size());
  for (size_t k = 0; k < first.loops.size(); ++k) {
    EXPECT_TRUE(SamePoses({first.loops[k].T_from_to}, {one_thread.loops[k].T_from_to}))
        << "loop " << k;
    EXPECT_TRUE(first.loops[k].information == one_thread.loops[k].information) << "loop " << k;
  }
}

TEST(GraphBackend, AFusionEdgeMeetsTheOdometryAtTheWeightedMeanOnceFinished) {
  // three keyframes 1 m apart by the odometry (its default 5 mm, 0.2 degrees: no fit
  // information), 1.02 m apart by a second estimator with the same sigmas: no closure, so only
  // Finish() solves, and the translation residuals are linear, so the optimum is the mean, 1.01 m
  constexpr double kSigmaM = 0.005;
  const double sigma_rad = 0.2 * kDeg;
  std::vector<Keyframe> keyframes(1);
  GraphBackend backend(BackendConfig{});
  backend.AddKeyframe(keyframes);
  KeyframeMotion motion;
  motion.T_previous_keyframe.translation() = Eigen::Vector3d(0.0, 0.0, 1.02);
  motion.covariance = IsotropicInformation(kSigmaM, sigma_rad).inverse();
  for (int i = 1; i < 3; ++i) {
    Keyframe keyframe;
    keyframe.frame_index = static_cast<std::uint64_t>(i);
    keyframe.T_previous_keyframe.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
    keyframe.T_map_camera = keyframes.back().T_map_camera * keyframe.T_previous_keyframe;
    keyframes.push_back(keyframe);
    backend.AddKeyframe(keyframes, motion);
  }
  EXPECT_NEAR(backend.poses()[2].translation().z(), 2.0, 1e-12);  // the odometry until solved
  backend.Finish();
  EXPECT_EQ(backend.optimisations(), 1);
  EXPECT_NEAR(backend.poses()[1].translation().z(), 1.01, 1e-6);
  EXPECT_NEAR(backend.poses()[2].translation().z(), 2.02, 1e-6);
  EXPECT_NEAR(backend.poses()[2].translation().head<2>().norm(), 0.0, 1e-9);
  // a motion whose covariance is not positive definite gives no edge
  GraphBackend without(BackendConfig{});
  KeyframeMotion singular = motion;
  singular.covariance.setZero();
  without.AddKeyframe({keyframes[0]});
  without.AddKeyframe({keyframes[0], keyframes[1]}, singular);
  without.Finish();
  EXPECT_EQ(without.optimisations(), 0);
}

}  // namespace
}  // namespace rgbdlab::slam
