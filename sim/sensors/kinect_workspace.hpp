#pragma once

/// What the stages of a Kinect capture share: the scratch images of one capture (kept between
/// captures to spare the allocations) and the row-parallel loop they all run in.

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace rgbdlab::sim::kinect {

/// Image rows per parallel task.
constexpr int kRowsPerTask = 8;
/// Registration: an ir pixel that lands in no rgb cell.
constexpr std::uint32_t kNoCell = std::numeric_limits<std::uint32_t>::max();

/// The scratch images of one capture, row-major; "ir" images are of the ir camera, "rgb" ones of
/// the rgb camera.
struct Workspace {
  std::vector<float> z_ir;              ///< Depth along each ir ray [m], 0 = nothing hit.
  std::vector<float> cos_ir;            ///< |cos| of the incidence angle.
  std::vector<std::uint16_t> ids_ir;    ///< Object id, 0 = nothing.
  std::vector<float> inv;               ///< 1/Z of pixels with a return [1/m], 0 = none.
  std::vector<float> inv_edges;         ///< `inv` after the correlation-window effects.
  std::vector<float> row_min, row_max;  ///< 1/Z over each pixel's window row.
  std::vector<std::uint8_t> near_edge;  ///< 1 where the window straddles a discontinuity.
  std::vector<float> depth_ir;          ///< Measured depth in the ir camera [m], 0 = none.
  std::vector<float> z_rgb;             ///< Depth along each rgb ray (unregistered scratch).
  std::vector<std::uint16_t> ids_rgb;   ///< Object id of each rgb pixel (unregistered scratch).
  std::vector<std::uint32_t> reg_cell;  ///< Registration: rgb cell of each ir pixel, or kNoCell.
  std::vector<float> reg_z;             ///< And its depth there [m].
  std::vector<std::pair<int, int>> reg_rows;  ///< Rgb rows [first, last] each ir row reaches.

  /// Sizes the images for `n_ir` ir and `n_rgb` rgb pixels (reg_rows is sized by FormDepth).
  void Resize(size_t n_ir, size_t n_rgb) {
    for (auto* v : {&z_ir, &cos_ir, &inv, &inv_edges, &row_min, &row_max, &depth_ir}) {
      v->resize(n_ir);
    }
    ids_ir.resize(n_ir);
    reg_cell.resize(n_ir);
    reg_z.resize(n_ir);
    near_edge.resize(n_ir);
    z_rgb.resize(n_rgb);
    ids_rgb.resize(n_rgb);
  }
};

/// Runs body(row_begin, row_end) over [0, rows) on the arena's threads, `grain` rows per task.
template <typename Body>
void ParallelRows(tbb::task_arena& arena, int rows, int grain, const Body& body) {
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, rows, grain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  });
}

}  // namespace rgbdlab::sim::kinect
