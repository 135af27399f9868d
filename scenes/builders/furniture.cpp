#include "scenes/builders/furniture.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/random.hpp"
#include "scenes/textures.hpp"

namespace rgbdlab::scenes {
namespace {

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// a box given by its min and max corners
void AddBlock(TriangleMesh* mesh,
              const Eigen::Vector3d& lo,
              const Eigen::Vector3d& hi,
              const UvMapping& uv) {
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  AppendMesh(mesh, MakeBox(hi - lo, uv), At(c.x(), c.y(), c.z()));
}

}  // namespace

TriangleMesh MakeDesk(const Eigen::Vector3d& size_m, const UvMapping& uv) {
  const double top = 0.03, leg = 0.05, inset = 0.03;
  const Eigen::Vector3d h = 0.5 * size_m;
  TriangleMesh mesh;
  AddBlock(&mesh,
           Eigen::Vector3d(-h.x(), -h.y(), size_m.z() - top),
           Eigen::Vector3d(h.x(), h.y(), size_m.z()),
           uv);
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const double x = sx * (h.x() - inset - 0.5 * leg), y = sy * (h.y() - inset - 0.5 * leg);
      AddBlock(&mesh,
               Eigen::Vector3d(x - 0.5 * leg, y - 0.5 * leg, 0.0),
               Eigen::Vector3d(x + 0.5 * leg, y + 0.5 * leg, size_m.z() - top),
               uv);
    }
  }
  return mesh;
}

TriangleMesh MakeChair(const Eigen::Vector3d& size_m, const UvMapping& uv) {
  const double seat_z = std::min(0.46, 0.5 * size_m.z());
  const double seat = 0.04, leg = 0.035, back = 0.03;
  const Eigen::Vector3d h = 0.5 * size_m;
  TriangleMesh mesh;
  AddBlock(&mesh,
           Eigen::Vector3d(-h.x(), -h.y(), seat_z - seat),
           Eigen::Vector3d(h.x(), h.y(), seat_z),
           uv);
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const double x = sx * (h.x() - 0.5 * leg), y = sy * (h.y() - 0.5 * leg);
      AddBlock(&mesh,
               Eigen::Vector3d(x - 0.5 * leg, y - 0.5 * leg, 0.0),
               Eigen::Vector3d(x + 0.5 * leg, y + 0.5 * leg, seat_z - seat),
               uv);
    }
  }
  AddBlock(&mesh,
           Eigen::Vector3d(-h.x(), -h.y(), seat_z),
           Eigen::Vector3d(-h.x() + back, h.y(), size_m.z()),
           uv);
  return mesh;
}

TriangleMesh MakeShelf(const Eigen::Vector3d& size_m, int shelves, const UvMapping& uv) {
  const double board = 0.02;
  const Eigen::Vector3d h = 0.5 * size_m;
  TriangleMesh mesh;
  // back, sides
  AddBlock(&mesh,
           Eigen::Vector3d(-h.x(), -h.y(), 0.0),
           Eigen::Vector3d(-h.x() + board, h.y(), size_m.z()),
           uv);
  for (const double sy : {-1.0, 1.0}) {
    const double y0 = sy > 0 ? h.y() - board : -h.y();
    AddBlock(&mesh,
             Eigen::Vector3d(-h.x() + board, y0, 0.0),
             Eigen::Vector3d(h.x(), y0 + board, size_m.z()),
             uv);
  }
  // bottom, top and the boards between, evenly spaced
  const int boards = shelves + 2;
  for (int i = 0; i < boards; ++i) {
    const double z = (size_m.z() - board) * i / (boards - 1);
    AddBlock(&mesh,
             Eigen::Vector3d(-h.x() + board, -h.y() + board, z),
             Eigen::Vector3d(h.x(), h.y() - board, z + board),
             uv);
  }
  return mesh;
}

TriangleMesh MakeDoorFrame(const Eigen::Vector3d& size_m, const UvMapping& uv) {
  const double frame = 0.08, proud = 0.01;
  const double w = 0.5 * size_m.x(), d = 0.5 * size_m.y() + proud, top = size_m.z();
  TriangleMesh mesh;
  for (const double sx : {-1.0, 1.0}) {
    const double x0 = sx > 0 ? w : -w - frame;
    AddBlock(&mesh, Eigen::Vector3d(x0, -d, 0.0), Eigen::Vector3d(x0 + frame, d, top + frame), uv);
  }
  AddBlock(&mesh, Eigen::Vector3d(-w, -d, top), Eigen::Vector3d(w, d, top + frame), uv);
  return mesh;
}

