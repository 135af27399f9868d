// Mapper3dlm on frames rendered from a tiny analytic room: the localizer prior, its correction by
// ICP, the decision wiring and the pose-source rules.

#include "slam/mapping/mapper_3dlm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

namespace rgbdlab::slam {
namespace {

using ::testing::HasSubstr;

// 3DLM's point-to-point ICP (15 cm gate) is biased by the parts of a new cloud that the last one
// did not see: about 0.5 cm on these noise-free frames, so the tolerances leave room for that
constexpr double kTransTolM = 0.015;
constexpr double kRotTolDeg = 0.3;
// SAC-IA + ICP from a prior 40 cm and 15 degrees off (measured: 1.4 cm, 0.7 degrees)
constexpr double kSacIaTransTolM = 0.05;
constexpr double kSacIaRotTolDeg = 2.0;

// an axis-aligned box [lo, hi] in the world (z up)
struct Box {
  Eigen::Vector3d lo, hi;
};

// the room (seen from inside) and the furniture (seen from outside)
const Box kRoom{{-1.0, -2.0, 0.0}, {4.0, 2.5, 2.5}};
const Box kFurniture[] = {
    {{1.5, -0.6, 0.0}, {2.1, 0.2, 0.8}},
    {{2.6, 0.8, 0.0}, {3.0, 1.6, 1.6}},
    {{0.8, -1.6, 0.0}, {1.2, -1.1, 0.4}},
};

// ray-box slab test: entry and exit distances, false when missed
bool Slabs(
    const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t0, double* t1) {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double a = (b.lo[i] - o[i]) / d[i];
    const double c = (b.hi[i] - o[i]) / d[i];
    lo = std::max(lo, std::min(a, c));
    hi = std::min(hi, std::max(a, c));
  }
  *t0 = lo;
  *t1 = hi;
  return lo <= hi;
}

// a planar motion: (x, y) and a yaw about z
Pose Planar(double x_m, double y_m, double yaw_deg) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
  return T;
}

// body pose: x forward, y left, z up, at (x, y, 1 m), yawed
Pose BodyPose(double x_m, double y_m, double yaw_deg) {
  Pose T = Planar(x_m, y_m, yaw_deg);
  T.translation().z() = 1.0;
  return T;
}

// the optical frame (z forward, x right, y down) on the body: 3DLM's T_K^R
Pose BodyCamera() {
  Pose T = Pose::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

// a noise-free 320 x 240 depth image of the room, with a colour per surface
SensorFrame Render(std::uint64_t index, const Pose& T_world_body) {
  SensorFrame frame;
  frame.index = index;
  frame.stamp_ns = static_cast<TimestampNs>(index) * 500'000'000;
  frame.intrinsics = {
      .width = 320, .height = 240, .fx = 280.0, .fy = 280.0, .cx = 159.5, .cy = 119.5};
  frame.T_body_camera = BodyCamera();
  const CameraIntrinsics& K = frame.intrinsics;
  frame.depth = {K.width, K.height, std::vector<float>(K.width * K.height, 0.0f)};
  frame.rgb = {K.width, K.height, std::vector<std::uint8_t>(3 * K.width * K.height, 90)};
  const Pose T_world_camera = T_world_body * frame.T_body_camera;
  const Eigen::Vector3d o = T_world_camera.translation();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d d_camera((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      const Eigen::Vector3d d = T_world_camera.linear() * d_camera;
      double t0, t1;
      Slabs(kRoom, o, d, &t0, &t1);
      double t = t1;  // leaving the room
      for (const Box& box : kFurniture) {
        if (Slabs(box, o, d, &t0, &t1) && t0 > 0.0) t = std::min(t, t0);
      }
      frame.depth.depth_m[v * K.width + u] = static_cast<float>(t);  // z of d_camera is 1
      frame.rgb.rgb[3 * (v * K.width + u)] = static_cast<std::uint8_t>(40 * std::floor(t));
    }
  }
  return frame;
}

// a short drive: 5 cm and 1 degree per frame (3DLM's slow test at 2 clouds/s)
std::vector<Pose> Drive(int n) {
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) poses.push_back(BodyPose(0.05 * i, 0.01 * i, 1.0 * i));
  return poses;
}

Mapper3dlmConfig FastConfig() {
  Mapper3dlmConfig config;
  config.filters.mls_enabled = false;  // keeps the test quick; MLS is the filters' test
  return config;
}

