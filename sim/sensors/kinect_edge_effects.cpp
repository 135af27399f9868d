#include "sim/sensors/kinect_edge_effects.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/random.hpp"
#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_noise.hpp"

namespace rgbdlab::sim::kinect {
namespace {

// by doubling: with the row padded by r on each side (+inf for the min, -inf for the max), spans
// of 2s are the min of two spans of s, and the window of n = 2r + 1 is the union of two
// overlapping spans of p, the largest power of two <= n (about log2(n) + 1 passes instead of 2r,
// exact: min and max do not round)
RGBDLAB_INLINE_IN_CLONES void WindowMinMaxByDoubling(const float* __restrict in,
                                                     int width,
                                                     int r,
                                                     float* __restrict lo,
                                                     float* __restrict hi,
                                                     float* __restrict min_span,
                                                     float* __restrict max_span) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int n = 2 * r + 1, padded = width + 2 * r;
  std::fill(min_span, min_span + r, kInf);
  std::fill(max_span, max_span + r, -kInf);
  std::copy(in, in + width, min_span + r);
  std::copy(in, in + width, max_span + r);
  std::fill(min_span + r + width, min_span + padded, kInf);
  std::fill(max_span + r + width, max_span + padded, -kInf);
  int span = 1;
  for (; 2 * span <= n; span *= 2) {
    // in place, ascending: element j + span is still of the shorter span when j reads it
    for (int j = 0; j + span < padded; ++j) {
      min_span[j] = std::min(min_span[j], min_span[j + span]);
      max_span[j] = std::max(max_span[j], max_span[j + span]);
    }
  }
  const int second = n - span;  // start of the second span in the window
  for (int u = 0; u < width; ++u) {
    lo[u] = std::min(min_span[u], min_span[u + second]);
    hi[u] = std::max(max_span[u], max_span[u + second]);
  }
}

// lo = min(lo, row_lo) and hi = max(hi, row_hi) over `width` pixels (no aliasing: vectorised)
RGBDLAB_INLINE_IN_CLONES void MinMaxInto(const float* __restrict row_lo,
                                         const float* __restrict row_hi,
                                         int width,
                                         float* __restrict lo,
                                         float* __restrict hi) {
  for (int u = 0; u < width; ++u) {
    lo[u] = std::min(lo[u], row_lo[u]);
    hi[u] = std::max(hi[u], row_hi[u]);
  }
}

// out = min(a, b) and max(a, b) over `width` pixels, separately for the lo and hi rows
RGBDLAB_INLINE_IN_CLONES void MinMaxOf(const float* __restrict a_lo,
                                       const float* __restrict a_hi,
                                       const float* __restrict b_lo,
                                       const float* __restrict b_hi,
                                       int width,
                                       float* __restrict out_lo,
                                       float* __restrict out_hi) {
  for (int u = 0; u < width; ++u) {
    out_lo[u] = std::min(a_lo[u], b_lo[u]);
    out_hi[u] = std::max(a_hi[u], b_hi[u]);
  }
}

// edge = a return whose window spans more than `jump` in 1/Z, over `width` pixels (no aliasing,
// and & rather than &&, whose branch would keep the compiler from vectorising the loop)
RGBDLAB_INLINE_IN_CLONES void EdgeFlags(const float* __restrict inv,
                                        const float* __restrict window_lo,
                                        const float* __restrict window_hi,
                                        int width,
                                        float jump,
                                        std::uint8_t* __restrict edge) {
  for (int u = 0; u < width; ++u) {
    const float span = window_hi[u] - window_lo[u];
    edge[u] = static_cast<std::uint8_t>((inv[u] != 0.0f) & (span > jump));
  }
}

// the window rows of the column pass: `row_min`/`row_max` of image row y
struct WindowRows {
  const float* row_min;
  const float* row_max;
  int width, height;
  const float* lo(int y) const { return &row_min[static_cast<size_t>(y) * width]; }
  const float* hi(int y) const { return &row_max[static_cast<size_t>(y) * width]; }
  // min and max over image rows [y0, y1] (clamped to the image; y0 <= y1)
  RGBDLAB_INLINE_IN_CLONES void Span(int y0, int y1, float* out_lo, float* out_hi) const {
    y0 = std::max(0, y0);
    y1 = std::min(height - 1, y1);
    std::copy_n(lo(y0), width, out_lo);
    std::copy_n(hi(y0), width, out_hi);
    for (int y = y0 + 1; y <= y1; ++y) MinMaxInto(lo(y), hi(y), width, out_lo, out_hi);
  }
};

// the column pass for image rows [begin, end), two rows at a time: rows v and v + 1 share 2r of
// their 2r + 1 window rows
RGBDLAB_VECTOR_CLONES void FlagEdgeRows(const WindowRows& rows,
                                        int r,
                                        float jump,
                                        const float* inv,
                                        int begin,
                                        int end,
                                        std::uint8_t* near_edge) {
  const int W = rows.width, H = rows.height;
  std::vector<float> buffers(4 * static_cast<size_t>(W));
  float* const shared_lo = buffers.data();
  float* const shared_hi = shared_lo + W;
  float* const lo = shared_hi + W;
  float* const hi = lo + W;
  // the window of row v is `shared` and, if it is in the image, row `extra`
  const auto flag = [&](int v, int extra) {
    const float* window_lo = shared_lo;
    const float* window_hi = shared_hi;
    if (extra >= 0 && extra < H) {
      MinMaxOf(shared_lo, shared_hi, rows.lo(extra), rows.hi(extra), W, lo, hi);
      window_lo = lo;
      window_hi = hi;
    }
    const size_t row = static_cast<size_t>(v) * W;
    EdgeFlags(&inv[row], window_lo, window_hi, W, jump, &near_edge[row]);
  };
  int v = begin;
  for (; v + 1 < end; v += 2) {
    rows.Span(v + 1 - r, v + r, shared_lo, shared_hi);
    flag(v, v - r);
    flag(v + 1, v + 1 + r);
  }
  if (v < end) {  // an odd row left over
    rows.Span(v - r, v + r, shared_lo, shared_hi);
    flag(v, -1);
  }
}

// how many returns of a window [x0, x1] x [y0, y1] of `inv` (row stride `width`) are on the
// surface of 1/Z `c` (within `jump`): integer counts without a dependency chain
RGBDLAB_INLINE_IN_CLONES int SameSurfaceInWindow(
    const float* inv, int width, int x0, int x1, int y0, int y1, float c, float jump) {
  int same = 0;
  for (int y = y0; y <= y1; ++y) {
    const float* in = &inv[static_cast<size_t>(y) * width];
    for (int x = x0; x <= x1; ++x) same += (in[x] != 0.0f) & (std::abs(in[x] - c) <= jump);
  }
  return same;
}

// the mean 1/Z of the returns of a window (as SameSurfaceInWindow), summed in row-major order;
// only for the few mixed pixels, since the float sum is a chain of dependent additions
RGBDLAB_INLINE_IN_CLONES float MeanInWindow(
    const float* inv, int width, int x0, int x1, int y0, int y1) {
  int returns = 0;
  float sum = 0.0f;
  for (int y = y0; y <= y1; ++y) {
    const float* in = &inv[static_cast<size_t>(y) * width];
    // branch-free: a pixel without a return adds 0 to the sum (1/Z > 0, so the sum is unchanged)
    for (int x = x0; x <= x1; ++x) {
      returns += in[x] != 0.0f;
      sum += in[x];
    }
  }
  return sum / static_cast<float>(returns);
}

}  // namespace

