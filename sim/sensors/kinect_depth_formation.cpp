#include "sim/sensors/kinect_depth_formation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>

#include "core/random.hpp"
#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_noise.hpp"
#include "sim/sensors/kinect_registration.hpp"

namespace rgbdlab::sim::kinect {
namespace {

// std::lround without the library call: half away from zero (|x| well inside long's range)
long RoundToLong(double x) {
  return static_cast<long>(x < 0.0 ? x - 0.5 : x + 0.5);
}

// what FormDepth needs, gathered in one value that a worker copies (its fields then live in
// registers: the stores to the depth image could not change them)
struct DepthFormation {
  KinectNoiseConfig noise;
  KinectQuantisationConfig q;
  int width, height;
  double min_depth_m, max_depth_m;
  double quantisation_var;  // of 1/Z [1/m^2], removed from the axial variance
  float cos_theta0;         // below theta_0 the axial sigma does not depend on the angle
  std::uint64_t seed;
  const float* inv;
  const float* cos_ir;
  const std::uint8_t* near_edge;
  const float* depth_of_raw;
  float* depth_ir;
};

// the 1/Z (`inv`) and cos theta (`cos`) of image row v, where lateral noise moves depth edges: a
// pixel near one takes those of the pixel sigma_L px away (the row's edge flags read eight at a
// time: most are 0)
RGBDLAB_INLINE_IN_CLONES void LateralShift(
    const DepthFormation& f, int v, NormalDraws* gaussian, float* inv, float* cos) {
  const int W = f.width, H = f.height;
  const size_t row = static_cast<size_t>(v) * W;
  for (int u0 = 0; u0 < W && f.noise.lateral; u0 += 8) {
    const int n = std::min(8, W - u0);
    std::uint64_t flags = 0;
    std::memcpy(&flags, &f.near_edge[row + u0], n);
    if (flags == 0) continue;
    for (int u = u0; u < u0 + n; ++u) {
      if (f.near_edge[row + u] == 0) continue;
      const double sigma_px =
          f.noise.lateral_a_px + f.noise.lateral_b_px * AngleRatioOfCos(f.cos_ir[row + u]);
      const long du = RoundToLong(sigma_px * (*gaussian)());
      const long dv = RoundToLong(sigma_px * (*gaussian)());
      const long su = std::clamp<long>(u + du, 0, W - 1);
      const long sv = std::clamp<long>(v + dv, 0, H - 1);
      const size_t i = static_cast<size_t>(sv) * W + static_cast<size_t>(su);
      inv[u] = f.inv[i];
      cos[u] = f.cos_ir[i];
    }
  }
}

// the reported depth of a row from 1/Z and its noise: 11-bit raw disparity and whole millimetres
// by table (its raw_invalid entry is 0), or 1/(1/Z) in range when not quantising
RGBDLAB_INLINE_IN_CLONES void ReportDepth(const DepthFormation& f,
                                          const float* __restrict inv,
                                          const float* __restrict noise,
                                          int* __restrict raws,
                                          float* __restrict depth) {
  const int W = f.width;
  if (f.q.enabled) {
    for (int u = 0; u < W; ++u) {
      const int raw = RawDisparityOrInvalid(f.q, static_cast<double>(inv[u]) + noise[u]);
      raws[u] = inv[u] != 0.0f ? raw : f.q.raw_invalid;
    }
    for (int u = 0; u < W; ++u) depth[u] = f.depth_of_raw[raws[u]];
    return;
  }
  for (int u = 0; u < W; ++u) {
    const double d = static_cast<double>(inv[u]) + noise[u];
    const double z = d > 0.0 ? 1.0 / d : 0.0;
    const bool in_range = inv[u] != 0.0f && z >= f.min_depth_m && z <= f.max_depth_m;
    depth[u] = in_range ? static_cast<float>(z) : 0.0f;
  }
}

// the depth of ir rows [begin, end), a row at a time in passes over arrays: the source pixel of
// each pixel (lateral noise), the axial draws, the axial noise (in float, four pixels at a time),
// the raw disparity (two at a time), the reported depth
RGBDLAB_VECTOR_CLONES void FormDepthRows(const DepthFormation& formation, int begin, int end) {
  const DepthFormation f = formation;
  const int W = f.width;
  const float quantisation_var = static_cast<float>(f.quantisation_var);
  const float cos_theta0 = f.cos_theta0;
  std::vector<float> buffers(4 * static_cast<size_t>(W));
  float* const __restrict inv = buffers.data();  // 1/Z of the source pixel, 0 = no return
  float* const __restrict ratio = inv + W;       // its cos theta, then its angle ratio
  float* const __restrict draws = ratio + W;     // a standard normal draw per pixel
  float* const __restrict noise = draws + W;     // axial noise of 1/Z
  std::vector<int> raws(static_cast<size_t>(W));
  std::vector<std::uint32_t> halves(static_cast<size_t>(W) + 1);
  for (int v = begin; v < end; ++v) {
    NormalDraws gaussian(DeriveSeed(f.seed, static_cast<std::uint64_t>(v)));
    const size_t row = static_cast<size_t>(v) * W;
    // lateral noise: 1/Z and cos theta of each pixel's source pixel
    std::copy_n(&f.inv[row], W, inv);
    std::copy_n(&f.cos_ir[row], W, ratio);
    LateralShift(f, v, &gaussian, inv, ratio);
    // the angle ratio, 0 below theta_0
    for (int u = 0; u < W; ++u) {
      const float r = AngleRatioOfCos(ratio[u]);
      ratio[u] = SelectFloat(ratio[u] < cos_theta0, r, 0.0f);
    }
    // axial noise in 1/Z: sigma_d = sigma_z / z^2, less the quantisation's own share; a draw for
    // every pixel, also those without a return (cheaper than a choice)
    if (f.noise.axial) {
      gaussian.Floats(W, halves.data(), draws);
      for (int u = 0; u < W; ++u) {
        const float sigma_d = AxialInverseDepthSigma(f.noise, inv[u], ratio[u]);
        const float var = sigma_d * sigma_d - quantisation_var;
        noise[u] = std::sqrt(var > 0.0f ? var : 0.0f) * draws[u];
      }
    } else {
      std::fill_n(noise, W, 0.0f);
    }
    // quantisation and range
    ReportDepth(f, inv, noise, raws.data(), &f.depth_ir[row]);
  }
}

}  // namespace

std::vector<float> DepthOfRawTable(const KinectConfig& config) {
  const KinectQuantisationConfig& q = config.quantisation;
  std::vector<float> depth_of_raw(static_cast<size_t>(q.raw_invalid) + 1, 0.0f);
  for (int raw = 0; raw < q.raw_invalid; ++raw) {
    const double z = DepthOfRawDisparity(q, raw);
    const bool in_range = z >= config.min_depth_m && z <= config.max_depth_m;
    depth_of_raw[raw] = in_range ? static_cast<float>(z) : 0.0f;
  }
  return depth_of_raw;
}

void FormDepth(const KinectConfig& config,
               const std::vector<float>& depth_of_raw,
               std::uint64_t depth_seed,
               tbb::task_arena& arena,
               Workspace* ws) {
  const std::optional<RowProjection> projection =
      config.register_depth ? std::optional(MakeRowProjection(config)) : std::nullopt;
  if (projection) ws->reg_rows.resize(static_cast<size_t>(config.ir_intrinsics.height));
  const KinectNoiseConfig& noise = config.noise;
  const KinectQuantisationConfig& q = config.quantisation;
  const DepthFormation formation{
      .noise = noise,
      .q = q,
      .width = config.ir_intrinsics.width,
      .height = config.ir_intrinsics.height,
      .min_depth_m = config.min_depth_m,
      .max_depth_m = config.max_depth_m,
      .quantisation_var = q.enabled && noise.axial_sigma_includes_quantisation
                              ? q.step_inv_m * q.step_inv_m / 12.0
                              : 0.0,
      .cos_theta0 =
          static_cast<float>(std::cos(noise.axial_angle_from_deg * std::numbers::pi / 180.0)),
      .seed = depth_seed,
      .inv = config.edges.enabled ? ws->inv_edges.data() : ws->inv.data(),
      .cos_ir = ws->cos_ir.data(),
      .near_edge = ws->near_edge.data(),
      .depth_of_raw = depth_of_raw.data(),
      .depth_ir = ws->depth_ir.data()};
  // the rows' depth, then (registered) their projection into the rgb camera, while in cache
  ParallelRows(arena, formation.height, kRowsPerTask, [&](int begin, int end) {
    FormDepthRows(formation, begin, end);
    if (projection) ProjectToRgbRows(*projection, config.ir_intrinsics, begin, end, ws);
  });
}

}  // namespace rgbdlab::sim::kinect
