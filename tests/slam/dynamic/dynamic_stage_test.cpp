#include "slam/dynamic/dynamic_stage.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "tests/testing/config_testing.hpp"

namespace rgbdlab::slam {
namespace {

using testing::RejectsNaming;
using testing::YamlRoundTrips;

TEST(DynamicConfig, DefaultsAreValid) {
  EXPECT_EQ(DynamicConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(GeometricConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(HaarConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(HogConfig{}.Validate(), std::nullopt);
  EXPECT_EQ(DnnConfig{}.Validate(), std::nullopt);
}

TEST(DynamicConfig, RejectsInvalid) {
  DynamicConfig c;
  c.detector = "yolo";
  EXPECT_TRUE(RejectsNaming(c, "DynamicConfig::detector"));
  c = {};
  c.mode = "erase";
  EXPECT_TRUE(RejectsNaming(c, "DynamicConfig::mode"));
  c = {};
  c.margin_px = -1;
  EXPECT_TRUE(RejectsNaming(c, "DynamicConfig::margin_px"));
  c = {};
  c.enabled = true;
  c.detector = "dnn";
  EXPECT_TRUE(RejectsNaming(c, "dnn.model"));
  c = {};
  c.haar.cascades.clear();
  EXPECT_TRUE(RejectsNaming(c, "HaarConfig::cascades"));
  c = {};
  c.hog.scale = 1.0;
  EXPECT_TRUE(RejectsNaming(c, "HogConfig::scale"));
  c = {};
  c.dnn.score_threshold = 1.5;
  EXPECT_TRUE(RejectsNaming(c, "DnnConfig::score_threshold"));
  c = {};
  c.geometric.reference_frames_back = 0;
  EXPECT_TRUE(RejectsNaming(c, "GeometricConfig::reference_frames_back"));
  c = {};
  c.geometric.min_region_px = 0;
  EXPECT_TRUE(RejectsNaming(c, "GeometricConfig::min_region_px"));
}

TEST(DynamicConfig, YamlRoundTrip) {
  DynamicConfig c;
  c.enabled = true;
  c.detector = "geometric";
  c.mode = "mask";
  c.margin_px = 3;
  c.haar.cascades = {"haarcascade_fullbody.xml"};
  c.dnn.model = "net.cfg";
  c.geometric.seed_sigmas = 5.5;
  EXPECT_TRUE(YamlRoundTrips(c));
  EXPECT_EQ(c.detector_kind(), DetectorKind::kGeometric);
  EXPECT_EQ(c.elimination_mode(), EliminationMode::kMask);
}

TEST(DynamicConfig, ParsesEveryWordAndNothingElse) {
  EXPECT_EQ(ParseDetectorKind("haar"), DetectorKind::kHaar);
  EXPECT_EQ(ParseDetectorKind("hog"), DetectorKind::kHog);
  EXPECT_EQ(ParseDetectorKind("dnn"), DetectorKind::kDnn);
  EXPECT_EQ(ParseDetectorKind("geometric"), DetectorKind::kGeometric);
  EXPECT_EQ(ParseDetectorKind("Haar"), std::nullopt);
  EXPECT_EQ(ParseEliminationMode("drop"), EliminationMode::kDrop);
  EXPECT_EQ(ParseEliminationMode("mask"), EliminationMode::kMask);
  EXPECT_EQ(ParseEliminationMode(""), std::nullopt);
}

TEST(MaskOfBoxes, CoversExactlyTheBoxGrownByTheMarginAndClipped) {
  const int w = 40, h = 30;
  // one box inside, one across the right edge
  const std::vector<std::uint8_t> mask =
      MaskOfBoxes({{5, 6, 7, 4, 1.0}, {36, 20, 10, 3, 1.0}}, w, h, 2);
  int count = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const bool in_a = u >= 3 && u < 14 && v >= 4 && v < 12;
      const bool in_b = u >= 34 && u < 40 && v >= 18 && v < 25;
      EXPECT_EQ(mask[v * w + u], in_a || in_b ? 1 : 0) << u << "," << v;
      count += mask[v * w + u];
    }
  }
  EXPECT_EQ(count, 11 * 8 + 6 * 7);
}

TEST(DilateMask, GrowsEachPixelIntoItsSquare) {
  const int w = 20, h = 10;
  std::vector<std::uint8_t> mask(w * h, 0);
  mask[4 * w + 10] = 1;  // (10, 4)
  mask[0 * w + 0] = 1;   // a corner: clipped
  const std::vector<std::uint8_t> grown = DilateMask(mask, w, h, 2);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const bool near_a = std::abs(u - 10) <= 2 && std::abs(v - 4) <= 2;
      const bool near_b = u <= 2 && v <= 2;
      EXPECT_EQ(grown[v * w + u], near_a || near_b ? 1 : 0) << u << "," << v;
    }
  }
  EXPECT_EQ(DilateMask(mask, w, h, 0), mask);
}

TEST(ApplyMask, RemovesTheDepthOfExactlyTheMaskedPixels) {
  DepthImage depth{4, 3, std::vector<float>(12, 2.0f)};
  depth.depth_m[5] = 0.0f;  // a masked pixel without a return does not count
  std::vector<std::uint8_t> mask(12, 0);
  mask[1] = mask[5] = mask[6] = 1;
  EXPECT_EQ(ApplyMask(mask, &depth), 2);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(depth.depth_m[i], (i == 1 || i == 5 || i == 6) ? 0.0f : 2.0f) << i;
  }
  EXPECT_EQ(ApplyMask({}, &depth), 0);
  EXPECT_THROW(ApplyMask(std::vector<std::uint8_t>(5, 1), &depth), std::invalid_argument);
}

