#pragma once

// What the scene tests share: tolerances, the shipped scenes (each loaded once), world bounds of
// an object, the error of parsing an inline scene, and a two-box scene.

#include <map>
#include <string>

#include <Eigen/Geometry>

#include "scenes/primitives.hpp"
#include "scenes/scene.hpp"
#include "tests/testing/temp_dir.hpp"

namespace rgbdlab::scenes::scene_testing {

using test::ErrorOf;
using test::TempDir;

inline constexpr double kAreaTolM2 = 1e-5;
inline constexpr double kVolumeTolM3 = 1e-5;
inline constexpr double kPoseTolM = 1e-9;
inline constexpr double kAngleTolRad = 1e-9;

inline constexpr const char* kShippedScenes[] = {
    "scenes/corridor.yaml",
    "scenes/lab_desk.yaml",
    "scenes/lab_large.yaml",
    "scenes/office_people.yaml",
};

/// Each shipped scene, loaded once for all tests.
inline const Scene& Shipped(const std::string& path) {
  static std::map<std::string, Scene> scenes;
  auto it = scenes.find(path);
  if (it == scenes.end()) it = scenes.emplace(path, LoadScene(path)).first;
  return it->second;
}

/// World-frame bounds of one object's mesh.
inline Eigen::AlignedBox3d WorldBounds(const SceneObject& object) {
  return Bounds(TransformMesh(object.mesh, object.T_world_object));
}

/// The message of parsing an inline scene, or "" when it parses.
inline std::string ParseError(const std::string& yaml) {
  return test::ErrorOf([&] { ParseScene(yaml, "inline.yaml"); });
}

inline constexpr const char* kTwoBoxes = R"(
name: two_boxes
objects:
  - {id: 1, name: floor, type: box, size_m: [4, 4, 0.1], pose: {xyz: [0, 0, -0.05]}}
  - id: 2
    name: crate
    type: box
    size_m: [1, 2, 3]
    pose: {xyz: [1, 0, 1.5], rpy_deg: [0, 0, 90]}
    material: {color: [0.2, 0.4, 0.6], texture: {generator: checkerboard, size_px: 32, cells: 4}}
)";

}  // namespace rgbdlab::scenes::scene_testing