::testing::AssertionResult PoseNear(const Pose& a, const Pose& b, double trans_m, double rot_deg) {
  const Pose d = a.inverse() * b;
  const double t = d.translation().norm();
  const double r = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / std::numbers::pi;
  if (t <= trans_m && r <= rot_deg) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ by " << t << " m and " << r << " deg";
}

TEST(Mapper3dlm, AcceptsCloudsThatTheLocalizerPosesExactly) {
  Mapper3dlm mapper(FastConfig());
  const std::vector<Pose> truth = Drive(4);
  for (size_t i = 0; i < truth.size(); ++i) {
    SensorFrame frame = Render(i, truth[i]);
    frame.T_map_body_localizer = truth[i];
    const FrameStats stats = mapper.Process(frame);
    EXPECT_EQ(stats.decision, FrameDecision::kAccepted) << i;
    EXPECT_GT(stats.points_in, stats.points_used);
    if (i == 0) {
      EXPECT_EQ(stats.fitness, -1.0);  // the first cloud starts the map
    } else {
      EXPECT_GE(stats.fitness, 0.0);
      EXPECT_LT(stats.fitness, 0.01);
      EXPECT_GE(stats.iterations, 1);
    }
  }
  ASSERT_EQ(mapper.trajectory().size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_TRUE(PoseNear(
        mapper.trajectory().T_parent_body[i], truth[i] * BodyCamera(), kTransTolM, kRotTolDeg))
        << i;
  }
  EXPECT_EQ(mapper.trajectory().parent_frame, "map");
  EXPECT_GT(mapper.map().size(), 1000u);
  EXPECT_FALSE(mapper.map().Export().colors.empty());
}

TEST(Mapper3dlm, IcpMovesAnOffsetLocalizerPoseTowardsTheTruth) {
  Mapper3dlm mapper(FastConfig());
  const std::vector<Pose> truth = Drive(2);
  SensorFrame first = Render(0, truth[0]);
  first.T_map_body_localizer = truth[0];
  mapper.Process(first);
  // the localizer is 3.6 cm and 1 degree off on the second frame
  SensorFrame second = Render(1, truth[1]);
  second.T_map_body_localizer = truth[1] * Planar(0.03, -0.02, 1.0);
  const FrameStats stats = mapper.Process(second);
  EXPECT_EQ(stats.decision, FrameDecision::kAccepted);
  const Pose T_true = truth[1] * BodyCamera();
  const Pose T_prior = *second.T_map_body_localizer * BodyCamera();
  const Pose& T_estimate = mapper.trajectory().T_parent_body[1];
  const Pose prior_error = T_prior.inverse() * T_true;
  const Pose error = T_estimate.inverse() * T_true;
  EXPECT_LT(error.translation().norm(), prior_error.translation().norm());
  EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / std::numbers::pi, kRotTolDeg);
}

TEST(Mapper3dlm, SacIaRescuesACloudThatIcpAloneCannotAlign) {
  const std::vector<Pose> truth = Drive(2);
  for (const std::string registration : {"icp", "sac_ia_icp", "sac_ia_icp pcl"}) {
    Mapper3dlmConfig config = FastConfig();
    config.registration = registration.substr(0, registration.find(' '));
    if (registration.ends_with("pcl")) config.sac_ia_backend = "pcl";
    Mapper3dlm mapper(config);
    SensorFrame first = Render(0, truth[0]);
    first.T_map_body_localizer = truth[0];
    mapper.Process(first);
    // the localizer is 40 cm and 15 degrees off: beyond ICP's 15 cm gate
    SensorFrame second = Render(1, truth[1]);
    second.T_map_body_localizer = truth[1] * Planar(0.3, 0.25, 15.0);
    const FrameStats stats = mapper.Process(second);
    const Pose error = mapper.trajectory().T_parent_body[1].inverse() * (truth[1] * BodyCamera());
    std::printf("[ measured ] %s: %s fitness %.5f, error %.1f mm %.2f deg\n",
                registration.c_str(),
                ToString(stats.decision),
                stats.fitness,
                1000 * error.translation().norm(),
                Eigen::AngleAxisd(error.linear()).angle() * 180.0 / std::numbers::pi);
    if (registration == "icp") {
      EXPECT_EQ(stats.decision, FrameDecision::kRejected);
      EXPECT_GT(error.translation().norm(), 0.2);
    } else {
      EXPECT_EQ(stats.decision, FrameDecision::kAccepted);
      EXPECT_LT(stats.fitness, 0.01);
      EXPECT_LT(error.translation().norm(), kSacIaTransTolM);
      EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / std::numbers::pi,
                kSacIaRotTolDeg);
    }
  }
}