float JumpInverseDepth(const KinectConfig& config) {
  return static_cast<float>(config.edges.jump_disparity_px /
                            (config.ir_intrinsics.fx * config.projector_baseline_m));
}

void RowWindowMinMax(
    const float* in, int width, int r, float* lo, float* hi, float* min_span, float* max_span) {
  WindowMinMaxByDoubling(in, width, r, lo, hi, min_span, max_span);
}

void FindEdges(const KinectConfig& config, tbb::task_arena& arena, Workspace* ws) {
  const int W = config.ir_intrinsics.width;
  const int H = config.ir_intrinsics.height;
  const int r = config.edges.window_px / 2;
  const float jump = JumpInverseDepth(config);
  const std::vector<float>& inv = ws->inv;

  // window min and max of 1/Z (0 = no return), separably: rows, then columns; the inner loops
  // run along image rows so that the compiler vectorises them
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    std::vector<float> spans(2 * static_cast<size_t>(W + 2 * r));
    for (int v = begin; v < end; ++v) {
      const size_t row = static_cast<size_t>(v) * W;
      WindowMinMaxByDoubling(&inv[row],
                             W,
                             r,
                             &ws->row_min[row],
                             &ws->row_max[row],
                             spans.data(),
                             spans.data() + W + 2 * r);
    }
  });
  const WindowRows rows{ws->row_min.data(), ws->row_max.data(), W, H};
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) {
    FlagEdgeRows(rows, r, jump, inv.data(), begin, end, ws->near_edge.data());
  });
}

void ApplyEdgeEffects(const KinectConfig& config,
                      std::uint64_t edge_seed,
                      tbb::task_arena& arena,
                      Workspace* ws) {
  const int W = config.ir_intrinsics.width;
  const int H = config.ir_intrinsics.height;
  const KinectEdgeConfig& e = config.edges;
  const int r = e.window_px / 2;
  const float jump = JumpInverseDepth(config);
  const std::vector<float>& inv = ws->inv;
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    for (int v = begin; v < end; ++v) {
      RowRng rng(DeriveSeed(edge_seed, static_cast<std::uint64_t>(v)));
      const int y0 = std::max(0, v - r);
      const int y1 = std::min(H - 1, v + r);
      const size_t row = static_cast<size_t>(v) * W;
      std::copy_n(&inv[row], W, &ws->inv_edges[row]);
      for (int u = 0; u < W; ++u) {
        const size_t i = row + u;
        // one smooth surface (the common case): as it was; the flags read eight at a time
        if (u % 8 == 0 && u + 8 <= W) {
          std::uint64_t flags = 0;
          std::memcpy(&flags, &ws->near_edge[i], 8);
          if (flags == 0) {
            u += 7;
            continue;
          }
        }
        if (ws->near_edge[i] == 0) continue;
        // the support of this pixel's surface in its window
        const int x0 = std::max(0, u - r);
        const int x1 = std::min(W - 1, u + r);
        const int same = SameSurfaceInWindow(inv.data(), W, x0, x1, y0, y1, inv[i], jump);
        const double support = static_cast<double>(same) / ((x1 - x0 + 1) * (y1 - y0 + 1));
        if (support < e.min_support) {
          ws->inv_edges[i] = 0.0f;  // the window does not match: a hole
          continue;
        }
        if (support >= e.mixed_support) continue;
        if (rng.Uniform() < e.mixed_probability) {
          ws->inv_edges[i] = MeanInWindow(inv.data(), W, x0, x1, y0, y1);  // a mixed pixel
        }
      }
    }
  });
}

}  // namespace rgbdlab::sim::kinect
