#include "sim/sensors/kinect.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/random.hpp"
#include "sim/sensors/kinect_noise.hpp"
#include "sim/world/embree_scene.hpp"
#include "sim/world/world_model.hpp"

namespace rgbdlab::sim {

struct KinectSensor::Workers {
  explicit Workers(int threads) : arena(threads == 0 ? tbb::task_arena::automatic : threads) {}
  tbb::task_arena arena;
};

namespace {

// ray packets cover 4x2 pixel tiles (Embree's 8-wide packets, coherent rays)
constexpr int kTileW = 4;
constexpr int kTileH = 2;
constexpr int kPacket = kTileW * kTileH;
// a shadow ray stops this fraction of its length short of the surface it tests
constexpr float kShadowRayEndFraction = 1e-3f;
// rows per parallel task
constexpr int kRowsPerTask = 8;
// random streams of a frame, mixed with the seed
constexpr std::uint64_t kStreamEdges = 1;
constexpr std::uint64_t kStreamDepth = 2;
constexpr std::uint64_t kStreamRgb = 3;

// the pinhole rays of one camera in the world frame: direction of pixel (u, v) is
// R_world_camera * ((u - cx) / fx, (v - cy) / fy, 1), so the hit distance is the depth z
struct RayCamera {
  Eigen::Vector3f origin;
  Eigen::Matrix3f R;
  CameraIntrinsics K;

  Eigen::Vector3f Direction(int u, int v) const {
    const Eigen::Vector3f d_camera(
        static_cast<float>((u - K.cx) / K.fx), static_cast<float>((v - K.cy) / K.fy), 1.0f);
    return R * d_camera;
  }
};

RayCamera MakeRayCamera(const Pose& T_world_camera, const CameraIntrinsics& K) {
  return {T_world_camera.translation().cast<float>(), T_world_camera.linear().cast<float>(), K};
}

// what the IR rays saw, per IR pixel (row-major)
struct IrSamples {
  std::vector<float> z_m;            // 0 = nothing hit
  std::vector<float> cos_incidence;  // |cos| of the angle between ray and surface normal
  std::vector<std::uint16_t> ids;    // object id, 0 = nothing
  std::vector<std::uint8_t> shadowed;
};

// what the RGB rays saw, per RGB pixel
struct RgbSamples {
  std::vector<float> z_m;
  std::vector<std::uint16_t> ids;
};

// runs body(row_begin, row_end) over [0, rows) on the arena's threads
template <typename Body>
void ParallelRows(tbb::task_arena& arena, int rows, int grain, const Body& body) {
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, rows, grain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  });
}

// an approximately normal draw from one 64-bit word: the sum of four 16-bit uniforms
// (Irwin-Hall, n = 4), scaled to unit variance; for the RGB sensor's noise texture, where a
// Box-Muller draw per channel would cost more than the ray casting
double ApproxGaussian(Rng& rng) {
  const std::uint64_t bits = rng.Bits();
  const double sum = static_cast<double>((bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) +
                                         ((bits >> 32) & 0xFFFF) + (bits >> 48));
  constexpr double kMean = 2.0 * 65535.0;
  constexpr double kSigma = 65536.0 * 0.57735026918962576;  // sqrt(4 / 12) of 65536 levels
  return (sum - kMean) / kSigma;
}

