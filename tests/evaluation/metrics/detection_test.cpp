#include "evaluation/metrics/detection.hpp"

#include <gtest/gtest.h>

namespace rgbdlab::eval {
namespace {

TEST(BoxIou, IsTheSharedAreaOverTheUnion) {
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10, 0}, {0, 0, 10, 10, 0}), 1.0);
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10, 0}, {5, 0, 10, 10, 0}), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10, 0}, {10, 0, 10, 10, 0}), 0.0);
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}), 0.0);
}

TEST(DetectionStats, PrecisionRecallApAndFrameAccuracyAsVocCountsThem) {
  // frame 1: two people; a hit (0.9), a miss (0.8), the second person (0.7)
  // frame 2: nobody, no detection; frame 3: nobody, a false alarm (0.6)
  const std::vector<DetectionFrame> frames = {
      {{{0, 0, 10, 20, 0.9}, {50, 50, 10, 20, 0.8}, {100, 0, 10, 20, 0.7}},
       {{0, 0, 10, 20, 1}, {101, 1, 10, 20, 1}}},
      {{}, {}},
      {{{0, 0, 10, 10, 0.6}}, {}},
  };
  const DetectionStats s = DetectionStatsOf(frames);
  EXPECT_EQ(s.frames, 3);
  EXPECT_EQ(s.truth_boxes, 2);
  EXPECT_EQ(s.detections, 4);
  EXPECT_EQ(s.true_positives, 2);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  // ranked TP FP TP FP: precision 1, 1/2, 2/3, 1/2 made monotone 1, 2/3, 2/3, 1/2 at recall
  // 1/2, 1/2, 1, 1: AP = 1/2 x 1 + 1/2 x 2/3
  EXPECT_DOUBLE_EQ(s.average_precision, 0.5 + 0.5 * 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.frame_accuracy, 2.0 / 3.0);
}

TEST(DetectionStats, ABoxMatchesOnlyOnceAndBelowTheThresholdNotAtAll) {
  const std::vector<DetectionFrame> frames = {
      {{{0, 0, 10, 10, 0.9}, {0, 0, 10, 10, 0.5}, {0, 0, 10, 4, 0.95}}, {{0, 0, 10, 10, 1}}}};
  const DetectionStats s = DetectionStatsOf(frames);
  EXPECT_EQ(s.true_positives, 1);  // the 0.95 box has IoU 0.4; the 0.5 box is a duplicate
  // ranked FP TP FP: precision 0, 1/2, 1/3 made monotone 1/2, 1/2, 1/3; recall reaches 1 at the
  // second: AP = 1/2
  EXPECT_DOUBLE_EQ(s.average_precision, 0.5);
  EXPECT_EQ(DetectionStatsOf({}).precision, -1);
  EXPECT_EQ(DetectionStatsOf({}).average_precision, -1);
}

}  // namespace
}  // namespace rgbdlab::eval
