#include "sim/world/world_model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "core/geometry/embree_scene.hpp"
#include "core/vector_clones.hpp"

namespace rgbdlab::sim {
namespace {

void CheckMesh(const scenes::SceneObject& object) {
  const auto& mesh = object.mesh;
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) {
      throw std::invalid_argument("WorldModel: object '" + object.name +
                                  "': triangle index out of range (vertices: " + std::to_string(n) +
                                  ")");
    }
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.vertices.size()) {
    throw std::invalid_argument("WorldModel: object '" + object.name +
                                "': uvs must be empty or one per vertex");
  }
}

// a triangle geometry of `mesh`, its vertices mapped by T (world for static, identity for dynamic)
void AttachMesh(const EmbreeDevice& device,
                EmbreeScene* scene,
                const scenes::TriangleMesh& mesh,
                const Eigen::Isometry3f& T) {
  std::vector<Eigen::Vector3f> vertices(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) vertices[i] = T * mesh.vertices[i];
  scene->AttachTriangles(device, vertices, mesh.triangles);
}

void AttachInstance(const EmbreeDevice& device,
                    RTCScene top,
                    RTCScene instanced,
                    const Eigen::Isometry3f& T_world_object,
                    unsigned id) {
  RTCGeometry instance = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(instance, instanced);
  const Eigen::Matrix<float, 3, 4> xfm = T_world_object.matrix().topRows<3>();
  // column-major 3x4: RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm.data());
  rtcCommitGeometry(instance);
  rtcAttachGeometryByID(top, instance, id);
  rtcReleaseGeometry(instance);
  device.ThrowIfError("attaching an instance");
}

}  // namespace

WorldModel::WorldModel(scenes::Scene scene)
    : scene_(std::move(scene)), device_(std::make_unique<EmbreeDevice>()) {
  std::map<const RgbImage*, const Mipmap*> mipmap_of_texture;
  static_scene_ = std::make_unique<EmbreeScene>(*device_);
  rtcSetSceneBuildQuality(static_scene_->get(), RTC_BUILD_QUALITY_HIGH);
  for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
    const scenes::SceneObject& object = scene_.objects[i];
    CheckMesh(object);
    Appearance& look = appearance_.emplace_back();
    look.diffuse_rgb = object.material.diffuse_rgb;
    const auto& texture = object.material.texture;
    if (texture && !texture->empty() && !object.mesh.uvs.empty()) {
      look.mipmap = MipmapOf(*texture, &mipmap_of_texture);
      look.triangles = TexturedTriangles(object.mesh, *texture);
    }
    if (object.dynamic) {
      // a sub-scene in the object frame, placed per snapshot
      auto sub = std::make_unique<EmbreeScene>(*device_);
      AttachMesh(*device_, sub.get(), object.mesh, Eigen::Isometry3f::Identity());
      rtcCommitScene(sub->get());
      device_->ThrowIfError("rtcCommitScene (dynamic object '" + object.name + "')");
      dynamic_object_index_.push_back(i);
      dynamic_scenes_.push_back(std::move(sub));
    } else {
      AttachMesh(*device_, static_scene_.get(), object.mesh, object.T_world_object.cast<float>());
      static_object_of_geometry_.push_back(i);
    }
  }
  rtcCommitScene(static_scene_->get());
  device_->ThrowIfError("rtcCommitScene (static scene)");
}

namespace {

// an RGB8 image (height x width x 3) as RGBA8 words in 4x4 tiles (WorldModel::MipLevel), padded
std::vector<std::uint32_t> Tiled(const std::uint8_t* rgb, int width, int height) {
  const int tiles_x = (width + 3) / 4, tiles_y = (height + 3) / 4;
  std::vector<std::uint32_t> tiles(16 * static_cast<size_t>(tiles_x) * tiles_y, 0);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const std::uint8_t* p = rgb + 3 * (static_cast<size_t>(row) * width + col);
      const size_t tile = static_cast<size_t>(row / 4) * tiles_x + static_cast<size_t>(col / 4);
      tiles[16 * tile + 4 * (row % 4) + (col % 4)] =
          p[0] | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16);
    }
  }
  return tiles;
}

}  // namespace

