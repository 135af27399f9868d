#pragma once

/// Step 2a and 2b of a Kinect capture: the block-matching correlation window at depth
/// discontinuities [Khoshelham]. A pixel is near an edge when its window (window_px square) holds
/// another surface (1/Z differs by more than jump_disparity_px of disparity) or no return. There, a
/// pixel keeps its depth only if `min_support` of its window is on its own surface (else the window
/// does not match: a hole); between min_support and mixed_support it reports the window's mean
/// disparity with probability mixed_probability (a mixed pixel).
///
/// Its config part: KinectEdgeConfig (KinectConfig::edges), with the ir camera's fx and the
/// projector baseline for the disparity scale.

#include <cstdint>

#include <tbb/task_arena.h>

#include "sim/sensors/kinect_config.hpp"
#include "sim/sensors/kinect_workspace.hpp"

namespace rgbdlab::sim::kinect {

/// The disparity jump that separates two surfaces, in 1/Z [1/m]: jump_disparity_px / (f b)
/// (disparity d = f b / Z).
float JumpInverseDepth(const KinectConfig& config);

/// Min and max of `in` over [u - r, u + r] of each pixel u of a row of `width` (the window
/// clamped to the row), into `lo` and `hi`. `min_span`, `max_span`: scratch of width + 2r.
void RowWindowMinMax(
    const float* in, int width, int r, float* lo, float* hi, float* min_span, float* max_span);

/// Step 2a: `ws->near_edge` = 1 for the returns of `ws->inv` whose window spans more than the
/// jump in 1/Z (a pixel without a return counts as 1/Z = 0), else 0. Uses `row_min`, `row_max`.
void FindEdges(const KinectConfig& config, tbb::task_arena& arena, Workspace* ws);

/// Step 2b: `ws->inv_edges` = `ws->inv` with the holes (0) and mixed pixels (the window's mean
/// 1/Z of its returns) of the pixels near an edge. `edge_seed` seeds the mixed pixels' draws, a
/// generator per image row.
void ApplyEdgeEffects(const KinectConfig& config,
                      std::uint64_t edge_seed,
                      tbb::task_arena& arena,
                      Workspace* ws);

}  // namespace rgbdlab::sim::kinect
