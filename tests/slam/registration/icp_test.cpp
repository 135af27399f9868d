#include "slam/registration/icp.hpp"

#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "scenes/scene.hpp"
#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/rigid_fit.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

using testing::PoseNear;
using testing::RejectsNaming;
using testing::YamlRoundTrips;

constexpr double kTransTolM = 0.005;    // the task's 5 mm
constexpr double kRotTolDeg = 0.2;      // the task's 0.2 degrees
constexpr double kAgreeTransM = 0.001;  // fast versus PCL
constexpr double kAgreeRotDeg = 0.05;
// 3DLM's transformation epsilon (1e-5, PCL semantics: squared translation step of 3.2 mm and a
// rotation step of 0.26 degrees) stops point-to-point ICP about 1 cm short of the optimum on this
// scene, because point-to-point steps shrink slowly; the recovery tests of point-to-point use a
// step of 0.1 mm instead. Point-to-plane reaches the optimum with the paper's value.
constexpr double kTightEpsilon = 1e-8;

// the pair under test: two independent samplings of one scene, the source moved by truth^-1
struct Pair {
  PointCloud source;
  PointCloud target;
  Pose T_target_source;
};

Pair MakePair(const Pose& T_target_source) {
  // two independent samplings of the synthetic room corner (EmulatorPair below: Kinect frames)
  const PointCloud target = testing::RoomCornerCloud(1);
  const PointCloud source_in_target = testing::RoomCornerCloud(2);
  return {
      testing::Transformed(source_in_target, T_target_source.inverse()), target, T_target_source};
}

// 10 cm and 5 degrees about the scene centre
Pose KnownOffset(int variant) {
  const Eigen::Vector3d center(1.0, 1.0, 0.7);
  const Eigen::Vector3d directions[3] = {{1, 1, 1}, {-1, 0.5, 0.2}, {0.2, -1, 0.6}};
  const Eigen::Vector3d axes[3] = {{0.3, 0.4, 0.866}, {1, -0.2, 0.1}, {0, 0.3, -1}};
  return testing::MakeOffset(0.10 * directions[variant].normalized(), axes[variant], 5.0, center);
}

TEST(IcpConfig, DefaultsAreValid) {
  const IcpConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.max_correspondence_m, 0.15);
  EXPECT_EQ(c.max_iterations, 500);
  EXPECT_EQ(c.transformation_epsilon, 1e-5);
}

TEST(IcpConfig, RejectsInvalid) {
  EXPECT_TRUE(
      RejectsNaming(IcpConfig{.max_correspondence_m = 0}, "IcpConfig::max_correspondence_m"));
  EXPECT_TRUE(RejectsNaming(IcpConfig{.max_iterations = 0}, "IcpConfig::max_iterations"));
  EXPECT_TRUE(
      RejectsNaming(IcpConfig{.transformation_epsilon = -1}, "IcpConfig::transformation_epsilon"));
  EXPECT_TRUE(RejectsNaming(IcpConfig{.euclidean_fitness_epsilon = NAN},
                            "IcpConfig::euclidean_fitness_epsilon"));
  EXPECT_TRUE(
      RejectsNaming(IcpConfig{.fitness_max_distance_m = -1}, "IcpConfig::fitness_max_distance_m"));
  EXPECT_THROW(
      AlignIcpPcl({{0, 0, 0}}, {{0, 0, 0}}, Pose::Identity(), IcpConfig{.max_iterations = 0}),
      std::invalid_argument);
}

TEST(IcpConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(IcpConfig{}));  // PCL's -DBL_MAX survives the text form
  EXPECT_TRUE(YamlRoundTrips(IcpConfig{.max_correspondence_m = 0.3,
                                       .max_iterations = 40,
                                       .transformation_epsilon = 1e-8,
                                       .euclidean_fitness_epsilon = 1e-6,
                                       .fitness_max_distance_m = 0.5}));
}

TEST(FastIcpConfig, DefaultsAreValid) {
  EXPECT_FALSE(FastIcpConfig{}.Validate());
}

TEST(FastIcpConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(FastIcpConfig{.metric = "plane"}, "FastIcpConfig::metric"));
  EXPECT_TRUE(
      RejectsNaming(FastIcpConfig{.normal_neighbors = 2}, "FastIcpConfig::normal_neighbors"));
  EXPECT_TRUE(
      RejectsNaming(FastIcpConfig{.icp = {.max_iterations = 0}}, "IcpConfig::max_iterations"));
}