const WorldModel::Mipmap* WorldModel::MipmapOf(const RgbImage& texture,
                                               std::map<const RgbImage*, const Mipmap*>* made) {
  if (const auto it = made->find(&texture); it != made->end()) return it->second;
  // halve with a 2x2 box filter until one side is a single texel (RGB8, row-major)
  struct Linear {
    std::vector<std::uint8_t> rgb;
    int width, height;
  };
  std::vector<Linear> linear{{texture.rgb, texture.width, texture.height}};
  while (linear.back().width > 1 && linear.back().height > 1) {
    const Linear& fine = linear.back();
    const int w = fine.width / 2, h = fine.height / 2;
    std::vector<std::uint8_t> coarse(3 * static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c) {
          const auto at = [&](int xx, int yy) {
            return static_cast<int>(fine.rgb[3 * (static_cast<size_t>(yy) * fine.width + xx) + c]);
          };
          const int sum = at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) +
                          at(2 * x + 1, 2 * y + 1);
          coarse[3 * (static_cast<size_t>(y) * w + x) + c] =
              static_cast<std::uint8_t>((sum + 2) / 4);
        }
      }
    }
    linear.push_back({std::move(coarse), w, h});
  }
  // every level in tiles
  auto mipmap = std::make_unique<Mipmap>();
  for (const Linear& level : linear) {
    const std::vector<std::uint32_t>& tiles =
        mipmap->storage.emplace_back(Tiled(level.rgb.data(), level.width, level.height));
    mipmap->levels.push_back({tiles.data(), level.width, level.height, (level.width + 3) / 4});
  }
  const Mipmap* result = mipmap.get();
  mipmaps_.push_back(std::move(mipmap));
  (*made)[&texture] = result;
  return result;
}

std::vector<WorldModel::TexturedTriangle> WorldModel::TexturedTriangles(
    const scenes::TriangleMesh& mesh, const RgbImage& texture) {
  std::vector<TexturedTriangle> triangles(mesh.triangles.size());
  const float texels = static_cast<float>(texture.width) * static_cast<float>(texture.height);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Eigen::Vector3i& t = mesh.triangles[i];
    for (int k = 0; k < 3; ++k) triangles[i].uv[k] = mesh.uvs[t[k]];
    const float area_m2 = 0.5f * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                     .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                                     .norm();
    const Eigen::Vector2f a = mesh.uvs[t[1]] - mesh.uvs[t[0]];
    const Eigen::Vector2f b = mesh.uvs[t[2]] - mesh.uvs[t[0]];
    const float area_uv = 0.5f * std::abs(a.x() * b.y() - a.y() * b.x());
    if (area_m2 > 0.0f) triangles[i].texels_per_m = std::sqrt(area_uv * texels / area_m2);
  }
  return triangles;
}

WorldModel::~WorldModel() = default;

WorldSnapshot WorldModel::SceneAt(TimestampNs t_ns) const {
  return WorldSnapshot(*this, t_ns);
}

WorldSnapshot::WorldSnapshot(const WorldModel& model, TimestampNs t_ns)
    : model_(&model),
      t_ns_(t_ns),
      R_world_object_(model.scene_.objects.size(), Eigen::Matrix3f::Identity()) {
  if (model.dynamic_scenes_.empty()) return;
  // a top-level scene: the static scene at id 0, dynamic object k at id k + 1
  const EmbreeDevice& device = *model.device_;
  top_ = std::make_unique<EmbreeScene>(device);
  rtcSetSceneBuildQuality(top_->get(), RTC_BUILD_QUALITY_LOW);
  AttachInstance(device, top_->get(), model.static_scene_->get(), Eigen::Isometry3f::Identity(), 0);
  for (size_t k = 0; k < model.dynamic_scenes_.size(); ++k) {
    const int index = model.dynamic_object_index_[k];
    const Eigen::Isometry3f T_world_object =
        scenes::ObjectPoseAt(model.scene_.objects[index], t_ns).cast<float>();
    R_world_object_[index] = T_world_object.linear();
    AttachInstance(device,
                   top_->get(),
                   model.dynamic_scenes_[k]->get(),
                   T_world_object,
                   static_cast<unsigned>(k + 1));
  }
  rtcCommitScene(top_->get());
  device.ThrowIfError("rtcCommitScene (snapshot)");
}

WorldSnapshot::WorldSnapshot(WorldSnapshot&&) noexcept = default;
WorldSnapshot& WorldSnapshot::operator=(WorldSnapshot&&) noexcept = default;
WorldSnapshot::~WorldSnapshot() = default;

const EmbreeScene& WorldSnapshot::embree_scene() const {
  return top_ ? *top_ : *model_->static_scene_;
}