// fills one packet's rays for the tile at (tile_u, tile_v); returns the lane validity
void FillPacket(const RayCamera& camera, int u0, int v0, RTCRayHit8* rh, int valid[kPacket]) {
  for (int k = 0; k < kPacket; ++k) {
    const int u = u0 + k % kTileW;
    const int v = v0 + k / kTileW;
    valid[k] = (u < camera.K.width && v < camera.K.height) ? -1 : 0;
    const Eigen::Vector3f d = camera.Direction(u, v);
    rh->ray.org_x[k] = camera.origin.x();
    rh->ray.org_y[k] = camera.origin.y();
    rh->ray.org_z[k] = camera.origin.z();
    rh->ray.dir_x[k] = d.x();
    rh->ray.dir_y[k] = d.y();
    rh->ray.dir_z[k] = d.z();
    rh->ray.tnear[k] = 0.0f;
    rh->ray.tfar[k] = std::numeric_limits<float>::infinity();
    rh->ray.time[k] = 0.0f;
    rh->ray.mask[k] = static_cast<unsigned>(-1);
    rh->ray.id[k] = static_cast<unsigned>(k);
    rh->ray.flags[k] = 0;
    rh->hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh->hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
}

// step 1: IR rays, then shadow rays from the projector to each hit
void CastIrRays(const WorldSnapshot& world,
                const RayCamera& ir,
                const Eigen::Vector3f& projector_world,
                bool shadow,
                tbb::task_arena& arena,
                IrSamples* out) {
  const int W = ir.K.width;
  const int H = ir.K.height;
  const size_t n = static_cast<size_t>(W) * H;
  out->z_m.assign(n, 0.0f);
  out->cos_incidence.assign(n, 0.0f);
  out->ids.assign(n, 0);
  out->shadowed.assign(n, 0);
  const RTCScene scene = world.embree_scene().get();
  const auto& objects = world.model().scene().objects;
  const int tile_rows = (H + kTileH - 1) / kTileH;
  ParallelRows(arena, tile_rows, kRowsPerTask / kTileH, [&](int begin, int end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int tv = begin; tv < end; ++tv) {
      for (int u0 = 0; u0 < W; u0 += kTileW) {
        const int v0 = tv * kTileH;
        RTCRayHit8 rh;
        int valid[kPacket];
        FillPacket(ir, u0, v0, &rh, valid);
        rtcIntersect8(valid, scene, &context, &rh);

        // hits: depth, incidence, id; shadow rays run from the projector to the hit point
        RTCRay8 shadow_rays;
        int shadow_valid[kPacket];
        for (int k = 0; k < kPacket; ++k) {
          shadow_valid[k] = 0;
          if (valid[k] == 0) continue;
          const int object = world.ObjectIndex(rh.hit.instID[0][k], rh.hit.geomID[k]);
          if (object < 0) continue;
          const size_t i = static_cast<size_t>(v0 + k / kTileW) * W + (u0 + k % kTileW);
          const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
          const Eigen::Vector3f normal = world.NormalWorld(
              object, Eigen::Vector3f(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
          const float t = rh.ray.tfar[k];
          out->z_m[i] = t;
          out->cos_incidence[i] = std::abs(normal.dot(d)) / d.norm();
          out->ids[i] = objects[object].id;
          const Eigen::Vector3f to_hit = ir.origin + t * d - projector_world;
          shadow_rays.org_x[k] = projector_world.x();
          shadow_rays.org_y[k] = projector_world.y();
          shadow_rays.org_z[k] = projector_world.z();
          shadow_rays.dir_x[k] = to_hit.x();
          shadow_rays.dir_y[k] = to_hit.y();
          shadow_rays.dir_z[k] = to_hit.z();
          shadow_rays.tnear[k] = 0.0f;
          shadow_rays.tfar[k] = 1.0f - kShadowRayEndFraction;
          shadow_rays.time[k] = 0.0f;
          shadow_rays.mask[k] = static_cast<unsigned>(-1);
          shadow_rays.id[k] = static_cast<unsigned>(k);
          shadow_rays.flags[k] = 0;
          shadow_valid[k] = -1;
        }
        if (!shadow) continue;
        rtcOccluded8(shadow_valid, scene, &context, &shadow_rays);
        for (int k = 0; k < kPacket; ++k) {
          if (shadow_valid[k] == 0 || shadow_rays.tfar[k] >= 0.0f) continue;  // -inf: occluded
          out->shadowed[static_cast<size_t>(v0 + k / kTileW) * W + (u0 + k % kTileW)] = 1;
        }
      }
    }
  });
}

// step 3: RGB rays: colour, and noise-free depth and ids in the RGB camera
void CastRgbRays(const WorldSnapshot& world,
                 const RayCamera& camera,
                 const KinectNoiseConfig& noise,
                 std::uint64_t rgb_seed,
                 tbb::task_arena& arena,
                 RgbImage* rgb,
                 RgbSamples* out) {
  const int W = camera.K.width;
  const int H = camera.K.height;
  const size_t n = static_cast<size_t>(W) * H;
  rgb->width = W;
  rgb->height = H;
  rgb->rgb.assign(3 * n, 0);
  out->z_m.assign(n, 0.0f);
  out->ids.assign(n, 0);
  const RTCScene scene = world.embree_scene().get();
  const scenes::Scene& scene_model = world.model().scene();
  const Eigen::Vector3f to_light = -scene_model.light_dir_world.normalized().cast<float>();
  const float ambient = static_cast<float>(scene_model.ambient);
  const int tile_rows = (H + kTileH - 1) / kTileH;
  ParallelRows(arena, tile_rows, kRowsPerTask / kTileH, [&](int begin, int end) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int tv = begin; tv < end; ++tv) {
      const int v0 = tv * kTileH;
      for (int u0 = 0; u0 < W; u0 += kTileW) {
        RTCRayHit8 rh;
        int valid[kPacket];
        FillPacket(camera, u0, v0, &rh, valid);
        rtcIntersect8(valid, scene, &context, &rh);
        for (int k = 0; k < kPacket; ++k) {
          if (valid[k] == 0) continue;
          const int object = world.ObjectIndex(rh.hit.instID[0][k], rh.hit.geomID[k]);
          if (object < 0) continue;
          const size_t i = static_cast<size_t>(v0 + k / kTileW) * W + (u0 + k % kTileW);
          out->z_m[i] = rh.ray.tfar[k];
          out->ids[i] = scene_model.objects[object].id;
          // lambertian shading with the normal turned towards the camera
          const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
          Eigen::Vector3f normal = world.NormalWorld(
              object, Eigen::Vector3f(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]));
          if (normal.dot(d) > 0.0f) normal = -normal;
          const float light = ambient + (1.0f - ambient) * std::max(0.0f, normal.dot(to_light));
          const Eigen::Vector3f albedo =
              world.Albedo(object, rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k]);
          for (int c = 0; c < 3; ++c) {
            rgb->rgb[3 * i + c] = static_cast<std::uint8_t>(
                std::clamp(std::lround(255.0f * albedo[c] * light), 0L, 255L));
          }
        }
      }
      // sensor noise, one generator per image row
      if (noise.rgb_sigma <= 0.0) continue;
      for (int v = v0; v < std::min(v0 + kTileH, H); ++v) {
        Rng rng(DeriveSeed(rgb_seed, static_cast<std::uint64_t>(v)));
        std::uint8_t* row = &rgb->rgb[3 * static_cast<size_t>(v) * W];
        for (int j = 0; j < 3 * W; ++j) {
          const double value = row[j] + noise.rgb_sigma * ApproxGaussian(rng);
          row[j] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
        }
      }
    }
  });
}