TEST(FastIcpConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(FastIcpConfig{.icp = {.max_iterations = 30},
                                           .metric = "point_to_point",
                                           .normal_neighbors = 7,
                                           .association = "projective",
                                           .projective_window_px = 3}));
}

TEST(FitRigid, RecoversAnExactTransform) {
  const Pose T = KnownOffset(1);
  const PointCloud p = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}};
  EXPECT_TRUE(PoseNear(FitRigid(p, testing::Transformed(p, T)), T, 1e-12, 1e-9));
}

class IcpRecovers : public ::testing::TestWithParam<int> {};

TEST_P(IcpRecovers, PclIcpRecoversKnownOffset) {
  const Pair pair = MakePair(KnownOffset(GetParam()));
  const IcpResult r = AlignIcpPcl(
      pair.source, pair.target, Pose::Identity(), {.transformation_epsilon = kTightEpsilon});
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(PoseNear(r.T_target_source, pair.T_target_source, kTransTolM, kRotTolDeg))
      << "iterations " << r.iterations << " " << ToString(r.termination);
  EXPECT_LT(r.fitness, 1e-4);
}

TEST_P(IcpRecovers, FastIcpRecoversKnownOffsetWithBothMetrics) {
  const Pair pair = MakePair(KnownOffset(GetParam()));
  for (const std::string metric : {"point_to_point", "point_to_plane"}) {
    FastIcpConfig config{.metric = metric};
    if (metric == "point_to_point") config.icp.transformation_epsilon = kTightEpsilon;
    const IcpResult r = AlignIcpFast(pair.source, pair.target, Pose::Identity(), config);
    EXPECT_TRUE(r.converged) << metric;
    EXPECT_TRUE(PoseNear(r.T_target_source, pair.T_target_source, kTransTolM, kRotTolDeg))
        << metric << ": iterations " << r.iterations << " " << ToString(r.termination);
    EXPECT_LT(r.fitness, 1e-4);
  }
}

TEST_P(IcpRecovers, FastIcpRecoversTheInverseOffset) {
  const Pair pair = MakePair(KnownOffset(GetParam()).inverse());
  const IcpResult r = AlignIcpFast(pair.source, pair.target, Pose::Identity());
  EXPECT_TRUE(PoseNear(r.T_target_source, pair.T_target_source, kTransTolM, kRotTolDeg));
}

TEST_P(IcpRecovers, FastPointToPointReachesThePclResult) {
  const Pair pair = MakePair(KnownOffset(GetParam()));
  const IcpResult ref = AlignIcpPcl(pair.source, pair.target, Pose::Identity());
  const IcpResult fast =
      AlignIcpFast(pair.source, pair.target, Pose::Identity(), {.metric = "point_to_point"});
  EXPECT_TRUE(PoseNear(fast.T_target_source, ref.T_target_source, kAgreeTransM, kAgreeRotDeg));
  EXPECT_NEAR(fast.fitness, ref.fitness, 0.1 * ref.fitness);
  EXPECT_NEAR(fast.iterations, ref.iterations, 0.25 * ref.iterations + 2);
}

INSTANTIATE_TEST_SUITE_P(Offsets, IcpRecovers, ::testing::Values(0, 1, 2));

TEST(AlignIcpFast, IsIndependentOfThreadCount) {
  const Pair pair = MakePair(KnownOffset(0));
  const IcpTarget target(pair.target, FastIcpConfig{});
  const IcpResult many = AlignIcpFast(pair.source, target, Pose::Identity());
  IcpResult one;
  tbb::task_arena(1).execute([&] { one = AlignIcpFast(pair.source, target, Pose::Identity()); });
  EXPECT_EQ(one.iterations, many.iterations);
  EXPECT_TRUE(one.T_target_source.matrix() == many.T_target_source.matrix());
  EXPECT_EQ(one.fitness, many.fitness);
}

