// OpenCV's Haar cascades and HOG people detector on rendered office frames, with the three
// people walking and with the office empty: recall against the people's true boxes (from the
// truth labels; people over 100 px tall, a hit at IoU >= 0.5) and the false positives.

#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "slam/dynamic/detector.hpp"
#include "tests/slam/dynamic/office_frames.hpp"

namespace rgbdlab::slam {
namespace {

using rgbdlab::testing::Iou;

struct BoxScore {
  int people = 0, found = 0, false_positives = 0, frames = 0;
};

// the detector on frames of the office (with or without its people) seen from its free end
BoxScore Score(Detector& detector, bool people) {
  const scenes::Scene scene = rgbdlab::testing::Office(people);
  sim::WorldModel world(scene);
  sim::KinectSensor kinect(sim::KinectConfig{}, world, 0);
  const Pose T_world_ir = rgbdlab::testing::LookAt({-3.4, 0, 1.2}, {3, 0, 1.0});
  BoxScore score;
  for (const double t_s : {1.0, 2.0, 3.0, 5.0, 9.5, 11.0, 12.5, 13.5}) {
    const auto f = rgbdlab::testing::CaptureOffice(
        kinect, scene, T_world_ir, static_cast<TimestampNs>(t_s * 1e9), score.frames);
    DetectorInput input;
    input.frame = &f.frame;
    const Detections found = detector.Detect(input);
    ++score.frames;
    for (const DetectionBox& person : f.people) {
      if (person.height <= 100) continue;
      ++score.people;
      bool hit = false;
      for (const DetectionBox& box : found.boxes) hit = hit || Iou(box, person) >= 0.5;
      score.found += hit;
    }
    for (const DetectionBox& box : found.boxes) {
      double best = 0.0;
      for (const DetectionBox& person : f.people) best = std::max(best, Iou(box, person));
      score.false_positives += best < 0.5;
    }
  }
  std::printf("%s: %d of %d people found, %d false positives in %d frames\n",
              people ? "with people" : "empty office",
              score.found,
              score.people,
              score.false_positives,
              score.frames);
  return score;
}

TEST(HogDetector, FindsMostPeopleAndNothingInTheEmptyOffice) {
  const auto hog = MakeHogDetector({});
  const BoxScore with = Score(*hog, true);
  ASSERT_GE(with.people, 16);
  EXPECT_GE(with.found, 2 * with.people / 5);
  EXPECT_LE(with.false_positives, with.frames);
  const BoxScore empty = Score(*hog, false);
  EXPECT_EQ(empty.people, 0);
  EXPECT_LE(empty.false_positives, 2);
}

TEST(HaarDetector, FindsPeopleWithItsCascadesAndFewerInTheEmptyOffice) {
  const auto haar = MakeHaarDetector({});
  const BoxScore with = Score(*haar, true);
  ASSERT_GE(with.people, 16);
  EXPECT_GE(with.found, with.people / 3);
  const BoxScore empty = Score(*haar, false);
  EXPECT_LE(empty.false_positives, 3 * empty.frames);
}

TEST(HaarDetector, NamesACascadeItCannotLoad) {
  HaarConfig config;
  config.cascades = {"haarcascade_nonexistent.xml"};
  try {
    MakeHaarDetector(config);
    FAIL() << "loaded a missing cascade";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("haarcascade_nonexistent.xml"), std::string::npos);
  }
}

}  // namespace
}  // namespace rgbdlab::slam
