#include "slam/registration/sac_ia.hpp"

#include <gtest/gtest.h>

#include "slam/mapping/sac_ia_stage.hpp"
#include "slam/registration/icp.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

using testing::PoseNear;
using testing::RejectsNaming;

TEST(SacIaConfig, DefaultsAreValid) {
  const SacIaConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.voxel_size_m, 0.06);
  EXPECT_EQ(c.normal_radius_m, 0.2);
  EXPECT_EQ(c.fpfh_radius_m, 0.3);
  EXPECT_EQ(c.min_sample_distance_m, 0.4);
  EXPECT_EQ(c.max_correspondence_m, 0.3);
  EXPECT_EQ(c.max_iterations, 1000);
}

TEST(SacIaConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.voxel_size_m = 0}, "SacIaConfig::voxel_size_m"));
  EXPECT_TRUE(
      RejectsNaming(SacIaConfig{.outliers = {.mean_k = 0}}, "StatisticalOutlierConfig::mean_k"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.normal_radius_m = 0}, "SacIaConfig::normal_radius_m"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.fpfh_radius_m = 0.1}, "SacIaConfig::fpfh_radius_m"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.min_sample_distance_m = -1},
                            "SacIaConfig::min_sample_distance_m"));
  EXPECT_TRUE(
      RejectsNaming(SacIaConfig{.max_correspondence_m = 0}, "SacIaConfig::max_correspondence_m"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.max_iterations = 0}, "SacIaConfig::max_iterations"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.num_samples = 2}, "SacIaConfig::num_samples"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.correspondence_randomness = 0},
                            "SacIaConfig::correspondence_randomness"));
  EXPECT_TRUE(
      RejectsNaming(SacIaConfig{.icp = {.max_iterations = 0}}, "IcpConfig::max_iterations"));
  EXPECT_TRUE(RejectsNaming(SacIaConfig{.icp_backend = "gicp"}, "SacIaConfig::icp_backend"));
}

TEST(SacIaConfig, YamlRoundTrip) {
  EXPECT_TRUE(testing::YamlRoundTrips(SacIaConfig{}));
  EXPECT_TRUE(testing::YamlRoundTrips(SacIaConfig{
      .voxel_size_m = 0.05, .remove_outliers = false, .seed = 42, .icp_backend = "fast"}));
}

// 30 degrees of yaw about the room's corner plus 10 cm: the far walls move by more than 1 m
Pose LargeOffset() {
  return testing::MakeOffset(
      Eigen::Vector3d(0.08, -0.06, 0.0), Eigen::Vector3d::UnitZ(), 30.0, Eigen::Vector3d::Zero());
}

// 3 cm clouds keep the test short; the features are computed at 6 cm anyway (Table B.2)
struct Pair {
  PointCloud source;
  PointCloud target;
  Pose T_target_source;
};

Pair MakePair() {
  const Pose truth = LargeOffset();
  return {testing::Transformed(testing::RoomCornerCloud(2, 0.03), truth.inverse()),
          testing::RoomCornerCloud(1, 0.03),
          truth};
}

// PCL's SAC-IA at Table B.3's 1000 iterations takes over a minute here; 200 find the basin on
// this scene (rgbdlab's SAC-IA runs the 1000 below)
SacIaConfig TestConfig() {
  SacIaConfig config;
  config.max_iterations = 200;
  config.icp.transformation_epsilon = 1e-8;  // tight step, see icp_test
  return config;
}

TEST(AlignSacIaIcp, RecoversThirtyDegreesWhereIcpAloneFails) {
  const Pair pair = MakePair();
  // ICP alone, from the identity, ends in a wrong minimum
  const IcpResult icp = AlignIcpPcl(pair.source, pair.target, Pose::Identity());
  EXPECT_FALSE(PoseNear(icp.T_target_source, pair.T_target_source, 0.05, 2.0));

  // SAC-IA gives a coarse guess inside ICP's basin, ICP finishes the job
  const SacIaResult r = AlignSacIaIcp(pair.source, pair.target, Pose::Identity(), TestConfig());
  EXPECT_GT(r.source_features, 1000);
  EXPECT_GT(r.target_features, 1000);
  EXPECT_TRUE(PoseNear(r.T_target_source_initial, pair.T_target_source, 0.3, 10.0));
  EXPECT_TRUE(PoseNear(r.icp.T_target_source, pair.T_target_source, 0.005, 0.2));
  EXPECT_TRUE(r.icp.converged);
  EXPECT_LT(r.icp.fitness, 1e-4);
}

// Table B.3's 1000 iterations, on rgbdlab's SAC-IA (the 3DLM mapper's default)
TEST(AlignSacIaIcpFast, RecoversThirtyDegreesWithTableB3Iterations) {
  const Pair pair = MakePair();
  SacIaConfig config;
  ASSERT_EQ(config.max_iterations, 1000);
  config.icp.transformation_epsilon = 1e-8;
  IcpStageConfig refine;
  refine.backend = "fast";
  refine.metric = "point_to_point";
  const FpfhCloud target_features = ComputeFpfhCloud(pair.target, FpfhConfigOf(config));
  const SacIaResult r =
      AlignSacIaIcpFast(pair.source, pair.target, target_features, config, refine);
  EXPECT_GT(r.source_features, 1000);
  EXPECT_TRUE(PoseNear(r.T_target_source_initial, pair.T_target_source, 0.3, 10.0));
  EXPECT_TRUE(PoseNear(r.icp.T_target_source, pair.T_target_source, 0.005, 0.2));
  EXPECT_TRUE(r.icp.converged);
}

TEST(AlignSacIaIcp, IsRepeatableWithTheSameSeed) {
  const Pair pair = MakePair();
  SacIaConfig config = TestConfig();
  config.max_iterations = 20;
  config.icp_backend = "fast";
  const SacIaResult a = AlignSacIaIcp(pair.source, pair.target, Pose::Identity(), config);
  const SacIaResult b = AlignSacIaIcp(pair.source, pair.target, Pose::Identity(), config);
  EXPECT_TRUE(a.T_target_source_initial.matrix() == b.T_target_source_initial.matrix());
  EXPECT_TRUE(a.icp.T_target_source.matrix() == b.icp.T_target_source.matrix());
}

}  // namespace
}  // namespace rgbdlab::slam
