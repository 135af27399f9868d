#include "sim/sensors/kinect_ir_rays.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_projector_shadow.hpp"
#include "sim/sensors/kinect_ray_packets.hpp"

namespace rgbdlab::sim::kinect {
namespace {

// what decides a return, in the ray caster's float
struct ReturnGate {
  float min_z, max_z;  // depth range [m]
  float cos_max;       // |cos| of the largest incidence angle
};

// the ir hits for a packet whose lanes all hit the triangle `t`: |cos| of the incidence angle,
// and 1/Z where the hit is a candidate for a return (else 0); the same operations as lane by lane,
// over arrays, so that the compiler vectorises them
RGBDLAB_INLINE_IN_CLONES void IrLanes(const TriangleLight& t,
                                      const RTCRayHit16& rh,
                                      const ReturnGate& gate,
                                      float* __restrict cos_incidence,
                                      float* __restrict inv) {
  const float min_z = gate.min_z, max_z = gate.max_z, cos_max = gate.cos_max;
  const float nx = t.n.x(), ny = t.n.y(), nz = t.n.z(), squared_norm_n = t.squared_norm_n;
  for (int k = 0; k < kPacket; ++k) {
    const float dx = rh.ray.dir_x[k], dy = rh.ray.dir_y[k], dz = rh.ray.dir_z[k];
    const float z = rh.ray.tfar[k];
    const float n_dot_d = nx * dx + (ny * dy + nz * dz);
    const float c = std::abs(n_dot_d) / std::sqrt(squared_norm_n * (dx * dx + (dy * dy + dz * dz)));
    cos_incidence[k] = c;
    const bool candidate = (z >= min_z) & (z <= max_z) & (c >= cos_max);
    // 1/Z times 1 or 0 rather than a choice, which the compiler would turn into a branch
    inv[k] = (candidate ? 1.0f : 0.0f) * (1.0f / z);
  }
}

// the hits of a packet that hit one triangle (the common case): depth, incidence, id, and 1/Z of
// the candidates for a return, a tile row at a time (whole-vector copies)
RGBDLAB_INLINE_IN_CLONES void StoreOneTriangle(const TriangleLight& t,
                                               const RTCRayHit16& rh,
                                               std::uint16_t id,
                                               const ReturnGate& gate,
                                               size_t first,
                                               int width,
                                               Workspace* ws) {
  alignas(64) float cos_lanes[kPacket], inv_lanes[kPacket];
  IrLanes(t, rh, gate, cos_lanes, inv_lanes);
  for (int r = 0; r < kTileH; ++r) {
    const size_t i = first + static_cast<size_t>(r) * width;
    std::copy_n(&rh.ray.tfar[kTileW * r], kTileW, &ws->z_ir[i]);
    std::copy_n(&cos_lanes[kTileW * r], kTileW, &ws->cos_ir[i]);
    std::fill_n(&ws->ids_ir[i], kTileW, id);
    std::copy_n(&inv_lanes[kTileW * r], kTileW, &ws->inv[i]);
  }
}

// the hits of any other packet, lane by lane
RGBDLAB_INLINE_IN_CLONES void StoreLanes(const WorldSnapshot& world,
                                         const RTCRayHit16& rh,
                                         const int* valid,
                                         const ReturnGate& gate,
                                         int u0,
                                         int v0,
                                         int width,
                                         LastTriangleLight* normals,
                                         Workspace* ws) {
  const auto& objects = world.model().scene().objects;
  const Eigen::Vector3f no_light = Eigen::Vector3f::Zero();  // the ir rays need the normal only
  for (int k = 0; k < kPacket; ++k) {
    if (valid[k] == 0) continue;
    const size_t i = static_cast<size_t>(v0 + k / kTileW) * width + (u0 + k % kTileW);
    ws->z_ir[i] = 0.0f;
    ws->cos_ir[i] = 0.0f;
    ws->ids_ir[i] = 0;
    ws->inv[i] = 0.0f;
    const int object = world.ObjectIndex(rh.hit.instID[0][k], rh.hit.geomID[k]);
    if (object < 0) continue;
    const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
    const TriangleLight& t = normals->Of(world, object, rh, k, no_light);
    const float z = rh.ray.tfar[k];
    const float cos_incidence =
        std::abs(t.n.dot(d)) / std::sqrt(t.squared_norm_n * d.squaredNorm());
    ws->z_ir[i] = z;
    ws->cos_ir[i] = cos_incidence;
    ws->ids_ir[i] = objects[object].id;
    if (z < gate.min_z || z > gate.max_z || cos_incidence < gate.cos_max) continue;
    ws->inv[i] = 1.0f / z;
  }
}

}  // namespace

void CastIrRays(const KinectConfig& config,
                const WorldSnapshot& world,
                const Pose& T_world_ir,
                tbb::task_arena& arena,
                Workspace* ws) {
  const RayCamera ir = MakeRayCamera(T_world_ir, config.ir_intrinsics);
  const float fb_px_m = ProjectorDisparityScalePxM(config);
  const ReturnGate gate{
      .min_z = static_cast<float>(config.min_depth_m),
      .max_z = static_cast<float>(config.max_depth_m),
      .cos_max = static_cast<float>(std::cos(config.max_incidence_deg * std::numbers::pi / 180.0))};
  const int W = ir.K.width;
  const int H = ir.K.height;
  const RTCScene scene = world.embree_scene().get();
  const auto& objects = world.model().scene().objects;
  const Eigen::Vector3f no_light = Eigen::Vector3f::Zero();  // the ir rays need the normal only
  ParallelTileRows(arena, H, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    RTCIntersectContext context = CoherentContext();
    LastTriangleLight normals;
    RTCRayHit16 rh;
    InitPacket(ir, &rh);
    std::vector<float> shadow_scratch(4 * static_cast<size_t>(W));
    for (int tv = begin; tv < end; ++tv) {
      const int v0 = tv * kTileH;
      for (int u0 = 0; u0 < W; u0 += kTileW) {
        alignas(64) int valid[kPacket];
        FillPacket(ir, u0, v0, &rh, valid);
        rtcIntersect16(valid, scene, &context, &rh);
        // hits: at once when the packet hit one triangle, else lane by lane
        const int object0 =
            OneTriangle(rh, valid) ? world.ObjectIndex(rh.hit.instID[0][0], rh.hit.geomID[0]) : -2;
        if (object0 >= 0) {
          const TriangleLight& t = normals.Of(world, object0, rh, 0, no_light);
          const size_t first = static_cast<size_t>(v0) * W + u0;
          StoreOneTriangle(t, rh, objects[object0].id, gate, first, W, ws);
        } else {
          StoreLanes(world, rh, valid, gate, u0, v0, W, &normals, ws);
        }
      }
      // the projector's shadow, once the tile row's image rows are complete
      if (!config.projector_shadow) continue;
      static_assert(kTileH == 2);
      const size_t row_a = static_cast<size_t>(v0) * W;
      const size_t row_b = v0 + 1 < H ? row_a + W : row_a;  // a last odd row: scanned twice
      ShadowRowPair(fb_px_m,
                    &ws->z_ir[row_a],
                    &ws->inv[row_a],
                    &ws->z_ir[row_b],
                    &ws->inv[row_b],
                    W,
                    shadow_scratch.data());
    }
  });
}

}  // namespace rgbdlab::sim::kinect
