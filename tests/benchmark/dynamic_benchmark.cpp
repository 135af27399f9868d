// Paper 002's person detectors on one rendered 640 x 480 office frame with the three people
// walking (Table I's run time: tiny YOLOv3 200 ms, Haar 84 ms on the paper's machine), against a
// plain resize-and-grey of the same frame (the least any detector does to its image) in the same
// run. The geometric detector compares the frame with the one 12 frames earlier.

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>

#include "slam/dynamic/detector.hpp"
#include "slam/dynamic/geometric_detector.hpp"
#include "tests/slam/dynamic/office_frames.hpp"

namespace rgbdlab {
namespace {

// the office at t = 2 s from its free end, and the frame 12 frames before it
struct Frames {
  testing::OfficeFrame now, before;
};

const Frames& OfficeFrames() {
  static const Frames frames = [] {
    const scenes::Scene scene = testing::Office(true);
    sim::WorldModel world(scene);
    sim::KinectSensor kinect(sim::KinectConfig{}, world, 0);
    const Pose T_world_ir = testing::LookAt({-3.4, 0, 1.2}, {3, 0, 1.0});
    Frames f;
    f.before = testing::CaptureOffice(kinect, scene, T_world_ir, 1'600'000'000, 0);
    f.now = testing::CaptureOffice(kinect, scene, T_world_ir, 2'000'000'000, 12);
    return f;
  }();
  return frames;
}

void BM_ResizeAndGrey(benchmark::State& state) {
  const RgbImage& rgb = OfficeFrames().now.frame.rgb;
  const cv::Mat image(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.rgb.data()));
  cv::Mat small, grey;
  for (auto _ : state) {
    cv::resize(image, small, cv::Size(416, 312), 0, 0, cv::INTER_LINEAR);
    cv::cvtColor(small, grey, cv::COLOR_RGB2GRAY);
    benchmark::DoNotOptimize(grey.data);
  }
}
BENCHMARK(BM_ResizeAndGrey)->Unit(benchmark::kMillisecond);

void RunDetector(benchmark::State& state, slam::Detector& detector) {
  const Frames& f = OfficeFrames();
  slam::DetectorInput input;
  input.frame = &f.now.frame;
  input.T_map_camera_predicted = f.now.T_world_camera;
  input.has_prediction = true;
  size_t boxes = 0;
  for (auto _ : state) {
    const slam::Detections found = detector.Detect(input);
    boxes = found.boxes.size();
    benchmark::DoNotOptimize(boxes);
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}

void BM_Detector_haar(benchmark::State& state) {
  const auto detector = slam::MakeHaarDetector({});
  RunDetector(state, *detector);
}
BENCHMARK(BM_Detector_haar)->Name("BM_Detector/haar")->Unit(benchmark::kMillisecond);

void BM_Detector_hog(benchmark::State& state) {
  const auto detector = slam::MakeHogDetector({});
  RunDetector(state, *detector);
}
BENCHMARK(BM_Detector_hog)->Name("BM_Detector/hog")->Unit(benchmark::kMillisecond);

void BM_Detector_geometric(benchmark::State& state) {
  slam::GeometricDetector detector({});
  const Frames& f = OfficeFrames();
  detector.Observe(f.before.frame, {}, f.before.T_world_camera);
  RunDetector(state, detector);
}
BENCHMARK(BM_Detector_geometric)->Name("BM_Detector/geometric")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbdlab

BENCHMARK_MAIN();
