#pragma once

/// Tiny scenes built in C++, so that each test shows its whole world (MuJoCo's inline models).
///
/// Many sensor tests put the IR camera at the world origin with T_world_ir = identity, so the
/// world frame is then the camera's optical frame: z forward, x right, y down. `Corridor()` uses
/// the scene convention instead (x along the corridor, y left, z up) and comes with its camera.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "core/types.hpp"
#include "scenes/scene.hpp"

namespace rgbdlab::testing {

/// A quad with corners c, c + a, c + a + b, c + b (two triangles, normal along a x b) and uvs
/// (0, 0), (1, 0), (1, 1), (0, 1) at those corners.
inline scenes::TriangleMesh Quad(const Eigen::Vector3f& c,
                                 const Eigen::Vector3f& a,
                                 const Eigen::Vector3f& b) {
  scenes::TriangleMesh mesh;
  mesh.vertices = {c, c + a, c + a + b, c + b};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.uvs = {{0.0f, 0.0f}, {1.0f, 0.0f}, {1.0f, 1.0f}, {0.0f, 1.0f}};
  return mesh;
}

/// An axis-aligned box from `lo` to `hi` [m], twelve triangles facing outwards, no uvs.
inline scenes::TriangleMesh Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  scenes::TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(
        (i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  mesh.triangles = {{0, 2, 1},
                    {1, 2, 3},
                    {4, 5, 6},
                    {5, 7, 6},
                    {0, 1, 4},
                    {1, 5, 4},
                    {2, 6, 3},
                    {3, 6, 7},
                    {0, 4, 2},
                    {2, 4, 6},
                    {1, 3, 5},
                    {3, 7, 5}};
  return mesh;
}

/// A static object with a plain colour.
inline scenes::SceneObject StaticObject(std::uint16_t id,
                                        std::string name,
                                        scenes::TriangleMesh mesh,
                                        const Eigen::Vector3f& rgb = {0.7f, 0.7f, 0.7f}) {
  scenes::SceneObject object;
  object.id = id;
  object.name = std::move(name);
  object.mesh = std::move(mesh);
  object.material.diffuse_rgb = rgb;
  return object;
}

/// A wall facing the camera at the origin (camera frame): the plane z = `z_m`, 40 m square.
inline scenes::SceneObject WallAt(double z_m, std::uint16_t id = 1) {
  const float z = static_cast<float>(z_m);
  return StaticObject(
      id, "wall", Quad({-20.0f, -20.0f, z}, {40.0f, 0.0f, 0.0f}, {0.0f, 40.0f, 0.0f}));
}

/// A checkerboard texture of `cols` x `rows` squares of `square_px` texels, dark first.
inline std::shared_ptr<const RgbImage> CheckerTexture(int cols, int rows, int square_px = 16) {
  auto image = std::make_shared<RgbImage>();
  image->width = cols * square_px;
  image->height = rows * square_px;
  image->rgb.resize(3 * static_cast<size_t>(image->width) * image->height);
  for (int y = 0; y < image->height; ++y) {
    for (int x = 0; x < image->width; ++x) {
      const bool dark = ((x / square_px) + (y / square_px)) % 2 == 0;
      for (int c = 0; c < 3; ++c) {
        image->rgb[3 * (static_cast<size_t>(y) * image->width + x) + c] = dark ? 20 : 235;
      }
    }
  }
  return image;
}

/// One scene from objects, with the light behind the camera (along +z, camera frame).
inline scenes::Scene SceneOf(std::vector<scenes::SceneObject> objects) {
  scenes::Scene scene;
  scene.name = "tiny";
  scene.objects = std::move(objects);
  scene.light_dir_world = {0.0, 0.0, 1.0};
  return scene;
}

/// A corridor in the scene convention (x along it, y left, z up): 30 m x 2.2 m x 2.6 m, with a
/// checker floor, textured walls, and a few cabinets and door frames; ids 1..N.
inline scenes::Scene Corridor() {
  using Eigen::Vector3f;
  const float L = 30.0f, w = 1.1f, h = 2.6f;
  std::vector<scenes::SceneObject> objects;
  auto floor = StaticObject(1, "floor", Quad({0, -w, 0}, {L, 0, 0}, {0, 2 * w, 0}));
  for (auto& uv : floor.mesh.uvs) uv *= 20.0f;  // 1.5 m squares... repeated checker
  floor.material.texture = CheckerTexture(2, 2, 8);
  objects.push_back(floor);
  objects.push_back(StaticObject(2, "ceiling", Quad({0, -w, h}, {0, 2 * w, 0}, {L, 0, 0})));
  auto left = StaticObject(3, "left_wall", Quad({0, w, 0}, {L, 0, 0}, {0, 0, h}));
  auto right = StaticObject(4, "right_wall", Quad({0, -w, 0}, {0, 0, h}, {L, 0, 0}));
  for (auto* wall : {&left, &right}) {
    for (auto& uv : wall->mesh.uvs) uv *= 12.0f;
    wall->material.texture = CheckerTexture(4, 4, 8);
  }
  objects.push_back(left);
  objects.push_back(right);
  objects.push_back(StaticObject(5, "end_wall", Quad({L, -w, 0}, {0, 2 * w, 0}, {0, 0, h})));
  std::uint16_t id = 6;
  for (int i = 0; i < 6; ++i) {
    const float x = 3.0f + 4.5f * static_cast<float>(i);
    const float side = (i % 2 == 0) ? 1.0f : -1.0f;
    // a cabinet against one wall, a door frame in the other
    const float y_in = side * (w - 0.45f);
    objects.push_back(StaticObject(
        id++,
        "cabinet_" + std::to_string(i),
        Box({x, std::min(y_in, side * w), 0.0f}, {x + 0.9f, std::max(y_in, side * w), 1.2f}),
        {0.6f, 0.4f, 0.3f}));
    const float y_door = -side * w;
    objects.push_back(
        StaticObject(id++,
                     "door_" + std::to_string(i),
                     Box({x + 1.5f, y_door - 0.05f, 0.0f}, {x + 2.4f, y_door + 0.05f, 2.1f}),
                     {0.3f, 0.35f, 0.6f}));
  }
  scenes::Scene scene;
  scene.name = "corridor";
  scene.objects = std::move(objects);
  return scene;
}

/// The camera pose for Corridor(): the IR optical frame 1 m into the corridor, 1.2 m above the
/// floor, looking along +x (optical z = x, optical x = -y, optical y = -z).
inline Pose CorridorCamera() {
  Pose T_world_ir = Pose::Identity();
  T_world_ir.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_world_ir.translation() = Eigen::Vector3d(1.0, 0.0, 1.2);
  return T_world_ir;
}

}  // namespace rgbdlab::testing
