#pragma once

/// Step 1 of a Kinect capture: the ir camera's rays. Each pixel's depth along its ray, the |cos|
/// of its incidence angle and the object id; and 1/Z of the pixels with a return: those hit, in
/// [min_depth_m, max_depth_m], not more grazing than max_incidence_deg, and lit by the projector
/// (kinect_projector_shadow.hpp, when projector_shadow).
///
/// Its config part: KinectConfig::ir_intrinsics, min_depth_m, max_depth_m, max_incidence_deg and
/// the projector's fields.

#include <tbb/task_arena.h>

#include "core/types.hpp"
#include "sim/sensors/kinect_config.hpp"
#include "sim/sensors/kinect_workspace.hpp"

namespace rgbdlab::sim {
class WorldSnapshot;
}  // namespace rgbdlab::sim

namespace rgbdlab::sim::kinect {

/// Casts the ir rays seen from `T_world_ir` into `world`: fills `ws->z_ir`, `cos_ir`, `ids_ir` and
/// `inv` (0 where there is no return). `ws` must be sized for the ir image (Workspace::Resize).
void CastIrRays(const KinectConfig& config,
                const WorldSnapshot& world,
                const Pose& T_world_ir,
                tbb::task_arena& arena,
                Workspace* ws);

}  // namespace rgbdlab::sim::kinect