// a flat wall 3 m away, and a 40 x 60 px block 1.5 m away in front of it from frame 1 on
SensorFrame WallFrame(std::uint64_t index, bool block) {
  SensorFrame frame;
  frame.index = index;
  frame.stamp_ns = static_cast<TimestampNs>(index) * 33'333'333;
  frame.intrinsics = CameraIntrinsics{};
  frame.depth = {640, 480, std::vector<float>(640 * 480, 3.0f)};
  frame.rgb = {640, 480, std::vector<std::uint8_t>(640 * 480 * 3, 128)};
  if (block) {
    for (int v = 200; v < 260; ++v) {
      for (int u = 300; u < 340; ++u) frame.depth.depth_m[v * 640 + u] = 1.5f;
    }
  }
  return frame;
}

TEST(DynamicStage, MasksExactlyTheGeometricRegionGrownByTheMargin) {
  DynamicConfig config;
  config.enabled = true;
  config.detector = "geometric";
  config.mode = "mask";
  config.margin_px = 3;
  config.geometric.erode_px = 0;
  DynamicStage stage(config);
  DynamicRecord record;
  SensorFrame masked;
  // two frames of the bare wall place the (still) camera; the third shows the block
  for (std::uint64_t i = 0; i < 2; ++i) {
    const SensorFrame wall = WallFrame(i, false);
    ASSERT_TRUE(stage.Apply(wall, &record, &masked));
    EXPECT_TRUE(record.boxes.empty());
    stage.Observe(wall, Pose::Identity());
  }
  const SensorFrame frame = WallFrame(2, true);
  ASSERT_TRUE(stage.Apply(frame, &record, &masked));
  ASSERT_EQ(record.boxes.size(), 1u);
  EXPECT_EQ(record.boxes[0].x, 300);
  EXPECT_EQ(record.boxes[0].y, 200);
  EXPECT_EQ(record.boxes[0].width, 40);
  EXPECT_EQ(record.boxes[0].height, 60);
  EXPECT_EQ(record.masked_pixels, 46 * 66);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const bool inside = u >= 297 && u < 343 && v >= 197 && v < 263;
      ASSERT_EQ(masked.depth.depth_m[v * 640 + u], inside ? 0.0f : frame.depth.depth_m[v * 640 + u])
          << u << "," << v;
    }
  }
}

TEST(DynamicStage, DropModeDropsAFrameWithADetectionAndKeepsTheOthers) {
  DynamicConfig config;
  config.enabled = true;
  config.detector = "geometric";
  config.mode = "drop";
  DynamicStage stage(config);
  DynamicRecord record;
  SensorFrame masked;
  for (std::uint64_t i = 0; i < 2; ++i) {
    const SensorFrame wall = WallFrame(i, false);
    EXPECT_TRUE(stage.Apply(wall, &record, &masked));
    EXPECT_FALSE(record.dropped);
    stage.Observe(wall, Pose::Identity());
  }
  EXPECT_FALSE(stage.Apply(WallFrame(2, true), &record, &masked));
  EXPECT_TRUE(record.dropped);
  EXPECT_EQ(record.masked_pixels, 0);
  EXPECT_TRUE(stage.Apply(WallFrame(3, false), &record, &masked));
}

}  // namespace
}  // namespace rgbdlab::slam