TEST(AlignIcpFast, FailsAsDataWhenCloudsDoNotOverlap) {
  const PointCloud target = testing::RoomCornerCloud(1, 0.05);
  const PointCloud source = testing::Transformed(target, Pose(Eigen::Translation3d(10, 0, 0)));
  for (const std::string metric : {"point_to_point", "point_to_plane"}) {
    const IcpResult r = AlignIcpFast(source, target, Pose::Identity(), {.metric = metric});
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.termination, IcpTermination::kTooFewCorrespondences);
    EXPECT_EQ(r.iterations, 0);
  }
  const IcpResult ref = AlignIcpPcl(source, target, Pose::Identity());
  EXPECT_FALSE(ref.converged);
  EXPECT_EQ(ref.termination, IcpTermination::kTooFewCorrespondences);
}

TEST(AlignIcpFast, ProjectiveAssociationAlignsTwoDepthFrames) {
  const Pose T_world_target = Pose::Identity();
  const Pose T_world_source = testing::MakeOffset(Eigen::Vector3d(0.03, -0.01, 0.02),
                                                  Eigen::Vector3d(0.1, 1.0, 0.2),
                                                  2.0,
                                                  Eigen::Vector3d::Zero());
  const Pose truth = T_world_target.inverse() * T_world_source;
  const SensorFrame target_frame = testing::RenderBoxRoomDepth(T_world_target);
  const SensorFrame source_frame = testing::RenderBoxRoomDepth(T_world_source);
  const PointCloud source = VoxelDownsample(DepthToCloud(source_frame), {});

  for (const std::string association : {"projective", "kdtree"}) {
    const FastIcpConfig config{.association = association};
    const IcpTarget target(
        DepthToPixelCloud(target_frame, {.pixel_stride = 2}), target_frame.intrinsics, config);
    const IcpResult r = AlignIcpFast(source, target, Pose::Identity(), config);
    EXPECT_TRUE(r.converged) << association;
    EXPECT_TRUE(PoseNear(r.T_target_source, truth, kTransTolM, kRotTolDeg))
        << association << ": iterations " << r.iterations << " " << ToString(r.termination);
  }
  // projective association needs the pixels
  const FastIcpConfig projective{.association = "projective"};
  EXPECT_THROW(AlignIcpFast(source, IcpTarget(source, projective), Pose::Identity(), projective),
               std::invalid_argument);
}

// --- Kinect emulator frames ---------------------------------------------------------------------

constexpr char kLabDesk[] = "scenes/lab_desk.yaml";

