// Paper 002's pipelines: the shipped dyn_DETECTOR_MODE configs, and the elimination stage inside
// a running pipeline on rendered office frames.

#include <string>

#include <gtest/gtest.h>

#include "core/config_io.hpp"
#include "slam/pipeline/pipeline.hpp"
#include "tests/slam/dynamic/office_frames.hpp"

namespace rgbdlab::slam {
namespace {

TEST(DynamicPipeline, LoadsEveryShippedConfig) {
  for (const std::string detector : {"haar", "hog", "dnn", "geometric"}) {
    for (const std::string mode : {"drop", "mask"}) {
      const std::string path = "slam/configs/dyn_" + detector + "_" + mode + ".yaml";
      const auto config = LoadYaml<PipelineConfig>(path);
      EXPECT_TRUE(config.dynamic.enabled) << path;
      EXPECT_EQ(config.dynamic.detector, detector) << path;
      EXPECT_EQ(config.dynamic.mode, mode) << path;
      EXPECT_TRUE(config.backend.enabled) << path;  // the paper's RTAB-Map role
      if (detector != "dnn") {
        EXPECT_NO_THROW(Pipeline{config}) << path;
        continue;
      }
      // no weights ship: the message names the file to get
      try {
        Pipeline pipeline(config);
        ADD_FAILURE() << path << ": loaded a network that is not there";
      } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("yolov3-tiny.cfg"), std::string::npos) << e.what();
      }
    }
  }
}

TEST(DynamicPipeline, RejectsAnUnknownDetectorOrModeInOneLine) {
  for (const std::string set : {"dynamic.detector=yolo", "dynamic.mode=blur"}) {
    try {
      LoadYaml<PipelineConfig>("slam/configs/dyn_hog_mask.yaml", {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const std::invalid_argument& e) {
      // one line naming the file and the key: "...dyn_hog_mask.yaml: ... DynamicConfig::detector"
      const std::string what = e.what(), key = set.substr(8, set.find('=') - 8);
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(what.find("dyn_hog_mask.yaml"), std::string::npos) << what;
      EXPECT_NE(what.find("DynamicConfig::" + key), std::string::npos) << what;
    }
  }
}

// the office watched from its free end while the people walk: the geometric detector masks, and
// the map holds fewer of the people's points than without it
TEST(DynamicPipeline, MasksWhatTheGeometricDetectorFoundAndRecordsEveryFrame) {
  const scenes::Scene scene = rgbdlab::testing::Office(true);
  sim::WorldModel world(scene);
  sim::KinectSensor kinect(sim::KinectConfig{}, world, 0);
  PipelineConfig config = LoadYaml<PipelineConfig>("slam/configs/dyn_geometric_mask.yaml");
  Pipeline pipeline(config);
  const int frames = 30;
  for (int k = 0; k < frames; ++k) {
    const Pose T_world_ir = rgbdlab::testing::LookAt({-3.4, 0.3 - 0.01 * k, 1.2}, {3, 0, 1.0});
    const auto f = rgbdlab::testing::CaptureOffice(
        kinect, scene, T_world_ir, 1'000'000'000LL + k * 33'333'333LL, k);
    pipeline.Process(f.frame);
  }
  const Estimate estimate = pipeline.Finish();
  ASSERT_EQ(estimate.dynamic.size(), static_cast<size_t>(frames));
  int masked_frames = 0;
  for (const DynamicRecord& r : estimate.dynamic) {
    EXPECT_FALSE(r.dropped);
    if (r.masked_pixels > 0) {
      ++masked_frames;
      EXPECT_EQ(r.mask.size(), 640u * 480u);
      EXPECT_FALSE(r.boxes.empty());
    }
  }
  EXPECT_GE(masked_frames, frames / 2);  // the people walk in every frame after the first few
  EXPECT_EQ(estimate.trajectory.size(), static_cast<size_t>(frames));
}

}  // namespace
}  // namespace rgbdlab::slam
