#pragma once

/// The ray-casting model of a scene (immutable) and its geometry at one instant (mutable state).
///
/// `WorldModel` is built once from a `scenes::Scene`: all static objects go, in world coordinates,
/// into one Embree scene (one geometry per object); each dynamic object gets its own sub-scene in
/// its object frame. `WorldModel::SceneAt(t)` returns a `WorldSnapshot`: the static scene alone
/// when nothing moves, otherwise a small top-level scene that instances the static scene and the
/// dynamic sub-scenes at their poses at time t (MuJoCo's mjModel / mjData split).
///
/// Sensors trace the snapshot's Embree scene directly (core/geometry/embree_scene.hpp, from `.cpp`
/// files only) and resolve hits to objects, normals and albedo through the snapshot.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"
#include "scenes/scene.hpp"

namespace rgbdlab::geometry {
class EmbreeDevice;
class EmbreeScene;
}  // namespace rgbdlab::geometry

namespace rgbdlab::sim {

using geometry::EmbreeDevice;
using geometry::EmbreeScene;
class WorldSnapshot;

/// Embree's "no geometry" id (RTC_INVALID_GEOMETRY_ID), repeated here to keep Embree out.
inline constexpr unsigned kNoGeometryId = static_cast<unsigned>(-1);

/// One ray's hit in scene terms (WorldSnapshot::CastRay).
struct RayHit {
  double distance_m = 0.0;                ///< Along the unit ray direction [m].
  std::uint16_t object_id = 0;            ///< `SceneObject::id` of the surface.
  Eigen::Vector3d normal_world{0, 0, 1};  ///< Unit geometric normal, facing the ray origin.
};

/// Immutable geometry of a scene for ray casting. Not copyable or movable: snapshots refer to it.
class WorldModel {
 public:
  /// Builds the Embree scenes.
  /// @throws std::invalid_argument if a mesh index is out of range or uvs do not match vertices.
  /// @throws std::runtime_error if Embree fails.
  explicit WorldModel(scenes::Scene scene);
  ~WorldModel();

  WorldModel(const WorldModel&) = delete;
  WorldModel& operator=(const WorldModel&) = delete;

  const scenes::Scene& scene() const { return scene_; }

  /// The geometry at time `t_ns`, dynamic objects placed by `scenes::ObjectPoseAt`.
  /// @throws std::runtime_error if Embree fails.
  WorldSnapshot SceneAt(TimestampNs t_ns) const;

 private:
  friend class WorldSnapshot;
  struct Mipmap;
  const Mipmap* MipmapOf(const RgbImage& texture, std::map<const RgbImage*, const Mipmap*>* made);
  // what Albedo() needs of one textured triangle, in one place (one cache line or less)
  struct TexturedTriangle {
    Eigen::Vector2f uv[3];      // of its vertices
    float texels_per_m = 0.0f;  // level-0 texels per metre of surface
  };
  static std::vector<TexturedTriangle> TexturedTriangles(const scenes::TriangleMesh& mesh,
                                                         const RgbImage& texture);

  // a texture and its box-filtered halvings (level 0 is the texture itself), each stored as
  // RGBA8 words in 4x4 tiles of 64 bytes, so that a pixel's neighbours in any direction on the
  // surface read the same cache line (texture reads are the RGB camera's cache misses)
  struct MipLevel {
    const std::uint32_t* tiles = nullptr;  // (height / 4 x tiles_x) tiles of 4x4 texels
    int width = 0;
    int height = 0;
    int tiles_x = 0;
    // the word of texel (col, row), R in the low byte
    std::uint32_t Texel(int col, int row) const {
      const size_t tile = static_cast<size_t>(row >> 2) * tiles_x + static_cast<size_t>(col >> 2);
      return tiles[16 * tile + 4 * (row & 3) + (col & 3)];
    }
  };
  struct Mipmap {
    std::vector<std::vector<std::uint32_t>> storage;  // per level
    std::vector<MipLevel> levels;
  };
  // what Albedo() needs of an object, flattened
  struct Appearance {
    Eigen::Vector3f diffuse_rgb;
    const Mipmap* mipmap = nullptr;  // null: no texture or no uvs
    std::vector<TexturedTriangle> triangles;
  };

  scenes::Scene scene_;
  std::vector<std::unique_ptr<Mipmap>> mipmaps_;  ///< One per distinct texture.
  std::vector<Appearance> appearance_;            ///< Per object.
  std::unique_ptr<EmbreeDevice> device_;
  std::unique_ptr<EmbreeScene> static_scene_;
  std::vector<int> static_object_of_geometry_;  ///< Static geomID -> index into scene_.objects.
  std::vector<int> dynamic_object_index_;       ///< Dynamic slot -> index into scene_.objects.
  std::vector<std::unique_ptr<EmbreeScene>> dynamic_scenes_;  ///< Per dynamic slot.
};

/// The world's geometry at one instant. Cheap to make; holds the poses of dynamic objects.
class WorldSnapshot {
 public:
  WorldSnapshot(WorldSnapshot&&) noexcept;
  WorldSnapshot& operator=(WorldSnapshot&&) noexcept;
  ~WorldSnapshot();

  TimestampNs t_ns() const { return t_ns_; }
  const WorldModel& model() const { return *model_; }

