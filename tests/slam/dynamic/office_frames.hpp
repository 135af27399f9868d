#pragma once

/// Rendered frames of scenes/office_people.yaml for the person-detector tests: a Kinect capture as
/// SLAM sees it, the truth it is scored against (the people's pixels from the labels, their
/// boxes), and the same office with the people taken out.

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include "core/types.hpp"
#include "scenes/scene.hpp"
#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"
#include "slam/dynamic/detector.hpp"
#include "tests/testing/rgbd_frames.hpp"

namespace rgbdlab::testing {

/// The office of scenes/office_people.yaml; without its people when `people` is false.
inline scenes::Scene Office(bool people) {
  scenes::Scene scene = scenes::LoadScene("scenes/office_people.yaml");
  if (!people) {
    std::erase_if(scene.objects, [](const scenes::SceneObject& o) { return o.dynamic; });
  }
  return scene;
}

/// A capture with its truth.
struct OfficeFrame {
  SensorFrame frame;
  Pose T_world_camera = Pose::Identity();
  std::vector<std::uint8_t> dynamic;       ///< 1 where the pixel sees a person (truth labels).
  std::vector<slam::DetectionBox> people;  ///< The bounding box of each person's pixels.
};

/// What the Kinect at T_world_ir sees at t_ns, with the people's pixels and boxes (only people
/// with at least min_pixels pixels get a box).
inline OfficeFrame CaptureOffice(const sim::KinectSensor& kinect,
                                 const scenes::Scene& scene,
                                 const Pose& T_world_ir,
                                 TimestampNs t_ns,
                                 std::uint64_t index,
                                 int min_pixels = 200) {
  const sim::KinectCapture capture = kinect.Capture(T_world_ir, t_ns, 1, index);
  OfficeFrame out;
  out.frame.index = index;
  out.frame.stamp_ns = t_ns;
  out.frame.intrinsics = capture.intrinsics;
  out.frame.depth = capture.depth;
  out.frame.rgb = capture.rgb;
  out.T_world_camera = T_world_ir * capture.T_ir_camera;
  std::map<int, bool> is_dynamic;
  for (const scenes::SceneObject& o : scene.objects) is_dynamic[o.id] = o.dynamic;
  const int w = capture.labels.width;
  std::map<int, std::vector<int>> extent;  // id -> u0, v0, u1, v1, count
  out.dynamic.assign(capture.labels.ids.size(), 0);
  for (size_t i = 0; i < capture.labels.ids.size(); ++i) {
    const int id = capture.labels.ids[i];
    if (!is_dynamic[id]) continue;
    out.dynamic[i] = 1;
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    auto [it, added] = extent.try_emplace(id, std::vector<int>{u, v, u, v, 0});
    std::vector<int>& e = it->second;
    e[0] = std::min(e[0], u), e[1] = std::min(e[1], v);
    e[2] = std::max(e[2], u), e[3] = std::max(e[3], v), ++e[4];
  }
  for (const auto& [id, e] : extent) {
    if (e[4] >= min_pixels) out.people.push_back({e[0], e[1], e[2] - e[0] + 1, e[3] - e[1] + 1, 1});
  }
  return out;
}

/// Intersection over union of two boxes.
inline double Iou(const slam::DetectionBox& a, const slam::DetectionBox& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width);
  const int y1 = std::min(a.y + a.height, b.y + b.height);
  const double inter = std::max(0, x1 - x0) * static_cast<double>(std::max(0, y1 - y0));
  const double uni =
      static_cast<double>(a.width) * a.height + static_cast<double>(b.width) * b.height - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace rgbdlab::testing