TEST(Mapper3dlm, ForcesTheFourthUnacceptableCloudAtItsPriorPose) {
  Mapper3dlmConfig config = FastConfig();
  config.decision.max_fitness = 1e-12;  // nothing registers well enough
  Mapper3dlm mapper(config);
  const std::vector<Pose> truth = Drive(6);
  std::vector<FrameDecision> decisions;
  for (size_t i = 0; i < truth.size(); ++i) {
    SensorFrame frame = Render(i, truth[i]);
    frame.T_map_body_localizer = truth[i] * Planar(0.01, 0.0, 0.0);
    decisions.push_back(mapper.Process(frame).decision);
  }
  using D = FrameDecision;
  EXPECT_EQ(decisions,
            (std::vector<D>{
                D::kAccepted, D::kRejected, D::kRejected, D::kRejected, D::kForced, D::kRejected}));
  // forced and rejected frames keep the localizer pose
  ASSERT_EQ(mapper.trajectory().size(), truth.size());
  const Pose prior4 = truth[4] * Planar(0.01, 0.0, 0.0) * BodyCamera();
  EXPECT_TRUE(mapper.trajectory().T_parent_body[4].isApprox(prior4, 1e-12));
}

TEST(Mapper3dlm, KeepsTheCloudsOfTheMapAsKeyframesForABackEnd) {
  // every second cloud unacceptable: accepted, rejected x3, forced, accepted ...
  Mapper3dlmConfig config = FastConfig();
  config.decision.max_fitness = 1e-12;
  Mapper3dlm mapper(config, FeatureAlignmentConfig{});
  Mapper3dlm without(config);
  const std::vector<Pose> truth = Drive(6);
  std::vector<FrameDecision> decisions;
  for (size_t i = 0; i < truth.size(); ++i) {
    SensorFrame frame = Render(i, truth[i]);
    frame.T_map_body_localizer = truth[i] * Planar(0.01, 0.0, 0.0);
    frame.T_odom_body = truth[i];
    decisions.push_back(mapper.Process(frame).decision);
    without.Process(frame);
  }
  EXPECT_TRUE(without.keyframes().empty());
  EXPECT_TRUE(without.frames().empty());

  // the keyframes are the clouds that entered the map (accepted and forced), chained
  const std::vector<Keyframe>& keyframes = mapper.keyframes();
  ASSERT_EQ(keyframes.size(), 2u);  // frames 0 (accepted) and 4 (forced)
  EXPECT_EQ(keyframes[0].frame_index, 0u);
  EXPECT_EQ(keyframes[1].frame_index, 4u);
  const Trajectory& trajectory = mapper.trajectory();
  EXPECT_TRUE(keyframes[1].T_map_camera.isApprox(trajectory.T_parent_body[4], 1e-12));
  EXPECT_TRUE((keyframes[0].T_map_camera * keyframes[1].T_previous_keyframe)
                  .isApprox(keyframes[1].T_map_camera, 1e-12));
  EXPECT_TRUE(keyframes[1].information.isZero());  // 3DLM's fit gives none
  for (const Keyframe& keyframe : keyframes) {
    ASSERT_TRUE(keyframe.features.has_value());
    EXPECT_FALSE(keyframe.cloud.empty());
    EXPECT_EQ(keyframe.map_points.size(), keyframe.map_colors.size());
    ASSERT_TRUE(keyframe.T_odom_camera.has_value());
  }
  EXPECT_TRUE(keyframes[1].T_odom_camera->isApprox(truth[4] * BodyCamera(), 1e-12));

  // every frame placed relative to the last keyframe at or before it, at its trajectory pose
  ASSERT_EQ(mapper.frames().size(), trajectory.size());
  const std::vector<int> keyframe_of = {0, 0, 0, 0, 1, 1};
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const FramePose& frame = mapper.frames()[i];
    EXPECT_EQ(frame.keyframe, keyframe_of[i]) << i;
    EXPECT_EQ(frame.stamp_ns, trajectory.stamps_ns[i]);
    EXPECT_TRUE(
        (keyframes[static_cast<size_t>(frame.keyframe)].T_map_camera * frame.T_keyframe_camera)
            .isApprox(trajectory.T_parent_body[i], 1e-9))
        << i;
  }
}

