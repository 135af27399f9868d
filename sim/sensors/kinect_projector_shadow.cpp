#include "sim/sensors/kinect_projector_shadow.hpp"

#include <algorithm>
#include <limits>

#include "core/vector_clones.hpp"

namespace rgbdlab::sim::kinect {
namespace {

// the projector column of every pixel of a row and its shadow threshold, in a loop that the
// compiler vectorises (a division per pixel)
RGBDLAB_INLINE_IN_CLONES void ShadowColumns(float fb_px_m,
                                            const float* __restrict z,
                                            int width,
                                            float* __restrict column,
                                            float* __restrict threshold) {
  for (int u = 0; u < width; ++u) {
    // for every pixel (the scan skips those without a hit): no choice, which the compiler would
    // turn into a branch; the floor only keeps the division finite where z is 0
    const float projector_col = static_cast<float>(u) - fb_px_m / std::max(z[u], 1e-6f);
    column[u] = projector_col;
    threshold[u] = projector_col - kShadowTolerancePx;
  }
}

}  // namespace

float ProjectorDisparityScalePxM(const KinectConfig& config) {
  return static_cast<float>(config.ir_intrinsics.fx * config.projector_baseline_m);
}

RGBDLAB_VECTOR_CLONES void ShadowRowPair(float fb_px_m,
                                         const float* z_a,
                                         float* inv_a,
                                         const float* z_b,
                                         float* inv_b,
                                         int width,
                                         float* scratch) {
  float* const column_a = scratch;
  float* const threshold_a = column_a + width;
  float* const column_b = threshold_a + width;
  float* const threshold_b = column_b + width;
  ShadowColumns(fb_px_m, z_a, width, column_a, threshold_a);
  ShadowColumns(fb_px_m, z_b, width, column_b, threshold_b);
  float min_a = std::numeric_limits<float>::infinity(), min_b = min_a;
  for (int u = width - 1; u >= 0; --u) {
    // nothing hit: no surface, no occluder
    if (z_a[u] != 0.0f) {
      if (min_a <= threshold_a[u]) inv_a[u] = 0.0f;
      min_a = std::min(min_a, column_a[u]);
    }
    if (z_b[u] != 0.0f) {
      if (min_b <= threshold_b[u]) inv_b[u] = 0.0f;
      min_b = std::min(min_b, column_b[u]);
    }
  }
}

}  // namespace rgbdlab::sim::kinect
