// The DNN detector's loading and inference code, end to end through OpenCV DNN, on a network
// that the test writes itself (no trained weights can be downloaded): a darknet .cfg and
// .weights of a 32 x 32 input, one 8 x 8 stride-8 convolution and a YOLO layer, whose objectness
// is the mean brightness of a 4 x 4 grid cell, so a bright cell is a "person" box of that cell.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "slam/dynamic/dynamic_stage.hpp"
#include "tests/slam/dynamic/office_frames.hpp"

namespace rgbdlab::slam {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCfg = R"([net]
width=32
height=32
channels=3

[convolutional]
filters=6
size=8
stride=8
pad=0
activation=linear

[yolo]
mask=0
anchors=8,8
classes=1
num=1
)";

// writes the network into `dir`; returns the .cfg path (the .weights beside it)
std::string WriteNetwork(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.cfg") << kCfg;
  std::ofstream weights(dir / "tiny.weights", std::ios::binary);
  // header: major 0, minor 2, revision 0, then a 64-bit count of images seen
  const std::int32_t version[3] = {0, 2, 0};
  const std::uint64_t seen = 0;
  weights.write(reinterpret_cast<const char*>(version), sizeof(version));
  weights.write(reinterpret_cast<const char*>(&seen), sizeof(seen));
  // the convolution: 6 biases, then 6 x 3 x 8 x 8 weights (filter-major)
  // outputs: x, y, w, h (all 0: the cell's centre, the anchor's size), objectness, class
  const float biases[6] = {0, 0, 0, 0, -30, 10};
  weights.write(reinterpret_cast<const char*>(biases), sizeof(biases));
  std::vector<float> w(6 * 3 * 8 * 8, 0.0f);
  for (int i = 0; i < 3 * 64; ++i) w[4 * 3 * 64 + i] = 60.0f / (3 * 64);  // 60 x mean brightness
  weights.write(reinterpret_cast<const char*>(w.data()),
                static_cast<std::streamsize>(w.size() * 4));
  return (dir / "tiny.cfg").string();
}

SensorFrame BrightCellFrame(int cell_u, int cell_v) {
  SensorFrame frame;
  frame.depth = {640, 480, std::vector<float>(640 * 480, 2.0f)};
  frame.rgb = {640, 480, std::vector<std::uint8_t>(640 * 480 * 3, 0)};
  for (int v = 120 * cell_v; v < 120 * (cell_v + 1); ++v) {
    for (int u = 160 * cell_u; u < 160 * (cell_u + 1); ++u) {
      for (int c = 0; c < 3; ++c) frame.rgb.rgb[(v * 640 + u) * 3 + c] = 255;
    }
  }
  return frame;
}

TEST(DnnDetector, RunsATestWrittenDarknetNetworkEndToEnd) {
  const fs::path dir = fs::temp_directory_path() / ("rgbdlab_dnn_" + std::to_string(::getpid()));
  DnnConfig config;
  config.model = WriteNetwork(dir);
  config.weights = (dir / "tiny.weights").string();
  config.input_width_px = 32;
  config.input_height_px = 32;
  const auto detector = MakeDnnDetector(config);
  for (const auto& [cu, cv] : {std::pair{1, 2}, std::pair{3, 0}}) {
    const SensorFrame frame = BrightCellFrame(cu, cv);
    DetectorInput input;
    input.frame = &frame;
    const Detections found = detector->Detect(input);
    ASSERT_EQ(found.boxes.size(), 1u) << cu << "," << cv;
    // the bright cell itself: its centre, the anchor's 8 of 32 input pixels
    EXPECT_GT(rgbdlab::testing::Iou(found.boxes[0], {160 * cu, 120 * cv, 160, 120, 1}), 0.98);
    EXPECT_GT(found.boxes[0].score, 0.99);
  }
  // a dark image: nothing
  const SensorFrame dark = BrightCellFrame(-1, -1);
  DetectorInput input;
  input.frame = &dark;
  EXPECT_TRUE(detector->Detect(input).boxes.empty());
  fs::remove_all(dir);
}

TEST(DnnDetector, NamesAFileItCannotLoad) {
  DnnConfig config;
  config.model = "/nonexistent/yolov3-tiny.cfg";
  config.weights = "/nonexistent/yolov3-tiny.weights";
  try {
    MakeDnnDetector(config);
    FAIL() << "loaded a missing network";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/yolov3-tiny.cfg"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rgbdlab::slam