TEST(Mapper3dlm, FallsBackToOdometryAndOtherwiseSaysWhatIsMissing) {
  const std::vector<Pose> truth = Drive(2);
  Mapper3dlm odometry_only(FastConfig());
  for (size_t i = 0; i < truth.size(); ++i) {
    SensorFrame frame = Render(i, truth[i]);
    frame.T_odom_body = truth[i];
    EXPECT_EQ(odometry_only.Process(frame).decision, FrameDecision::kAccepted);
  }

  Mapper3dlm without_prior(FastConfig());
  try {
    without_prior.Process(Render(0, truth[0]));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 0"));
    EXPECT_THAT(e.what(), HasSubstr("localizer"));
  }

  // the source chosen by the first frame stays: a later frame without it is an error
  Mapper3dlm mixed(FastConfig());
  SensorFrame first = Render(0, truth[0]);
  first.T_map_body_localizer = truth[0];
  mixed.Process(first);
  SensorFrame second = Render(1, truth[1]);
  second.T_odom_body = truth[1];
  EXPECT_THROW(mixed.Process(second), std::runtime_error);
}

TEST(Mapper3dlm, SkipsAFrameWithoutPoints) {
  Mapper3dlm mapper(FastConfig());
  SensorFrame frame = Render(0, Drive(1)[0]);
  std::fill(frame.depth.depth_m.begin(), frame.depth.depth_m.end(), 0.0f);
  frame.T_map_body_localizer = Pose::Identity();
  const FrameStats stats = mapper.Process(frame);
  EXPECT_EQ(stats.decision, FrameDecision::kSkipped);
  EXPECT_EQ(stats.points_in, 0);
  EXPECT_TRUE(mapper.trajectory().empty());
}

TEST(Mapper3dlmConfig, DefaultsAreValidAndInvalidOnesAreNamed) {
  const Mapper3dlmConfig defaults;
  EXPECT_EQ(defaults.Validate(), std::nullopt);
  Mapper3dlmConfig config;
  config.registration = "gicp";
  ASSERT_TRUE(config.Validate().has_value());
  EXPECT_THAT(*config.Validate(), HasSubstr("Mapper3dlmConfig::registration"));
  EXPECT_THROW(Mapper3dlm{config}, std::invalid_argument);
  EXPECT_EQ(defaults.sac_ia_backend, "fast");
  Mapper3dlmConfig backend;
  backend.sac_ia_backend = "flann";
  ASSERT_TRUE(backend.Validate().has_value());
  EXPECT_THAT(*backend.Validate(), HasSubstr("Mapper3dlmConfig::sac_ia_backend"));
}

TEST(AlignSacIaIcpFast, IsDeterministicAndIndependentOfThreadCount) {
  // the rescue pair of SacIaRescuesACloudThatIcpAloneCannotAlign, in the map frame
  const std::vector<Pose> truth = Drive(2);
  const Mapper3dlmConfig config;
  const auto cloud_map = [&](const SensorFrame& frame, const Pose& T_map_body) {
    PointCloud out;
    for (const auto& p : ApplyFilterChain(DepthToCloud(frame), FastConfig().filters)) {
      out.push_back(T_map_body * frame.T_body_camera * p);
    }
    return out;
  };
  const PointCloud target = cloud_map(Render(0, truth[0]), truth[0]);
  const PointCloud source = cloud_map(Render(1, truth[1]), truth[1] * Planar(0.3, 0.25, 15.0));
  const FpfhCloud features = ComputeFpfhCloud(target, FpfhConfigOf(config.sac_ia));
  ASSERT_GT(features.points.size(), 100u);
  ASSERT_EQ(features.fpfh.size(), features.points.size());
  SacIaResult one;
  SacIaResult two;
  tbb::task_arena(1).execute(
      [&] { one = AlignSacIaIcpFast(source, target, features, config.sac_ia, config.icp); });
  tbb::task_arena(2).execute(
      [&] { two = AlignSacIaIcpFast(source, target, features, config.sac_ia, config.icp); });
  EXPECT_TRUE(one.T_target_source_initial.isApprox(two.T_target_source_initial, 0.0));
  EXPECT_TRUE(one.icp.T_target_source.isApprox(two.icp.T_target_source, 0.0));
  EXPECT_EQ(one.icp.fitness, two.icp.fitness);
  EXPECT_LT(one.icp.fitness, 0.01);
  EXPECT_GT(one.initial_fitness, 0.0);
}

}  // namespace
}  // namespace rgbdlab::slam