TriangleMesh MakePlant(double height_m, int seed, const UvMapping& uv) {
  TriangleMesh mesh;
  Rng rng(DeriveSeed(static_cast<std::uint64_t>(std::max(seed, 0)), 0x9147));
  AppendMesh(&mesh, MakeCylinder(0.012, 0.7 * height_m, 6, uv), At(0.0, 0.0, 0.35 * height_m));
  const double crown_r = 0.22 * height_m;
  for (int i = 0; i < 9; ++i) {
    const double z = rng.Uniform(0.5, 0.85) * height_m;
    const double a = rng.Uniform(0.0, 6.283185307179586);
    const double r = rng.Uniform(0.0, 0.7) * crown_r;
    const double size = rng.Uniform(0.35, 0.6) * crown_r;
    const Eigen::Vector3d stretch(
        rng.Uniform(0.8, 1.3), rng.Uniform(0.8, 1.3), rng.Uniform(0.5, 0.9));
    AppendMesh(&mesh, MakeSphere(size, 10, uv, stretch), At(r * std::cos(a), r * std::sin(a), z));
  }
  return mesh;
}

std::vector<SceneObject> BoxRoom(const BoxRoomConfig& config,
                                 std::uint16_t first_id,
                                 const std::string& prefix) {
  const Eigen::Vector3d& s = config.size_m;
  const double t = config.wall_thickness_m;
  TextureSpec wall_texture;
  wall_texture.generator = "speckle";
  wall_texture.seed = 1;
  TextureSpec floor_texture;
  floor_texture.generator = "tiles";
  floor_texture.seed = 2;
  const auto wall_image = std::make_shared<const RgbImage>(GenerateTexture(wall_texture));
  const auto floor_image = std::make_shared<const RgbImage>(GenerateTexture(floor_texture));
  std::vector<SceneObject> objects;
  const auto add = [&](const std::string& name,
                       const Eigen::Vector3d& size,
                       const Eigen::Vector3d& center,
                       const std::shared_ptr<const RgbImage>& image,
                       double texture_scale_m) {
    SceneObject object;
    object.id = static_cast<std::uint16_t>(first_id + objects.size());
    object.name = prefix + "_" + name;
    object.mesh = MakeBox(size, UvMapping{.scale_m = texture_scale_m});
    object.material.texture = image;
    object.T_world_object = At(center.x(), center.y(), center.z());
    objects.push_back(std::move(object));
  };
  add("floor",
      Eigen::Vector3d(s.x() + 2 * t, s.y() + 2 * t, t),
      Eigen::Vector3d(0, 0, -0.5 * t),
      floor_image,
      2.0);
  if (config.ceiling) {
    add("ceiling",
        Eigen::Vector3d(s.x() + 2 * t, s.y() + 2 * t, t),
        Eigen::Vector3d(0, 0, s.z() + 0.5 * t),
        wall_image,
        1.5);
  }
  add("wall_px",
      Eigen::Vector3d(t, s.y() + 2 * t, s.z()),
      Eigen::Vector3d(0.5 * (s.x() + t), 0, 0.5 * s.z()),
      wall_image,
      1.5);
  add("wall_nx",
      Eigen::Vector3d(t, s.y() + 2 * t, s.z()),
      Eigen::Vector3d(-0.5 * (s.x() + t), 0, 0.5 * s.z()),
      wall_image,
      1.5);
  add("wall_py",
      Eigen::Vector3d(s.x(), t, s.z()),
      Eigen::Vector3d(0, 0.5 * (s.y() + t), 0.5 * s.z()),
      wall_image,
      1.5);
  add("wall_ny",
      Eigen::Vector3d(s.x(), t, s.z()),
      Eigen::Vector3d(0, -0.5 * (s.y() + t), 0.5 * s.z()),
      wall_image,
      1.5);
  return objects;
}

}  // namespace rgbdlab::scenes