  /// The Embree scene to trace; its definition is in core/geometry/embree_scene.hpp.
  const EmbreeScene& embree_scene() const;

  /// Index into `model().scene().objects` of a hit given Embree's `instID[0]` and `geomID`;
  /// -1 when the ray hit nothing.
  int ObjectIndex(unsigned inst_id, unsigned geom_id) const {
    if (geom_id == kNoGeometryId) return -1;
    if (inst_id == kNoGeometryId || inst_id == 0) {
      return model_->static_object_of_geometry_[geom_id];
    }
    return model_->dynamic_object_index_[inst_id - 1];
  }

  /// Unit normal in the world frame from Embree's unnormalised `Ng` (which is in the object
  /// frame for dynamic objects).
  Eigen::Vector3f NormalWorld(int object_index, const Eigen::Vector3f& Ng) const {
    return (R_world_object_[object_index] * Ng).normalized();
  }
  /// Rotation of an object's frame into the world (identity for static objects, whose geometry
  /// is in world coordinates): maps Embree's `Ng` to the world frame.
  const Eigen::Matrix3f& R_world_object(int object_index) const {
    return R_world_object_[object_index];
  }

  /// Diffuse albedo in [0, 1] at a hit: the texture at the interpolated uv (nearest texel,
  /// repeating, in the OBJ convention of scenes::TriangleMesh: v up, (0, 0) the bottom-left
  /// corner), else the material's colour. `u`, `v` are Embree's barycentrics of triangle `prim_id`.
  /// `footprint_m` is the size of the pixel on the surface [m]: the texture is read from the
  /// box-filtered level whose texels are nearest that size in log scale (0: full resolution).
  /// Inline: it runs once per RGB pixel.
  Eigen::Vector3f Albedo(
      int object_index, unsigned prim_id, float u, float v, float footprint_m = 0.0f) const;

  /// Albedo() of `kAlbedoLanes` hits on one triangle, channel by channel into `r`, `g`, `b`: the
  /// same values, computed over arrays so that the compiler vectorises them (a ray packet of the
  /// RGB camera mostly hits one triangle).
  static constexpr int kAlbedoLanes = 16;
  void AlbedoLanes(int object_index,
                   unsigned prim_id,
                   const float* u,
                   const float* v,
                   const float* footprint_m,
                   float* r,
                   float* g,
                   float* b) const;

  /// Casts one ray (for tests and tools; sensors use packets). `direction_world` need not be unit.
  /// @returns std::nullopt when nothing is hit within `max_distance_m`.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& origin_world,
                                const Eigen::Vector3d& direction_world,
                                double max_distance_m = 1e3) const;

 private:
  friend class WorldModel;
  WorldSnapshot(const WorldModel& model, TimestampNs t_ns);

  const WorldModel* model_;
  TimestampNs t_ns_;
  std::unique_ptr<EmbreeScene> top_;             ///< Null when nothing moves.
  std::vector<Eigen::Matrix3f> R_world_object_;  ///< Per object; identity for static ones.
};

inline Eigen::Vector3f WorldSnapshot::Albedo(
    int object_index, unsigned prim_id, float u, float v, float footprint_m) const {
  const WorldModel::Appearance& look = model_->appearance_[object_index];
  if (look.mipmap == nullptr) return look.diffuse_rgb;
  // the level whose texels are about the pixel's footprint: log2 of texels per pixel, rounded
  // to the nearest level as OpenGL's NEAREST_MIPMAP_NEAREST does (floor of log2(x sqrt 2))
  const auto& levels = look.mipmap->levels;
  const WorldModel::TexturedTriangle& t = look.triangles[prim_id];
  const float texels_per_pixel = footprint_m * t.texels_per_m * std::numbers::sqrt2_v<float>;
  const int level = std::min(static_cast<int>(levels.size()) - 1,
                             static_cast<int>(std::bit_width(
                                 static_cast<unsigned>(std::min(texels_per_pixel, 65535.0f)))) -
                                 1);
  const WorldModel::MipLevel& texture = levels[std::max(level, 0)];
  // barycentric interpolation of the vertex uvs
  const Eigen::Vector2f uv = (1.0f - u - v) * t.uv[0] + u * t.uv[1] + v * t.uv[2];
  // nearest texel, repeating; OBJ convention (scenes/scene.hpp): v up, v = 0 the last image row
  const auto wrap = [](float x, int n) {
    float f = x - static_cast<float>(static_cast<long>(x));  // fractional part, in (-1, 1)
    if (f < 0.0f) f += 1.0f;
    const int i = static_cast<int>(f * static_cast<float>(n));
    return i < n ? i : n - 1;
  };
  const int col = wrap(uv.x(), texture.width);
  const int row = texture.height - 1 - wrap(uv.y(), texture.height);
  const std::uint32_t texel = texture.Texel(col, row);
  constexpr float kScale = 1.0f / 255.0f;
  return Eigen::Vector3f(static_cast<float>(texel & 0xFF) * kScale,
                         static_cast<float>((texel >> 8) & 0xFF) * kScale,
                         static_cast<float>((texel >> 16) & 0xFF) * kScale);
}

}  // namespace rgbdlab::sim