// the disparity jump that separates two surfaces, in 1/Z [1/m] (disparity d = f b / Z)
float JumpInverseDepth(const KinectConfig& config) {
  return static_cast<float>(config.edges.jump_disparity_px /
                            (config.ir_intrinsics.fx * config.projector_baseline_m));
}

// step 2a: the pixels with a return: hit, lit by the projector, not too grazing, in range
std::vector<float> ValidInverseDepth(const KinectConfig& config,
                                     const IrSamples& ir,
                                     tbb::task_arena& arena) {
  const int W = config.ir_intrinsics.width;
  const int H = config.ir_intrinsics.height;
  const float cos_max =
      static_cast<float>(std::cos(config.max_incidence_deg * std::numbers::pi / 180.0));
  const float min_z = static_cast<float>(config.min_depth_m);
  const float max_z = static_cast<float>(config.max_depth_m);
  std::vector<float> inv(static_cast<size_t>(W) * H, 0.0f);
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) {
    for (size_t i = static_cast<size_t>(begin) * W; i < static_cast<size_t>(end) * W; ++i) {
      const float z = ir.z_m[i];
      if (z < min_z || z > max_z || ir.shadowed[i] != 0 || ir.cos_incidence[i] < cos_max) continue;
      inv[i] = 1.0f / z;
    }
  });
  return inv;
}

