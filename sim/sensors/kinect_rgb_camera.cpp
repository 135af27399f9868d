#include "sim/sensors/kinect_rgb_camera.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/random.hpp"
#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_noise.hpp"
#include "sim/sensors/kinect_ray_packets.hpp"

namespace rgbdlab::sim::kinect {
namespace {

RGBDLAB_INLINE_IN_CLONES void ToBytesInline(const float* __restrict in,
                                            int n,
                                            std::uint8_t* __restrict out) {
  for (int j = 0; j < n; ++j)
    out[j] = static_cast<std::uint8_t>(std::clamp(in[j], 0.0f, 255.0f) + 0.5f);
}

// in passes over arrays, the words first (vectorised), then their fields
RGBDLAB_INLINE_IN_CLONES void RgbRowNoiseInline(std::uint64_t row_seed,
                                                float sigma,
                                                int width,
                                                std::uint64_t* __restrict words,
                                                float* __restrict noise) {
  // the three sums at once, in the 21-bit fields of a word (a sum is at most 381: no carry)
  constexpr std::uint64_t kFields = 127 | 127ull << 21 | 127ull << 42;
  const RowRng rng(row_seed);
  for (int u = 0; u < width; ++u) {
    const std::uint64_t bits = rng.Ahead(static_cast<std::uint64_t>(u));
    words[u] = (bits & kFields) + ((bits >> 7) & kFields) + ((bits >> 14) & kFields);
  }
  const auto draw = [sigma](std::uint64_t sum) {
    return sigma * ((static_cast<float>(static_cast<int>(sum & 511)) - 190.5f) * (1.0f / 63.9981f));
  };
  for (int u = 0; u < width; ++u) {
    noise[3 * u] = draw(words[u]);
    noise[3 * u + 1] = draw(words[u] >> 21);
    noise[3 * u + 2] = draw(words[u] >> 42);
  }
}

// the light of the scene and the texture footprint scale of the camera
struct Lighting {
  Eigen::Vector3f to_light;  // unit, world frame
  float ambient;             // fraction in [0, 1]
  float inv_focal;           // 1 / fx of the rgb camera [1/px]
};

// where a tile's outputs go: the rgb image's depth, ids and bytes, all (width x height)
struct RgbTarget {
  float* z;
  std::uint16_t* ids;
  std::uint8_t* bytes;
  int width, height;
};

// the rgb shading for a packet whose lanes all hit the triangle `t`: light [8-bit levels] and
// texture footprint [m] of each lane, in the same operations as lane by lane (Eigen's dot product
// of 3-vectors adds a0 + (a1 + a2)) but over arrays, so that the compiler vectorises it
RGBDLAB_INLINE_IN_CLONES void ShadeLanes(const TriangleLight& t,
                                         const RTCRayHit16& rh,
                                         float ambient,
                                         float inv_focal,
                                         float* __restrict lights,
                                         float* __restrict footprints_m) {
  const float nx = t.n.x(), ny = t.n.y(), nz = t.n.z();
  const float norm_n = t.norm_n, n_dot_l0 = t.n_dot_l;
  for (int k = 0; k < kPacket; ++k) {
    const float dx = rh.ray.dir_x[k], dy = rh.ray.dir_y[k], dz = rh.ray.dir_z[k];
    const float n_dot_d = nx * dx + (ny * dy + nz * dz);
    const float n_dot_l = (n_dot_d > 0.0f ? -1.0f : 1.0f) * n_dot_l0;
    lights[k] = 255.0f * (ambient + (1.0f - ambient) * (n_dot_l > 0.0f ? n_dot_l : 0.0f));
    const float norm_d = std::sqrt(dx * dx + (dy * dy + dz * dz));
    const float cos_floor = 1e-3f * norm_n * norm_d;
    const float abs_n_dot_d = std::abs(n_dot_d);
    footprints_m[k] = rh.ray.tfar[k] * inv_focal * norm_n * norm_d /
                      (abs_n_dot_d > cos_floor ? abs_n_dot_d : cos_floor);
  }
}

// the colours of a packet that hit one triangle (the common case), its depth and ids at once
RGBDLAB_INLINE_IN_CLONES void ShadeOneTriangle(const WorldSnapshot& world,
                                               int object,
                                               const RTCRayHit16& rh,
                                               const Lighting& lighting,
                                               size_t first,
                                               LastTriangleLight* triangle_lights,
                                               const RgbTarget& target,
                                               float* colours) {
  const TriangleLight& t = triangle_lights->Of(world, object, rh, 0, lighting.to_light);
  float lights[kPacket], footprints_m[kPacket];
  ShadeLanes(t, rh, lighting.ambient, lighting.inv_focal, lights, footprints_m);
  const std::uint16_t id = world.model().scene().objects[object].id;
  for (int r = 0; r < kTileH; ++r) {
    const size_t i = first + static_cast<size_t>(r) * target.width;
    std::copy_n(&rh.ray.tfar[kTileW * r], kTileW, &target.z[i]);
    std::fill_n(&target.ids[i], kTileW, id);
  }
  static_assert(WorldSnapshot::kAlbedoLanes == kPacket);
  float albedo[3][kPacket];
  world.AlbedoLanes(
      object, rh.hit.primID[0], rh.hit.u, rh.hit.v, footprints_m, albedo[0], albedo[1], albedo[2]);
  for (int k = 0; k < kPacket; ++k) {
    for (int c = 0; c < 3; ++c) colours[3 * k + c] = lights[k] * albedo[c][k];
  }
}

// the colours, depth and ids of any other packet, lane by lane
RGBDLAB_INLINE_IN_CLONES void ShadeLaneByLane(const WorldSnapshot& world,
                                              const RTCRayHit16& rh,
                                              const int* valid,
                                              const Lighting& lighting,
                                              int u0,
                                              int v0,
                                              LastTriangleLight* triangle_lights,
                                              const RgbTarget& target,
                                              float* colours) {
  const auto& objects_model = world.model().scene().objects;
  float lights[kPacket], footprints_m[kPacket];
  int objects[kPacket];
  for (int k = 0; k < kPacket; ++k) {
    objects[k] = -1;
    if (valid[k] == 0) continue;
    const size_t i = static_cast<size_t>(v0 + k / kTileW) * target.width + (u0 + k % kTileW);
    target.z[i] = 0.0f;
    target.ids[i] = 0;
    const int object = world.ObjectIndex(rh.hit.instID[0][k], rh.hit.geomID[k]);
    if (object < 0) continue;
    objects[k] = object;
    const float z = rh.ray.tfar[k];
    target.z[i] = z;
    target.ids[i] = objects_model[object].id;
    // lambertian shading with the normal turned towards the camera (n unnormalised)
    const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
    const TriangleLight& t = triangle_lights->Of(world, object, rh, k, lighting.to_light);
    const float n_dot_d = t.n.dot(d);
    const float n_dot_l = (n_dot_d > 0.0f ? -1.0f : 1.0f) * t.n_dot_l;
    lights[k] = 255.0f * (lighting.ambient + (1.0f - lighting.ambient) * std::max(0.0f, n_dot_l));
    // the texture level of the pixel's footprint on the surface, z / (f cos theta), with
    // cos theta = |n.d| / (|n| |d|) and |d| = 1 / cos of the pixel's ray, about 1
    const float norm_d = std::sqrt(d.squaredNorm());
    footprints_m[k] = z * lighting.inv_focal * t.norm_n * norm_d /
                      std::max(std::abs(n_dot_d), 1e-3f * t.norm_n * norm_d);
  }
  // the texture lookups in a loop of their own, so that their cache misses overlap
  for (int k = 0; k < kPacket; ++k) {
    Eigen::Vector3f colour = Eigen::Vector3f::Zero();
    if (objects[k] >= 0) {
      colour =
          lights[k] *
          world.Albedo(objects[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], footprints_m[k]);
    }
    for (int c = 0; c < 3; ++c) colours[3 * k + c] = colour[c];
  }
}

// a tile's colours plus the rows' sensor noise (when `noise`), as bytes, a tile row at a time (its
// valid lanes are a prefix, contiguous in the image)
RGBDLAB_INLINE_IN_CLONES void TileBytes(
    float* colours, const float* noise, int u0, int v0, const RgbTarget& target) {
  const int W = target.width, H = target.height;
  for (int r = 0; r < kTileH && v0 + r < H; ++r) {
    const int n = 3 * std::min(kTileW, W - u0);
    float* const lanes = &colours[3 * kTileW * r];
    if (noise != nullptr) {
      const float* const row_noise = &noise[3 * (static_cast<size_t>(r) * W + u0)];
      for (int i = 0; i < n; ++i) lanes[i] += row_noise[i];
    }
  }
  for (int r = 0; r < kTileH && v0 + r < H; ++r) {
    const int n = 3 * std::min(kTileW, W - u0);
    ToBytesInline(
        &colours[3 * kTileW * r], n, &target.bytes[3 * (static_cast<size_t>(v0 + r) * W + u0)]);
  }
}

}  // namespace

RGBDLAB_VECTOR_CLONES void RgbRowNoise(
    std::uint64_t row_seed, float sigma, int width, std::uint64_t* words, float* noise) {
  RgbRowNoiseInline(row_seed, sigma, width, words, noise);
}

void ToBytes(const float* in, int n, std::uint8_t* out) {
  ToBytesInline(in, n, out);
}

void CastRgbRays(const KinectConfig& config,
                 const WorldSnapshot& world,
                 const Pose& T_world_rgb,
                 std::uint64_t rgb_seed,
                 tbb::task_arena& arena,
                 RgbImage* rgb,
                 float* z_out,
                 std::uint16_t* ids_out) {
  const RayCamera camera = MakeRayCamera(T_world_rgb, config.rgb_intrinsics);
  const int W = camera.K.width;
  const int H = camera.K.height;
  rgb->width = W;
  rgb->height = H;
  rgb->rgb.resize(3 * static_cast<size_t>(W) * H);
  const RgbTarget target{z_out, ids_out, rgb->rgb.data(), W, H};
  const float rgb_sigma = static_cast<float>(config.noise.rgb_sigma);
  const RTCScene scene = world.embree_scene().get();
  const scenes::Scene& scene_model = world.model().scene();
  const Lighting lighting{.to_light = -scene_model.light_dir_world.normalized().cast<float>(),
                          .ambient = static_cast<float>(scene_model.ambient),
                          .inv_focal = static_cast<float>(1.0 / camera.K.fx)};
  ParallelTileRows(arena, H, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    RTCIntersectContext context = CoherentContext();
    LastTriangleLight triangle_lights;
    RTCRayHit16 rh;
    InitPacket(camera, &rh);
    std::vector<std::uint64_t> noise_words(static_cast<size_t>(W));
    std::vector<float> noise(3 * static_cast<size_t>(kTileH) * W);
    for (int tv = begin; tv < end; ++tv) {
      const int v0 = tv * kTileH;
      // sensor noise: one generator per image row, drawn left to right
      for (int r = 0; r < kTileH && v0 + r < H && rgb_sigma > 0.0f; ++r) {
        RgbRowNoiseInline(DeriveSeed(rgb_seed, static_cast<std::uint64_t>(v0 + r)),
                          rgb_sigma,
                          W,
                          noise_words.data(),
                          &noise[3 * static_cast<size_t>(r) * W]);
      }
      for (int u0 = 0; u0 < W; u0 += kTileW) {
        alignas(64) int valid[kPacket];
        FillPacket(camera, u0, v0, &rh, valid);
        rtcIntersect16(valid, scene, &context, &rh);
        // shading, texture level and texture colour of each lane's hit: at once when the packet
        // hit one triangle, else lane by lane
        float colours[3 * kPacket];
        const int object0 =
            OneTriangle(rh, valid) ? world.ObjectIndex(rh.hit.instID[0][0], rh.hit.geomID[0]) : -2;
        if (object0 >= 0) {
          const size_t first = static_cast<size_t>(v0) * W + u0;
          ShadeOneTriangle(world, object0, rh, lighting, first, &triangle_lights, target, colours);
        } else {
          ShadeLaneByLane(world, rh, valid, lighting, u0, v0, &triangle_lights, target, colours);
        }
        // sensor noise, then the bytes
        TileBytes(colours, rgb_sigma > 0.0f ? noise.data() : nullptr, u0, v0, target);
      }
    }
  });
}

}  // namespace rgbdlab::sim::kinect
