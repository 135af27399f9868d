#pragma once

/// Step 4 of a Kinect capture: depth-to-rgb registration, as TUM RGB-D records it. Each ir
/// pixel's measured point, p_rgb = T_rgb_ir * (x z, y z, z), lands in the rgb pixel nearest to
/// (fx X / Z + cx, fy Y / Z + cy) with depth Z (whole millimetres when the device rounds); a
/// z-buffer keeps the nearest surface; rgb pixels nothing lands in are 0.
///
/// Its config part: KinectConfig::T_ir_rgb, ir_intrinsics, rgb_intrinsics, register_depth, and
/// quantisation.round_to_mm.

#include <cstdint>
#include <utility>

#include <Eigen/Core>
#include <tbb/task_arena.h>

#include "core/types.hpp"
#include "sim/sensors/kinect_config.hpp"
#include "sim/sensors/kinect_workspace.hpp"

namespace rgbdlab::sim::kinect {

/// The maths of the registration's projection for one ir row.
struct RowProjection {
  Eigen::Matrix3f R;     ///< R_rgb_ir.
  Eigen::Vector3f t;     ///< t_rgb_ir [m].
  float fx, fy, cx, cy;  ///< Of the rgb camera [px].
  float cx_ir, inv_fx_ir;
  int width_ir, width, height;  ///< Of the ir row, and of the rgb image [px].
  bool round_mm;                ///< Depth in the rgb camera in whole millimetres.
};

RowProjection MakeRowProjection(const KinectConfig& config);

/// Step 4a, for one ir row at y = (v - cy) / fy with measured depth `z` [m] (0 = none): the rgb
/// cell (row * width + column) of each pixel or kNoCell, its depth there [m], and the rgb rows
/// reached [first, last] (empty: first > last).
std::pair<int, int> ProjectRow(
    const RowProjection& p, float y, const float* z, std::uint32_t* cell, float* z_rgb);

/// Step 4a for ir rows [begin, end) of `ws->depth_ir`: fills `reg_cell`, `reg_z` and `reg_rows`
/// (sized to the ir image's height).
void ProjectToRgbRows(
    const RowProjection& projection, const CameraIntrinsics& Ki, int begin, int end, Workspace* ws);

/// Step 4b, the z-buffer: `*out` (rgb size) = the nearest depth that lands in each rgb cell, 0
/// where none does, from `ws.reg_cell`, `reg_z` and `reg_rows`.
void RegisterToRgb(const KinectConfig& config,
                   tbb::task_arena& arena,
                   const Workspace& ws,
                   DepthImage* out);

}  // namespace rgbdlab::sim::kinect
