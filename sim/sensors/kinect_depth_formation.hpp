#pragma once

/// Step 2c of a Kinect capture: depth formation in the ir camera. Lateral noise moves depth edges
/// (a pixel near one reports the disparity of the pixel sigma_L px away, [Nguyen] eq. (3)); axial
/// noise is added in 1/Z with sigma_z / z^2 ([Nguyen] eq. (1)-(2)), less the quantisation's own
/// share when the model's sigma includes it; the result is snapped to the 11-bit raw disparity
/// grid, 1/Z = offset_inv_m - raw * step_inv_m, and reported in whole millimetres ([OpenNI]), so
/// neighbouring depth levels are step_inv_m * Z^2 apart. Out of range or off the grid: 0.
///
/// Its config part: KinectNoiseConfig (axial, lateral), KinectQuantisationConfig, and
/// KinectConfig::min_depth_m / max_depth_m. When registering, the rows are projected into the rgb
/// camera as they are formed (kinect_registration.hpp).

#include <cstdint>
#include <vector>

#include <tbb/task_arena.h>

#include "sim/sensors/kinect_config.hpp"
#include "sim/sensors/kinect_workspace.hpp"

namespace rgbdlab::sim::kinect {

/// The depth [m] the device reports for each raw disparity in [0, raw_invalid]: 0 off the grid,
/// out of [min_depth_m, max_depth_m], and for raw_invalid (no measurement).
std::vector<float> DepthOfRawTable(const KinectConfig& config);

/// Forms `ws->depth_ir` [m] from `ws->inv_edges` (edges enabled) or `ws->inv`, `ws->cos_ir` and
/// `ws->near_edge` (read only with lateral noise). `depth_of_raw`: DepthOfRawTable(config).
/// `depth_seed` seeds a normal generator per image row. When `config.register_depth`, also fills
/// `ws->reg_cell`, `reg_z` and `reg_rows` (ProjectToRgbRows).
void FormDepth(const KinectConfig& config,
               const std::vector<float>& depth_of_raw,
               std::uint64_t depth_seed,
               tbb::task_arena& arena,
               Workspace* ws);

}  // namespace rgbdlab::sim::kinect