// step 2b: the pixels near a discontinuity: their correlation window holds another surface (a
// disparity jump) or no return
std::vector<std::uint8_t> FindEdges(const KinectConfig& config,
                                    const std::vector<float>& inv,
                                    tbb::task_arena& arena) {
  const int W = config.ir_intrinsics.width;
  const int H = config.ir_intrinsics.height;
  const int r = config.edges.window_px / 2;
  const float jump = JumpInverseDepth(config);
  const size_t n = static_cast<size_t>(W) * H;

  // window min and max of 1/Z (0 = no return), separably: rows, then columns
  std::vector<float> row_min(n), row_max(n);
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const float* in = &inv[static_cast<size_t>(v) * W];
      for (int u = 0; u < W; ++u) {
        float lo = in[u], hi = in[u];
        for (int x = std::max(0, u - r); x <= std::min(W - 1, u + r); ++x) {
          lo = std::min(lo, in[x]);
          hi = std::max(hi, in[x]);
        }
        row_min[static_cast<size_t>(v) * W + u] = lo;
        row_max[static_cast<size_t>(v) * W + u] = hi;
      }
    }
  });
  std::vector<std::uint8_t> near_edge(n, 0);
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const int y0 = std::max(0, v - r);
      const int y1 = std::min(H - 1, v + r);
      for (int u = 0; u < W; ++u) {
        const size_t i = static_cast<size_t>(v) * W + u;
        if (inv[i] == 0.0f) continue;
        float lo = inv[i], hi = inv[i];
        for (int y = y0; y <= y1; ++y) {
          lo = std::min(lo, row_min[static_cast<size_t>(y) * W + u]);
          hi = std::max(hi, row_max[static_cast<size_t>(y) * W + u]);
        }
        near_edge[i] = hi - lo > jump ? 1 : 0;
      }
    }
  });
  return near_edge;
}

// step 2c: correlation-window effects at the edge pixels. A pixel keeps its depth only if
// `min_support` of its window is on its own surface (else the window does not match: a hole);
// between min_support and mixed_support it reports the window's mean disparity with probability
// mixed_probability (a mixed pixel).
std::vector<float> ApplyEdgeEffects(const KinectConfig& config,
                                    const std::vector<float>& inv,
                                    const std::vector<std::uint8_t>& near_edge,
                                    std::uint64_t edge_seed,
                                    tbb::task_arena& arena) {
  const int W = config.ir_intrinsics.width;
  const int H = config.ir_intrinsics.height;
  const KinectEdgeConfig& e = config.edges;
  const int r = e.window_px / 2;
  const float jump = JumpInverseDepth(config);
  std::vector<float> out = inv;
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      Rng rng(DeriveSeed(edge_seed, static_cast<std::uint64_t>(v)));
      const int y0 = std::max(0, v - r);
      const int y1 = std::min(H - 1, v + r);
      for (int u = 0; u < W; ++u) {
        const size_t i = static_cast<size_t>(v) * W + u;
        if (near_edge[i] == 0) continue;  // one smooth surface: the common case
        const float c = inv[i];
        // the support of this pixel's surface in its window
        const int x0 = std::max(0, u - r);
        const int x1 = std::min(W - 1, u + r);
        int same = 0, total = 0, returns = 0;
        float sum = 0.0f;
        for (int y = y0; y <= y1; ++y) {
          const float* in = &inv[static_cast<size_t>(y) * W];
          for (int x = x0; x <= x1; ++x) {
            ++total;
            if (in[x] == 0.0f) continue;
            ++returns;
            sum += in[x];
            if (std::abs(in[x] - c) <= jump) ++same;
          }
        }
        const double support = static_cast<double>(same) / total;
        if (support < e.min_support) {
          out[i] = 0.0f;  // the window does not match: a hole
        } else if (support < e.mixed_support && rng.Uniform() < e.mixed_probability) {
          out[i] = sum / static_cast<float>(returns);  // a mixed pixel between the surfaces
        }
      }
    }
  });
  return out;
}

