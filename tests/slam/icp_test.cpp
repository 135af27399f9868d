#include "slam/registration/icp.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "slam/filters/voxel_grid.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/rigid_fit.hpp"
#include "tests/slam/config_testing.hpp"
#include "tests/slam/synthetic_clouds.hpp"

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
  // the one place where test clouds come from (emulator frames will replace it)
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
