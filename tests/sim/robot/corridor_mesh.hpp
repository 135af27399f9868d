#pragma once

/// A corridor along +x for robot tests: floor z = 0, walls at y = +-half_width_m, end walls at
/// x = 0 and x = length_m, 2.5 m high (the shape of scenes/corridor.yaml).

#include <vector>

#include <Eigen/Core>

#include "sim/robot/robot_config.hpp"

namespace rgbdlab::sim::testing {

struct CorridorMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

inline void AddQuad(CorridorMesh* m,
                    const Eigen::Vector3f& a,
                    const Eigen::Vector3f& b,
                    const Eigen::Vector3f& c,
                    const Eigen::Vector3f& d) {
  const int i = static_cast<int>(m->vertices.size());
  m->vertices.insert(m->vertices.end(), {a, b, c, d});
  m->triangles.emplace_back(i, i + 1, i + 2);
  m->triangles.emplace_back(i, i + 2, i + 3);
}

inline CorridorMesh MakeCorridor(float length_m = 30.0f, float half_width_m = 1.1f) {
  CorridorMesh m;
  const float h = 2.5f, L = length_m, w = half_width_m;
  AddQuad(&m, {0, -w, 0}, {L, -w, 0}, {L, w, 0}, {0, w, 0});    // floor
  AddQuad(&m, {0, w, 0}, {L, w, 0}, {L, w, h}, {0, w, h});      // left wall
  AddQuad(&m, {0, -w, 0}, {0, -w, h}, {L, -w, h}, {L, -w, 0});  // right wall
  AddQuad(&m, {0, -w, 0}, {0, w, 0}, {0, w, h}, {0, -w, h});    // wall at x = 0
  AddQuad(&m, {L, -w, 0}, {L, -w, h}, {L, w, h}, {L, w, 0});    // wall at x = L
  return m;
}

/// The A-B-C-D path of 3DLM Fig. 5.1 as in scenes/scenarios/corridor_3dlm.yaml (31.4 m): A-B
/// straight along y = -0.2, B-C straight on and a left arc to C facing the side room (+y), C-D a
/// quarter turn on the spot to face -x, D-B a gentle S back to y = -0.2, B-A straight.
inline std::vector<Waypoint> Corridor3dlmPath() {
  return {Waypoint{.x_m = 6.5, .y_m = -0.2},
          Waypoint{.x_m = 22.0, .y_m = -0.2, .turn = "arc", .arc_radius_m = 0.5},
          Waypoint{.x_m = 22.0, .y_m = 0.3, .use_yaw = true, .yaw_deg = 180.0},
          Waypoint{.x_m = 21.0, .y_m = 0.3, .turn = "arc", .arc_radius_m = 1.0},
          Waypoint{.x_m = 20.0, .y_m = -0.2, .turn = "arc", .arc_radius_m = 1.0},
          Waypoint{.x_m = 6.5, .y_m = -0.2}};
}

}  // namespace rgbdlab::sim::testing