// step 2d: lateral noise near edges, axial noise in 1/Z, quantisation; depth [m] in the IR camera
DepthImage FormDepth(const KinectConfig& config,
                     const IrSamples& ir,
                     const std::vector<float>& inv,
                     const std::vector<std::uint8_t>& near_edge,
                     std::uint64_t depth_seed,
                     tbb::task_arena& arena) {
  const int W = config.ir_intrinsics.width;
  const int H = config.ir_intrinsics.height;
  const KinectNoiseConfig& noise = config.noise;
  const KinectQuantisationConfig& q = config.quantisation;
  const double quantisation_var = q.enabled && noise.axial_sigma_includes_quantisation
                                      ? q.step_inv_m * q.step_inv_m / 12.0
                                      : 0.0;
  DepthImage depth;
  depth.width = W;
  depth.height = H;
  depth.depth_m.assign(static_cast<size_t>(W) * H, 0.0f);
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      Rng rng(DeriveSeed(depth_seed, static_cast<std::uint64_t>(v)));
      for (int u = 0; u < W; ++u) {
        size_t i = static_cast<size_t>(v) * W + u;
        // lateral noise moves depth edges: the pixel reports the disparity sigma_L px away
        if (noise.lateral && !near_edge.empty() && near_edge[i] != 0) {
          const double theta = std::acos(std::min(1.0f, ir.cos_incidence[i]));
          const double sigma_px = LateralSigmaPx(noise, theta);
          const int su =
              std::clamp(u + static_cast<int>(std::lround(sigma_px * rng.Gaussian())), 0, W - 1);
          const int sv =
              std::clamp(v + static_cast<int>(std::lround(sigma_px * rng.Gaussian())), 0, H - 1);
          i = static_cast<size_t>(sv) * W + su;
        }
        double d = inv[i];
        if (d == 0.0) continue;
        // axial noise in 1/Z: sigma_d = sigma_z / z^2, less the quantisation's own share
        if (noise.axial) {
          const double z = 1.0 / d;
          const double theta = std::acos(std::min(1.0f, ir.cos_incidence[i]));
          const double sigma_d = InverseDepthSigma(AxialSigmaM(noise, z, theta), z);
          const double var = sigma_d * sigma_d - quantisation_var;
          if (var > 0.0) d += std::sqrt(var) * rng.Gaussian();
        }
        // 11-bit raw disparity and whole millimetres
        const double z = q.enabled ? QuantiseInverseDepth(q, d) : (d > 0.0 ? 1.0 / d : 0.0);
        if (z < config.min_depth_m || z > config.max_depth_m) continue;
        depth.depth_m[static_cast<size_t>(v) * W + u] = static_cast<float>(z);
      }
    }
  });
  return depth;
}

// step 4: forward re-projection of IR depth into the RGB camera, nearest surface wins
DepthImage RegisterToRgb(const KinectConfig& config,
                         const DepthImage& depth_ir,
                         tbb::task_arena& arena) {
  const CameraIntrinsics& Ki = config.ir_intrinsics;
  const CameraIntrinsics& Kr = config.rgb_intrinsics;
  const Eigen::Isometry3d T_rgb_ir = config.T_ir_rgb.inverse();
  const bool round_mm = config.quantisation.enabled && config.quantisation.round_to_mm;
  constexpr std::uint32_t kEmpty = 0x7F800000u;  // +inf: bit patterns of positive floats sort
  std::vector<std::uint32_t> zbuffer(static_cast<size_t>(Kr.width) * Kr.height, kEmpty);
  ParallelRows(arena, Ki.height, kRowsPerTask, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      for (int u = 0; u < Ki.width; ++u) {
        const double z = depth_ir.depth_m[static_cast<size_t>(v) * Ki.width + u];
        if (z == 0.0) continue;
        const Eigen::Vector3d p_ir((u - Ki.cx) / Ki.fx * z, (v - Ki.cy) / Ki.fy * z, z);
        const Eigen::Vector3d p_rgb = T_rgb_ir * p_ir;
        if (!(p_rgb.z() > 0.0)) continue;
        const long ur = std::lround(Kr.fx * p_rgb.x() / p_rgb.z() + Kr.cx);
        const long vr = std::lround(Kr.fy * p_rgb.y() / p_rgb.z() + Kr.cy);
        if (ur < 0 || vr < 0 || ur >= Kr.width || vr >= Kr.height) continue;
        const double z_rgb = round_mm ? std::round(p_rgb.z() * 1000.0) / 1000.0 : p_rgb.z();
        const float zf = static_cast<float>(z_rgb);
        std::uint32_t bits;
        std::memcpy(&bits, &zf, sizeof bits);
        std::atomic_ref<std::uint32_t> cell(zbuffer[static_cast<size_t>(vr) * Kr.width + ur]);
        std::uint32_t current = cell.load(std::memory_order_relaxed);
        while (bits < current &&
               !cell.compare_exchange_weak(current, bits, std::memory_order_relaxed)) {
        }
      }
    }
  });
  DepthImage out;
  out.width = Kr.width;
  out.height = Kr.height;
  out.depth_m.resize(zbuffer.size());
  for (size_t i = 0; i < zbuffer.size(); ++i) {
    if (zbuffer[i] == kEmpty) {
      out.depth_m[i] = 0.0f;
    } else {
      std::memcpy(&out.depth_m[i], &zbuffer[i], sizeof(float));
    }
  }
  return out;
}

}  // namespace