std::optional<RayHit> WorldSnapshot::CastRay(const Eigen::Vector3d& origin_world,
                                             const Eigen::Vector3d& direction_world,
                                             double max_distance_m) const {
  const Eigen::Vector3f o = origin_world.cast<float>();
  const Eigen::Vector3f d = direction_world.normalized().cast<float>();
  const geometry::EmbreeRayHit ray_hit =
      embree_scene().Intersect(o, d, 0.0f, static_cast<float>(max_distance_m));
  const int index = ObjectIndex(ray_hit.instance_id, ray_hit.geometry_id);
  if (index < 0) return std::nullopt;
  RayHit hit;
  hit.distance_m = ray_hit.distance_m;
  hit.object_id = model_->scene_.objects[index].id;
  Eigen::Vector3f n = NormalWorld(index, ray_hit.geometric_normal);
  if (n.dot(d) > 0.0f) n = -n;
  hit.normal_world = n.cast<double>();
  return hit;
}

RGBDLAB_VECTOR_CLONES void WorldSnapshot::AlbedoLanes(int object_index,
                                                      unsigned prim_id,
                                                      const float* __restrict u,
                                                      const float* __restrict v,
                                                      const float* __restrict footprint_m,
                                                      float* __restrict r,
                                                      float* __restrict g,
                                                      float* __restrict b) const {
  constexpr int kN = kAlbedoLanes;
  const WorldModel::Appearance& look = model_->appearance_[object_index];
  if (look.mipmap == nullptr) {
    std::fill_n(r, kN, look.diffuse_rgb.x());
    std::fill_n(g, kN, look.diffuse_rgb.y());
    std::fill_n(b, kN, look.diffuse_rgb.z());
    return;
  }
  const auto& levels = look.mipmap->levels;
  const WorldModel::TexturedTriangle& t = look.triangles[prim_id];
  // Albedo()'s level: floor(log2(x)) of x = texels per pixel sqrt 2 in [1, 65535] is the
  // exponent of the float x, which integer lanes read without Albedo()'s float-to-unsigned
  // conversion (not in SSE2); below 1 and for 0 the exponent is negative and clamps to level 0
  const int top = std::min(static_cast<int>(levels.size()) - 1, 15);
  int level[kN];
  for (int k = 0; k < kN; ++k) {
    const float x = footprint_m[k] * t.texels_per_m * std::numbers::sqrt2_v<float>;
    const int exponent = static_cast<int>(std::bit_cast<std::uint32_t>(x) >> 23) - 127;
    level[k] = std::max(0, std::min(exponent, top));
  }
  int mixed = 0;
  for (int k = 0; k < kN; ++k) mixed |= level[k] ^ level[0];
  if (mixed != 0) {  // the packet straddles two levels (rare): lane by lane
    for (int k = 0; k < kN; ++k) {
      const Eigen::Vector3f albedo = Albedo(object_index, prim_id, u[k], v[k], footprint_m[k]);
      r[k] = albedo.x();
      g[k] = albedo.y();
      b[k] = albedo.z();
    }
    return;
  }
  const WorldModel::MipLevel& texture = levels[level[0]];
  // Albedo()'s wrap, with the whole part by a 32-bit conversion. A float of 2^23 or more is whole
  // (fractional part 0, and too large to convert): taken as 0 by its exponent bits, integer
  // operations that, unlike a float comparison, let the compiler vectorise the loop
  const auto wrap = [](float x, int n) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t keep = ((bits >> 23) & 0xFF) < 127 + 23 ? ~0u : 0u;
    const float small = std::bit_cast<float>(bits & keep);
    const float f = small - static_cast<float>(static_cast<int>(small));  // in (-1, 1)
    const int i = static_cast<int>((f + (f < 0.0f ? 1.0f : 0.0f)) * static_cast<float>(n));
    return i < n ? i : n - 1;
  };
  int index[kN];
  for (int k = 0; k < kN; ++k) {
    // Albedo()'s barycentric interpolation, in Eigen's order of operations
    const float w = 1.0f - u[k] - v[k];
    const float s = w * t.uv[0].x() + u[k] * t.uv[1].x() + v[k] * t.uv[2].x();
    const float q = w * t.uv[0].y() + u[k] * t.uv[1].y() + v[k] * t.uv[2].y();
    const int col = wrap(s, texture.width);
    const int row = texture.height - 1 - wrap(q, texture.height);
    // MipLevel::Texel()
    const int tile = (row >> 2) * texture.tiles_x + (col >> 2);
    index[k] = 16 * tile + 4 * (row & 3) + (col & 3);
  }
  constexpr float kScale = 1.0f / 255.0f;
  for (int k = 0; k < kN; ++k) {
    const std::uint32_t texel = texture.tiles[index[k]];
    r[k] = static_cast<float>(texel & 0xFF) * kScale;
    g[k] = static_cast<float>((texel >> 8) & 0xFF) * kScale;
    b[k] = static_cast<float>((texel >> 16) & 0xFF) * kScale;
  }
}

}  // namespace rgbdlab::sim
