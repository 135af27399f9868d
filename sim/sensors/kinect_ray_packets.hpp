#pragma once

/// The primary rays of the Kinect's cameras (ir and rgb): Embree 16-ray packets over 8x2 pixel
/// tiles, the rows of tiles in parallel, and the per-triangle normal and light that neighbouring
/// lanes share. Internal to sim/sensors (and its tests): it includes Embree.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "core/geometry/embree_scene.hpp"
#include "core/types.hpp"
#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_workspace.hpp"
#include "sim/world/world_model.hpp"

namespace rgbdlab::sim::kinect {

// ray packets cover 8x2 pixel tiles (Embree's 16-wide packets, coherent rays; 30 % faster than
// 8-wide ones on AVX-512 machines, and as fast elsewhere)
constexpr int kTileW = 8;
constexpr int kTileH = 2;
constexpr int kPacket = kTileW * kTileH;

/// The pinhole rays of one camera in the world frame: the direction of pixel (u, v) is
/// R_world_camera * ((u - cx) / fx, (v - cy) / fy, 1), so the hit distance is the depth z.
struct RayCamera {
  Eigen::Vector3f origin;  ///< Of the camera, in the world frame [m].
  Eigen::Matrix3f R;       ///< R_world_camera.
  CameraIntrinsics K;
  float cx, cy, inv_fx, inv_fy;
};

RayCamera MakeRayCamera(const Pose& T_world_camera, const CameraIntrinsics& K);

/// Runs body(tile_row_begin, tile_row_end) over the rows of kTileH-high tiles of an image of
/// `height` rows.
template <typename Body>
void ParallelTileRows(tbb::task_arena& arena, int height, const Body& body) {
  ParallelRows(arena, (height + kTileH - 1) / kTileH, kRowsPerTask / kTileH, body);
}

/// The fields of a packet's rays that are the same for every tile of a camera (Embree writes
/// only tfar and the hit).
void InitPacket(const RayCamera& camera, RTCRayHit16* rh);

/// An intersection context for the coherent primary rays of a camera's tiles.
RTCIntersectContext CoherentContext();

/// Fills the rest of a packet (InitPacket made) for the tile whose top-left pixel is (u0, v0),
/// and the lane validity (plain scalar code per lane on local copies, which the packet's float
/// stores cannot alias, so that the compiler vectorises it).
RGBDLAB_INLINE_IN_CLONES void FillPacket(
    const RayCamera& camera, int u0, int v0, RTCRayHit16* rh, int* valid) {
  const Eigen::Matrix3f R = camera.R;
  const float cx = camera.cx, cy = camera.cy, inv_fx = camera.inv_fx, inv_fy = camera.inv_fy;
  const int width = camera.K.width, height = camera.K.height;
  for (int k = 0; k < kPacket; ++k) {
    const int u = u0 + k % kTileW;
    const int v = v0 + k / kTileW;
    valid[k] = (u < width && v < height) ? -1 : 0;
    const float x = (static_cast<float>(u) - cx) * inv_fx;
    const float y = (static_cast<float>(v) - cy) * inv_fy;
    rh->ray.dir_x[k] = R(0, 2) + x * R(0, 0) + y * R(0, 1);
    rh->ray.dir_y[k] = R(1, 2) + x * R(1, 0) + y * R(1, 1);
    rh->ray.dir_z[k] = R(2, 2) + x * R(2, 0) + y * R(2, 1);
    rh->ray.tfar[k] = std::numeric_limits<float>::infinity();
    rh->hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh->hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
}

/// True when all lanes of a packet are valid and hit the same triangle.
RGBDLAB_INLINE_IN_CLONES bool OneTriangle(const RTCRayHit16& rh, const int* valid) {
  // an or of differences and an and of validity over whole words: the loop vectorises
  unsigned differ = 0, all_valid = ~0u;
  for (int k = 0; k < kPacket; ++k) {
    differ |= (rh.hit.geomID[k] ^ rh.hit.geomID[0]) | (rh.hit.instID[0][k] ^ rh.hit.instID[0][0]) |
              (rh.hit.primID[k] ^ rh.hit.primID[0]);
    all_valid &= static_cast<unsigned>(valid[k]);
  }
  return differ == 0 && all_valid != 0;
}

/// The normal of a triangle in the world frame (unnormalised, as Embree's Ng), its norm, and the
/// cosine to `to_light` before it is turned towards the camera: the same for all its pixels.
struct TriangleLight {
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  float squared_norm_n = 1.0f;
  float norm_n = 1.0f;
  float n_dot_l = 0.0f;
};

/// The TriangleLight of the last triangle hit, recomputed only when the hit triangle changes
/// (neighbouring pixels mostly see the same one).
class LastTriangleLight {
 public:
  const TriangleLight& Of(const WorldSnapshot& world,
                          int object,
                          const RTCRayHit16& rh,
                          int k,
                          const Eigen::Vector3f& to_light) {
    const unsigned prim = rh.hit.primID[k];
    if (object == object_ && prim == prim_) return light_;
    object_ = object;
    prim_ = prim;
    light_.n = world.R_world_object(object) *
               Eigen::Vector3f(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]);
    light_.squared_norm_n = light_.n.squaredNorm();
    light_.norm_n = std::sqrt(light_.squared_norm_n);
    light_.n_dot_l = light_.n.dot(to_light) / light_.norm_n;
    return light_;
  }

 private:
  int object_ = -1;
  unsigned prim_ = 0;
  TriangleLight light_;
};

}  // namespace rgbdlab::sim::kinect