// a Kinect 1.3 m up in the middle of the lab, looking at its far right corner (two walls, the
// floor, a chair) 3 m away: IR optical frame (x right, y down, z forward)
Pose CornerCamera() {
  const Eigen::Vector3d eye(4.0, 0.0, 1.3);
  const Eigen::Vector3d z = (Eigen::Vector3d(6.1, -1.65, 0.5) - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose T_world_ir = Pose::Identity();
  T_world_ir.linear() << x, z.cross(x), z;
  T_world_ir.translation() = eye;
  return T_world_ir;
}

struct EmulatorFrames {
  SensorFrame target;
  SensorFrame source;
  SensorFrame target_again;  // the target's pose, other random draws
  Pose T_target_source;
};

// two frames of the Kinect (depth left in the IR camera): from the corner camera, and from 10 cm
// and 5 degrees away (camera frame: offset along `direction`, rotation about `axis` through the
// camera). `device`: the default preset (projector shadow, disparity quantisation, noise, edge
// effects), else the noiseless one (exact depth, projector shadow).
EmulatorFrames CaptureOffsetPair(const Eigen::Vector3d& direction,
                                 const Eigen::Vector3d& axis,
                                 bool device) {
  static const sim::WorldModel world(scenes::LoadScene(kLabDesk));
  sim::KinectConfig config = device ? sim::KinectConfig{} : sim::KinectConfig::Noiseless();
  config.register_depth = false;
  const sim::KinectSensor kinect(config, world);
  Pose offset = Pose::Identity();
  offset.linear() = Eigen::AngleAxisd(5.0 * std::numbers::pi / 180.0, axis.normalized()).matrix();
  offset.translation() = 0.10 * direction.normalized();
  const auto frame = [&](const Pose& T_world_ir, std::uint64_t index) {
    SensorFrame f;
    f.index = index;
    f.intrinsics = config.ir_intrinsics;
    f.depth = kinect.Capture(T_world_ir, 0, 1, index).depth;
    return f;
  };
  return {frame(CornerCamera(), 0),
          frame(CornerCamera() * offset, 1),
          frame(CornerCamera(), 2),
          offset};
}

// the offset variant and the preset
class EmulatorIcp : public ::testing::TestWithParam<std::tuple<int, bool>> {
 protected:
  void SetUp() override {
    const Eigen::Vector3d directions[3] = {{1, 0.3, 0.2}, {-0.2, 0.1, 1}, {0.3, -1, -0.5}};
    const Eigen::Vector3d axes[3] = {{0, 1, 0.1}, {0.2, -1, 0.3}, {1, 0.2, 0}};
    const auto [variant, device] = GetParam();
    frames_ = CaptureOffsetPair(directions[variant], axes[variant], device);
    // the target, and a second capture from its pose (independent noise) moved by the known
    // offset; up to 4 m, voxelised at 3 cm (3DLM's 2 cm makes PCL's ICP take a minute here)
    const DepthToCloudConfig range{.max_range_m = 4.0};
    const VoxelGridConfig voxel{.leaf_size_m = 0.03};
    pair_ = {testing::Transformed(VoxelDownsample(DepthToCloud(frames_.target_again, range), voxel),
                                  frames_.T_target_source.inverse()),
             VoxelDownsample(DepthToCloud(frames_.target, range), voxel),
             frames_.T_target_source};
  }
  EmulatorFrames frames_;
  Pair pair_;
};

// The known offset applied to a second capture from the target's pose: the clouds differ by the
// offset and by the sensor's independent noise. (Between the clouds of two different views the
// point-to-point ICPs end 10-140 mm off, even on the noiseless preset and with PCL and ours in
// agreement to 0.1 mm: what one view sees and the other does not pulls within the 0.15 m gate.
// Looking at the desk in the corner instead of the empty corner, they stop 20-40 mm off in a
// local minimum even on identical clouds. The projective test below uses the two views.)
TEST_P(EmulatorIcp, PclAndFastIcpRecoverTenCentimetresAndFiveDegrees) {
  ASSERT_GT(pair_.source.size(), 5000u);
  const IcpConfig tight{.transformation_epsilon = kTightEpsilon};
  const IcpResult pcl = AlignIcpPcl(pair_.source, pair_.target, Pose::Identity(), tight);
  EXPECT_TRUE(pcl.converged);
  EXPECT_TRUE(PoseNear(pcl.T_target_source, pair_.T_target_source, kTransTolM, kRotTolDeg))
      << "pcl: " << pcl.iterations << " iterations";
  const IcpResult p2p = AlignIcpFast(
      pair_.source, pair_.target, Pose::Identity(), {.icp = tight, .metric = "point_to_point"});
  EXPECT_TRUE(PoseNear(p2p.T_target_source, pair_.T_target_source, kTransTolM, kRotTolDeg))
      << "fast point_to_point: " << p2p.iterations << " iterations";
  const IcpResult p2plane = AlignIcpFast(pair_.source, pair_.target, Pose::Identity());
  EXPECT_TRUE(PoseNear(p2plane.T_target_source, pair_.T_target_source, kTransTolM, kRotTolDeg))
      << "fast point_to_plane: " << p2plane.iterations << " iterations";
}

// the two views: the source frame's cloud against the target frame's organised cloud
TEST_P(EmulatorIcp, ProjectiveIcpAgainstTheOrganisedTargetRecoversTheOffset) {
  const FastIcpConfig config{.association = "projective", .projective_window_px = 1};
  const IcpTarget target(DepthToOrganizedCloud(frames_.target), frames_.target.intrinsics, config);
  EXPECT_FALSE(target.has_tree());
  const PointCloud source = VoxelDownsample(DepthToCloud(frames_.source, {.max_range_m = 4.0}));
  const IcpResult r = AlignIcpFast(source, target, Pose::Identity(), config);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(PoseNear(r.T_target_source, pair_.T_target_source, kTransTolM, kRotTolDeg))
      << r.iterations << " iterations, " << ToString(r.termination);
  // an organised target has no k-d tree
  EXPECT_THROW(AlignIcpFast(source, target, Pose::Identity(), FastIcpConfig{}),
               std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(OffsetsAndPresets,
                         EmulatorIcp,
                         ::testing::Combine(::testing::Values(0, 1, 2), ::testing::Bool()));

TEST(AlignIcpFast, PointToPlaneTakesNoHugeStepOnASinglePlane) {
  // one wall: only the offset along its normal is observable
  std::vector<testing::Patch> wall = {{{0, 0, 2}, {1.5, 0, 0}, {0, 1.0, 0}}};
  const PointCloud target = testing::SamplePatches(wall, 1e4, 0.0, 0.02, 1);
  const PointCloud source = testing::Transformed(testing::SamplePatches(wall, 1e4, 0.0, 0.02, 2),
                                                 Pose(Eigen::Translation3d(0.01, 0.0, -0.05)));
  const IcpResult r = AlignIcpFast(source, target, Pose::Identity());
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.T_target_source.translation().z(), 0.05, 1e-3);
  EXPECT_LT(r.T_target_source.translation().head<2>().norm(), 0.01);
}

// AlignIcpFast skips the k-d tree search for points that cannot have come within the gate and
// bounds the others by their last match: each iteration must still use exactly the brute-force
// nearest target point within the gate of every source point
TEST(AlignIcpFast, PointToPointUsesTheExactNearestNeighbourOfEveryPoint) {
  const Pose offset = KnownOffset(1);
  const PointCloud target = testing::RoomCornerCloud(1, 0.04);
  PointCloud source_in_target = testing::RoomCornerCloud(2, 0.04);
  // points that are never matched (free space), and points just inside the gate off the walls,
  // which the offset moves beyond it on one side and ICP brings back
  for (int a = 0; a < 20; ++a) {
    for (int b = 0; b < 20; ++b) source_in_target.emplace_back(1.3 + 0.02 * a, 1.3 + 0.02 * b, 1.5);
  }
  for (const double off : {0.10, 0.12, 0.14}) {
    for (int a = 0; a < 10; ++a) {
      for (int b = 0; b < 10; ++b) {
        source_in_target.emplace_back(off, 0.3 + 0.05 * a, 0.8 + 0.08 * b);
        source_in_target.emplace_back(0.3 + 0.05 * a, off, 0.8 + 0.08 * b);
      }
    }
  }
  const PointCloud source = testing::Transformed(source_in_target, offset.inverse());
  const double gate = 0.15;
  Pose T_before = Pose::Identity();
  for (int k = 1; k <= 6; ++k) {
    const FastIcpConfig config{.icp = {.max_correspondence_m = gate, .max_iterations = k},
                               .metric = "point_to_point"};
    const IcpResult r = AlignIcpFast(source, target, Pose::Identity(), config);
    ASSERT_EQ(r.iterations, k);
    // iteration k searched from T_before, the result of k - 1 iterations
    RigidMoments moments;
    int matched = 0;
    for (const Eigen::Vector3d& s : source) {
      const Eigen::Vector3d p = T_before * s;
      int best = -1;
      double best_d2 = gate * gate;
      for (size_t j = 0; j < target.size(); ++j) {
        const double d2 = (target[j] - p).squaredNorm();
        if (d2 <= best_d2 && (best < 0 || d2 < best_d2)) {
          best = static_cast<int>(j);
          best_d2 = d2;
        }
      }
      if (best < 0) continue;
      moments.Add(p, target[static_cast<size_t>(best)]);
      ++matched;
    }
    EXPECT_EQ(r.num_correspondences, matched) << "iteration " << k;
    EXPECT_LT(matched, static_cast<int>(source.size()) - 400) << "the free-space points match";
    const Pose expected = FitRigid(moments) * T_before;
    EXPECT_TRUE(r.T_target_source.isApprox(expected, 1e-9)) << "iteration " << k;
    T_before = r.T_target_source;
  }
}

TEST(AlignIcpFast, StopsAtMaxIterationsLikePcl) {
  const Pair pair = MakePair(KnownOffset(0));
  const IcpConfig icp{.max_iterations = 3};
  const IcpResult ref = AlignIcpPcl(pair.source, pair.target, Pose::Identity(), icp);
  const IcpResult fast = AlignIcpFast(
      pair.source, pair.target, Pose::Identity(), {.icp = icp, .metric = "point_to_point"});
  EXPECT_EQ(ref.iterations, 3);
  EXPECT_EQ(fast.iterations, 3);
  EXPECT_TRUE(ref.converged);  // PCL counts the iteration cap as convergence
  EXPECT_TRUE(fast.converged);
  EXPECT_EQ(fast.termination, IcpTermination::kMaxIterations);
  EXPECT_TRUE(PoseNear(fast.T_target_source, ref.T_target_source, kAgreeTransM, kAgreeRotDeg));
}

}  // namespace
}  // namespace rgbdlab::slam
