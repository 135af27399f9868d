#include "sim/sensors/kinect_registration.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Geometry>

#include "core/vector_clones.hpp"

namespace rgbdlab::sim::kinect {
namespace {

// ProjectRow, inlined into ProjectToRgbRows's clones: one pixel at a time, branch-free
RGBDLAB_INLINE_IN_CLONES std::pair<int, int> ProjectRowInline(const RowProjection& p,
                                                              float y,
                                                              const float* __restrict z,
                                                              std::uint32_t* __restrict cell,
                                                              float* __restrict z_rgb) {
  const Eigen::Matrix3f& R = p.R;
  const float max_u = static_cast<float>(p.width) - 0.5f;
  const float max_v = static_cast<float>(p.height) - 0.5f;
  int lo = p.height, hi = -1;
  for (int u = 0; u < p.width_ir; ++u) {
    const float x = (static_cast<float>(u) - p.cx_ir) * p.inv_fx_ir;
    const float xz = x * z[u], yz = y * z[u];
    // R * (x z, y z, z) + t, in Eigen's order of operations
    const float px = R(0, 0) * xz + R(0, 1) * yz + R(0, 2) * z[u] + p.t.x();
    const float py = R(1, 0) * xz + R(1, 1) * yz + R(1, 2) * z[u] + p.t.y();
    const float pz = R(2, 0) * xz + R(2, 1) * yz + R(2, 2) * z[u] + p.t.z();
    const bool in_front = (z[u] != 0.0f) & (pz > 0.0f);
    const float inv_z = 1.0f / (in_front ? pz : 1.0f);
    const float ur = p.fx * px * inv_z + p.cx;
    const float vr = p.fy * py * inv_z + p.cy;
    const bool in_image = in_front & (ur > -0.5f) & (vr > -0.5f) & (ur < max_u) & (vr < max_v);
    // off-image coordinates are replaced before the conversions, which would overflow
    const int row = static_cast<int>((in_image ? vr : 0.0f) + 0.5f);
    const int col = static_cast<int>((in_image ? ur : 0.0f) + 0.5f);
    lo = std::min(lo, in_image ? row : p.height);
    hi = std::max(hi, in_image ? row : -1);
    cell[u] = in_image ? static_cast<std::uint32_t>(row * p.width + col) : kNoCell;
    const float z_out = in_front ? pz : 0.0f;
    // whole millimetres, half up (pz > 0 where it is used)
    z_rgb[u] =
        p.round_mm ? static_cast<float>(static_cast<int>(z_out * 1000.0 + 0.5) * 1e-3) : z_out;
  }
  return {lo, hi};
}

}  // namespace

RowProjection MakeRowProjection(const KinectConfig& config) {
  const CameraIntrinsics& Ki = config.ir_intrinsics;
  const CameraIntrinsics& Kr = config.rgb_intrinsics;
  const Eigen::Isometry3d T_rgb_ir = config.T_ir_rgb.inverse();
  return RowProjection{.R = T_rgb_ir.linear().cast<float>(),
                       .t = T_rgb_ir.translation().cast<float>(),
                       .fx = static_cast<float>(Kr.fx),
                       .fy = static_cast<float>(Kr.fy),
                       .cx = static_cast<float>(Kr.cx),
                       .cy = static_cast<float>(Kr.cy),
                       .cx_ir = static_cast<float>(Ki.cx),
                       .inv_fx_ir = static_cast<float>(1.0 / Ki.fx),
                       .width_ir = Ki.width,
                       .width = Kr.width,
                       .height = Kr.height,
                       .round_mm = config.quantisation.enabled && config.quantisation.round_to_mm};
}

RGBDLAB_VECTOR_CLONES std::pair<int, int> ProjectRow(
    const RowProjection& p, float y, const float* z, std::uint32_t* cell, float* z_rgb) {
  return ProjectRowInline(p, y, z, cell, z_rgb);
}

RGBDLAB_VECTOR_CLONES void ProjectToRgbRows(const RowProjection& projection,
                                            const CameraIntrinsics& Ki,
                                            int begin,
                                            int end,
                                            Workspace* ws) {
  for (int v = begin; v < end; ++v) {
    const float y = static_cast<float>((v - Ki.cy) / Ki.fy);
    const size_t row = static_cast<size_t>(v) * Ki.width;
    ws->reg_rows[v] =
        ProjectRowInline(projection, y, &ws->depth_ir[row], &ws->reg_cell[row], &ws->reg_z[row]);
  }
}

// each band of rgb rows takes the points that land in it from the ir rows that reach it, nearest
// wins (no atomics; the minimum does not depend on the order)
void RegisterToRgb(const KinectConfig& config,
                   tbb::task_arena& arena,
                   const Workspace& ws,
                   DepthImage* out) {
  const CameraIntrinsics& Ki = config.ir_intrinsics;
  const CameraIntrinsics& Kr = config.rgb_intrinsics;
  constexpr float kEmpty = std::numeric_limits<float>::infinity();
  out->width = Kr.width;
  out->height = Kr.height;
  out->depth_m.resize(static_cast<size_t>(Kr.width) * Kr.height);
  float* const zbuffer = out->depth_m.data();
  ParallelRows(arena, Kr.height, kRowsPerTask, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    const std::uint32_t first = static_cast<std::uint32_t>(begin * Kr.width);
    const std::uint32_t last = static_cast<std::uint32_t>(end * Kr.width);
    // each band starts its own cells at +inf, in parallel and just before it uses them
    std::fill(zbuffer + first, zbuffer + last, kEmpty);
    for (int v = 0; v < Ki.height; ++v) {
      if (ws.reg_rows[v].second < begin || ws.reg_rows[v].first >= end) continue;
      const size_t row = static_cast<size_t>(v) * Ki.width;
      for (int u = 0; u < Ki.width; ++u) {
        const std::uint32_t cell = ws.reg_cell[row + u];
        if (cell < first || cell >= last) continue;  // kNoCell is in no band
        zbuffer[cell] = std::min(zbuffer[cell], ws.reg_z[row + u]);
      }
    }
    std::replace(zbuffer + first, zbuffer + last, kEmpty, 0.0f);
  });
}

}  // namespace rgbdlab::sim::kinect