KinectSensor::KinectSensor(const KinectConfig& config, const WorldModel& world, int threads)
    : config_(config), world_(world) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (threads < 0) throw std::invalid_argument("KinectSensor: threads must be >= 0");
  workers_ = std::make_unique<Workers>(threads);
}

KinectSensor::~KinectSensor() = default;

KinectCapture KinectSensor::Capture(const Pose& T_world_ir,
                                    TimestampNs t_ns,
                                    std::uint64_t seed,
                                    std::uint64_t frame_index) const {
  tbb::task_arena& arena = workers_->arena;
  const KinectConfig& c = config_;
  const WorldSnapshot world = world_.SceneAt(t_ns);

  // ir camera: depth, incidence and ids, and the projector's shadow
  const RayCamera ir = MakeRayCamera(T_world_ir, c.ir_intrinsics);
  const Eigen::Vector3f projector_world =
      (T_world_ir * Eigen::Vector3d(c.projector_baseline_m, 0.0, 0.0)).cast<float>();
  IrSamples samples;
  CastIrRays(world, ir, projector_world, c.projector_shadow, arena, &samples);

  // depth formation in the ir camera: dropout, window edges, lateral and axial noise, raw grid
  std::vector<float> inv = ValidInverseDepth(c, samples, arena);
  std::vector<std::uint8_t> near_edge;
  if (c.edges.enabled || c.noise.lateral) near_edge = FindEdges(c, inv, arena);
  if (c.edges.enabled) {
    inv = ApplyEdgeEffects(c, inv, near_edge, DeriveSeed(seed, kStreamEdges, frame_index), arena);
  }
  DepthImage depth_ir =
      FormDepth(c, samples, inv, near_edge, DeriveSeed(seed, kStreamDepth, frame_index), arena);

  // rgb camera: colour, plus noise-free depth and ids for registered truth
  KinectCapture capture;
  RgbSamples rgb_samples;
  const RayCamera rgb = MakeRayCamera(T_world_ir * c.T_ir_rgb, c.rgb_intrinsics);
  CastRgbRays(world,
              rgb,
              c.noise,
              DeriveSeed(seed, kStreamRgb, frame_index),
              arena,
              &capture.rgb,
              &rgb_samples);

  // registration: depth and truth in the rgb camera, or both left in the ir camera
  if (c.register_depth) {
    capture.depth = RegisterToRgb(c, depth_ir, arena);
    capture.truth_depth = {
        c.rgb_intrinsics.width, c.rgb_intrinsics.height, std::move(rgb_samples.z_m)};
    capture.labels = {c.rgb_intrinsics.width, c.rgb_intrinsics.height, std::move(rgb_samples.ids)};
  } else {
    capture.depth = std::move(depth_ir);
    capture.truth_depth = {c.ir_intrinsics.width, c.ir_intrinsics.height, std::move(samples.z_m)};
    capture.labels = {c.ir_intrinsics.width, c.ir_intrinsics.height, std::move(samples.ids)};
  }
  capture.intrinsics = depth_intrinsics();
  capture.T_ir_camera = T_ir_camera();
  return capture;
}

}  // namespace rgbdlab::sim
