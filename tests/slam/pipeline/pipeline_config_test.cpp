// PipelineConfig and its nested stage configs: defaults, invalid values, YAML round trip, the
// shipped configs in slam/configs/.

#include <filesystem>
#include <string>
#include <tuple>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_io.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::slam {
namespace {

using ::testing::HasSubstr;

// the message Validate() gives after one YAML override of the defaults
std::string ErrorAfter(const std::string& assignment) {
  YAML::Node root(YAML::NodeType::Map);
  ApplyOverride(&root, assignment);
  PipelineConfig config;
  try {
    ReadConfig(root, "test.yaml", &config);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(PipelineConfig, DefaultsAreValid) {
  const PipelineConfig config;
  EXPECT_EQ(config.Validate(), std::nullopt);
  EXPECT_EQ(config.type, "rgbd_icp");
  // paper defaults where the papers give them
  const Mapper3dlmConfig& m = config.mapper_3dlm;
  EXPECT_EQ(m.filters.pass_through.axis, "z");  // 3DLM Table B.1
  EXPECT_EQ(m.filters.pass_through.max_m, 6.0);
  EXPECT_EQ(m.filters.voxel_grid.leaf_size_m, 0.02);
  EXPECT_EQ(m.filters.outlier_removal.mean_k, 50);
  EXPECT_EQ(m.filters.outlier_removal.stddev_mul, 1.0);
  EXPECT_TRUE(m.filters.mls_enabled);
  EXPECT_EQ(m.filters.max_points, 50000);           // 3DLM 4.1.5
  EXPECT_EQ(m.icp.icp.max_correspondence_m, 0.15);  // 3DLM Table B.4
  EXPECT_EQ(m.icp.icp.max_iterations, 500);
  EXPECT_EQ(m.icp.icp.transformation_epsilon, 1e-5);
  EXPECT_EQ(m.icp.backend, "fast");  // PCL's semantics, rgbdlab's implementation
  EXPECT_EQ(m.icp.metric, "point_to_point");
  EXPECT_EQ(m.registration, "icp");
  EXPECT_EQ(m.decision.max_fitness, 0.01);  // 3DLM Table B.5
  EXPECT_EQ(m.map.voxel_size_m, 0.02);
  const RgbdIcpConfig& r = config.rgbd_icp;
  EXPECT_EQ(r.input_filter, "bionic");
  EXPECT_EQ(r.bionic.beta_m, 4.096);  // paper 000 eq. (4)
  EXPECT_TRUE(r.features_enabled);
  EXPECT_EQ(r.icp.association, "projective");
  EXPECT_EQ(r.alignment.gate_m, 0.05);
  EXPECT_EQ(r.alignment.noise.disparity_step_per_m, 2.894e-3);  // the Kinect's 1/8 px step
  EXPECT_FALSE(config.backend.enabled);
  EXPECT_NO_THROW(Pipeline{config});
}

TEST(PipelineConfig, RejectsInvalid) {
  EXPECT_THAT(ErrorAfter("type=orb_slam"), HasSubstr("PipelineConfig::type"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.input_filter=median"), HasSubstr("RgbdIcpConfig::input_filter"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.keyframe_translation_m=-1"),
              HasSubstr("keyframe_translation_m"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.keyframe_rotation_deg=-1"), HasSubstr("keyframe_rotation_deg"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.icp.backend=gicp"), HasSubstr("IcpStageConfig::backend"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.icp.metric=plane"), HasSubstr("metric"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.random.ratio=2"), HasSubstr("RgbdIcpConfig::random"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.keyframe_min_inlier_ratio=2"),
              HasSubstr("keyframe_min_inlier_ratio"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.motion_prior_translation_m=0"),
              HasSubstr("motion_prior_translation_m"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.motion_prior_rotation_deg=-1"),
              HasSubstr("motion_prior_rotation_deg"));
  EXPECT_THAT(ErrorAfter("rgbd_icp.alignment.levels=0"), HasSubstr("RgbdIcpConfig::alignment"));
  EXPECT_THAT(ErrorAfter("backend.information_scale=0"), HasSubstr("PipelineConfig::backend"));
  EXPECT_THAT(ErrorAfter("backend.loops.min_keyframe_gap=0"), HasSubstr("min_keyframe_gap"));
  EXPECT_THAT(ErrorAfter("fusion.ekf.visual_position_sigma_m=0"),
              HasSubstr("PipelineConfig::fusion"));
  // the EKF beside the back end: without vision (the graph's own edges) and without the graph's
  // raw wheel edges (the EKF's), so that nothing counts twice
  PipelineConfig fusion_with_backend;
  fusion_with_backend.fusion.enabled = true;
  fusion_with_backend.backend.enabled = true;
  ASSERT_TRUE(fusion_with_backend.Validate().has_value());
  EXPECT_THAT(*fusion_with_backend.Validate(), HasSubstr("PipelineConfig::fusion: visual"));
  fusion_with_backend.fusion.visual = false;
  EXPECT_EQ(fusion_with_backend.Validate(), std::nullopt);
  fusion_with_backend.backend.wheel_odometry = true;
  ASSERT_TRUE(fusion_with_backend.Validate().has_value());
  EXPECT_THAT(*fusion_with_backend.Validate(),
              HasSubstr("PipelineConfig::backend: wheel_odometry"));
  PipelineConfig fusion_under_3dlm;  // the EKF's prediction as 3DLM's prior
  fusion_under_3dlm.type = "3dlm";
  fusion_under_3dlm.fusion.enabled = true;
  EXPECT_EQ(fusion_under_3dlm.Validate(), std::nullopt);
  fusion_under_3dlm.backend.enabled = true;
  fusion_under_3dlm.fusion.visual = false;
  EXPECT_EQ(fusion_under_3dlm.Validate(), std::nullopt);
  PipelineConfig backend_under_3dlm;  // the back end over 3DLM's clouds is an option
  backend_under_3dlm.type = "3dlm";
  backend_under_3dlm.backend.enabled = true;
  EXPECT_EQ(backend_under_3dlm.Validate(), std::nullopt);
  EXPECT_THAT(ErrorAfter("mapper_3dlm.registration=ndt"),
              HasSubstr("Mapper3dlmConfig::registration"));
  EXPECT_THAT(ErrorAfter("mapper_3dlm.decision.max_fitness=0"), HasSubstr("max_fitness"));
  EXPECT_THAT(ErrorAfter("mapper_3dlm.filters.max_points=-1"), HasSubstr("max_points"));
  EXPECT_THAT(ErrorAfter("mapper_3dlm.map.voxel_size_m=0"), HasSubstr("voxel_size_m"));
  EXPECT_THAT(ErrorAfter("mapper_3dlm.icp.max_iterations=0"), HasSubstr("max_iterations"));
  EXPECT_THAT(ErrorAfter("mapper_3dlm.tilt_offset_deg=.nan"), HasSubstr("tilt_offset_deg"));
  // a typo is an error that names the key
  EXPECT_THAT(ErrorAfter("mapper_3dlm.icp.max_iteration=5"), HasSubstr("max_iteration"));
  PipelineConfig bad;
  bad.type = "none";
  EXPECT_THROW(Pipeline{bad}, std::invalid_argument);
}

TEST(PipelineConfig, YamlRoundTrip) {
  PipelineConfig config;
  config.type = "3dlm";
  config.mapper_3dlm.registration = "sac_ia_icp";
  config.mapper_3dlm.filters.mls_enabled = false;
  config.mapper_3dlm.icp.icp.max_iterations = 77;
  config.mapper_3dlm.tilt_offset_deg = -6.0;
  config.rgbd_icp.input_filter = "random";
  config.rgbd_icp.random.seed = 12;
  const std::string text = SaveYaml(config);
  PipelineConfig back;
  ReadConfig(ParseYaml(text, "round trip"), "round trip", &back);
  EXPECT_EQ(SaveYaml(back), text);
  EXPECT_EQ(back.type, "3dlm");
  EXPECT_EQ(back.mapper_3dlm.registration, "sac_ia_icp");
  EXPECT_FALSE(back.mapper_3dlm.filters.mls_enabled);
  EXPECT_EQ(back.mapper_3dlm.icp.icp.max_iterations, 77);
  EXPECT_EQ(back.mapper_3dlm.tilt_offset_deg, -6.0);
  EXPECT_EQ(back.rgbd_icp.random.seed, 12u);
  // the ICP gates sit flat beside the backend
  EXPECT_THAT(text, HasSubstr("backend: fast\n    max_correspondence_m: 0.15\n"));
}

TEST(PipelineConfig, LoadsEveryShippedConfig) {
  const std::pair<const char*, const char*> shipped[] = {
      {"slam/configs/rgbd_icp_raw.yaml", "none"},
      {"slam/configs/rgbd_icp_random.yaml", "random"},
      {"slam/configs/rgbd_icp_bionic.yaml", "bionic"},
      {"slam/configs/rgbd_slam_raw.yaml", "none"},
      {"slam/configs/rgbd_slam_random.yaml", "random"},
      {"slam/configs/rgbd_slam_bionic.yaml", "bionic"},
  };
  for (const auto& [path, filter] : shipped) {
    const auto config = LoadYaml<PipelineConfig>(path);
    EXPECT_EQ(config.type, "rgbd_icp") << path;
    EXPECT_EQ(config.rgbd_icp.input_filter, filter) << path;
    EXPECT_EQ(config.backend.enabled, std::string(path).find("rgbd_slam") != std::string::npos)
        << path;
  }
  // paper 003: which measurements each ekf pipeline applies
  const std::tuple<const char*, bool, bool> ekf[] = {
      {"slam/configs/ekf_odometry.yaml", true, false},
      {"slam/configs/ekf_vo.yaml", false, true},
      {"slam/configs/ekf_fused.yaml", true, true},
  };
  for (const auto& [path, wheels, vision] : ekf) {
    const auto config = LoadYaml<PipelineConfig>(path);
    EXPECT_TRUE(config.fusion.enabled) << path;
    EXPECT_EQ(config.fusion.wheel_odometry, wheels) << path;
    EXPECT_EQ(config.fusion.visual, vision) << path;
    EXPECT_FALSE(config.fusion.accelerometer) << path;  // beyond the paper: an option
    EXPECT_FALSE(config.backend.enabled) << path;
    EXPECT_NO_THROW(Pipeline{config}) << path;
  }
  // the EKF as a prior: of 3DLM's ICP, and beside the back end's graph
  const auto icp_ekf = LoadYaml<PipelineConfig>("slam/configs/3dlm_icp_ekf.yaml");
  EXPECT_EQ(icp_ekf.type, "3dlm");
  EXPECT_TRUE(icp_ekf.fusion.enabled && icp_ekf.fusion.wheel_odometry);
  EXPECT_TRUE(icp_ekf.fusion.accelerometer);
  EXPECT_FALSE(icp_ekf.fusion.visual);
  EXPECT_FALSE(icp_ekf.backend.enabled);
  EXPECT_NO_THROW(Pipeline{icp_ekf});
  const auto slam_ekf = LoadYaml<PipelineConfig>("slam/configs/rgbd_slam_ekf.yaml");
  EXPECT_EQ(slam_ekf.type, "rgbd_icp");
  EXPECT_TRUE(slam_ekf.backend.enabled && slam_ekf.fusion.enabled);
  EXPECT_FALSE(slam_ekf.fusion.visual);
  EXPECT_FALSE(slam_ekf.backend.wheel_odometry);
  EXPECT_EQ(SaveYaml(slam_ekf.rgbd_icp),
            SaveYaml(LoadYaml<PipelineConfig>("slam/configs/rgbd_slam_raw.yaml").rgbd_icp));
  EXPECT_NO_THROW(Pipeline{slam_ekf});
  const auto icp = LoadYaml<PipelineConfig>("slam/configs/3dlm_icp.yaml");
  EXPECT_EQ(icp.type, "3dlm");
  EXPECT_EQ(icp.mapper_3dlm.registration, "icp");
  const auto sacia = LoadYaml<PipelineConfig>("slam/configs/3dlm_sacia_icp.yaml",
                                              {"mapper_3dlm.icp.max_iterations=50"});
  EXPECT_EQ(sacia.mapper_3dlm.registration, "sac_ia_icp");
  EXPECT_EQ(sacia.mapper_3dlm.icp.icp.max_iterations, 50);
  // the shipped 3DLM files repeat the defaults: they are the paper's
  const Mapper3dlmConfig defaults;
  EXPECT_EQ(SaveYaml(icp.mapper_3dlm), SaveYaml(defaults));
}

}  // namespace
}  // namespace rgbdlab::slam
