#include "sim/sensors/kinect.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "core/random.hpp"
#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_noise.hpp"
#include "sim/world/embree_scene.hpp"
#include "sim/world/world_model.hpp"

namespace rgbdlab::sim {
namespace {

// ray packets cover 8x2 pixel tiles (Embree's 16-wide packets, coherent rays; 30 % faster than
// 8-wide ones on AVX-512 machines, and as fast elsewhere)
constexpr int kTileW = 8;
constexpr int kTileH = 2;
constexpr int kPacket = kTileW * kTileH;
// a surface point is shadowed when an occluder's projector column is this far left of its own
// [px]: rounding of the hit depths must not shadow a surface lit at a steep angle
constexpr float kShadowTolerancePx = 1e-2f;
// image rows per parallel task
constexpr int kRowsPerTask = 8;
// random streams of a frame, mixed with the seed
constexpr std::uint64_t kStreamEdges = 1;
constexpr std::uint64_t kStreamDepth = 2;
constexpr std::uint64_t kStreamRgb = 3;
// registration: an ir pixel that lands in no rgb cell
constexpr std::uint32_t kNoCell = std::numeric_limits<std::uint32_t>::max();

// std::lround without the library call: half away from zero (|x| well inside long's range)
long RoundToLong(double x) {
  return static_cast<long>(x < 0.0 ? x - 0.5 : x + 0.5);
}

// 8-bit levels of `n` floats, clamped to [0, 255] and rounded half up: eight at a time with SSE2
// (the compiler keeps std::clamp's branches), then one at a time
RGBDLAB_INLINE_IN_CLONES void ToBytes(const float* __restrict in,
                                      int n,
                                      std::uint8_t* __restrict out) {
  int j = 0;
#if defined(__SSE2__)
  const __m128 lo = _mm_setzero_ps(), hi = _mm_set1_ps(255.0f), half = _mm_set1_ps(0.5f);
  const auto level = [&](const float* x) {
    return _mm_cvttps_epi32(_mm_add_ps(_mm_min_ps(_mm_max_ps(_mm_loadu_ps(x), lo), hi), half));
  };
  for (; j + 8 <= n; j += 8) {
    // 0..255 survive both saturating packs unchanged
    const __m128i words = _mm_packs_epi32(level(in + j), level(in + j + 4));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + j), _mm_packus_epi16(words, words));
  }
#endif
  for (; j < n; ++j) out[j] = static_cast<std::uint8_t>(std::clamp(in[j], 0.0f, 255.0f) + 0.5f);
}

// scratch images of one capture, kept between captures to spare the allocations
struct Workspace {
  std::vector<float> z_ir;              // depth along each ir ray, 0 = nothing hit
  std::vector<float> cos_ir;            // |cos| of the incidence angle
  std::vector<std::uint16_t> ids_ir;    // object id, 0 = nothing
  std::vector<float> inv;               // 1/Z of pixels with a return, 0 = none
  std::vector<float> inv_edges;         // inv after the correlation-window effects
  std::vector<float> row_min, row_max;  // 1/Z over each pixel's window row
  std::vector<std::uint8_t> near_edge;  // window straddles a discontinuity
  std::vector<float> depth_ir;          // measured depth in the ir camera [m]
  std::vector<float> z_rgb;             // depth along each rgb ray (unregistered scratch)
  std::vector<std::uint16_t> ids_rgb;
  std::vector<std::uint32_t> reg_cell;        // registration: rgb cell of each ir pixel, or kNoCell
  std::vector<float> reg_z;                   // and its depth there [m]
  std::vector<std::pair<int, int>> reg_rows;  // rgb rows [first, last] each ir row reaches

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

}  // namespace

struct KinectSensor::Workers {
  explicit Workers(int threads) : arena(threads == 0 ? tbb::task_arena::automatic : threads) {}

  // a workspace for one capture: a spare one if there is one, else a new one
  std::unique_ptr<Workspace> Take() {
    const std::lock_guard<std::mutex> lock(mutex);
    if (spare.empty()) return std::make_unique<Workspace>();
    std::unique_ptr<Workspace> w = std::move(spare.back());
    spare.pop_back();
    return w;
  }
  void Give(std::unique_ptr<Workspace> w) {
    const std::lock_guard<std::mutex> lock(mutex);
    spare.push_back(std::move(w));
  }

  tbb::task_arena arena;
  std::mutex mutex;
  std::vector<std::unique_ptr<Workspace>> spare;
};

namespace {

// the pinhole rays of one camera in the world frame: direction of pixel (u, v) is
// R_world_camera * ((u - cx) / fx, (v - cy) / fy, 1), so the hit distance is the depth z
struct RayCamera {
  Eigen::Vector3f origin;
  Eigen::Matrix3f R;
  CameraIntrinsics K;
  float cx, cy, inv_fx, inv_fy;
};

RayCamera MakeRayCamera(const Pose& T_world_camera, const CameraIntrinsics& K) {
  return {T_world_camera.translation().cast<float>(),
          T_world_camera.linear().cast<float>(),
          K,
          static_cast<float>(K.cx),
          static_cast<float>(K.cy),
          static_cast<float>(1.0 / K.fx),
          static_cast<float>(1.0 / K.fy)};
}

// runs body(row_begin, row_end) over [0, rows) on the arena's threads
template <typename Body>
void ParallelRows(tbb::task_arena& arena, int rows, int grain, const Body& body) {
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, rows, grain),
                      [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); });
  });
}

// runs body(tile_row_begin, tile_row_end) over the rows of kTileH-high tiles of an image of
// `height` rows
template <typename Body>
void ParallelTileRows(tbb::task_arena& arena, int height, const Body& body) {
  ParallelRows(arena, (height + kTileH - 1) / kTileH, kRowsPerTask / kTileH, body);
}

// the random numbers of one image row: splitmix64 from DeriveSeed(stream seed, row), so rows draw
// the same numbers whichever thread runs them; seeding is free, unlike mt19937_64's 312 words
class RowRng {
 public:
  explicit RowRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Bits() { return Mix(state_ += kGamma); }
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Bits() >> 11) * 0x1.0p-53; }
  /// The word that the k-th next call of Bits() (from 0) will return: words depend on their index
  /// only, so that a loop over a row's pixels draws them all at once (vectorised)
  std::uint64_t Ahead(std::uint64_t k) const { return Mix(state_ + (k + 1) * kGamma); }
  /// Moves on by `n` words, as n calls of Bits() would.
  void Skip(std::uint64_t n) { state_ += n * kGamma; }

 private:
  static constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;
  static std::uint64_t Mix(std::uint64_t z) {  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

// standard normal draws by inverse-CDF lookup: a uniform 32-bit draw picks a point of the
// normal's quantile function, tabulated at 4096 probabilities and linearly interpolated. Five
// times cheaper than Box-Muller; the table is scaled to exactly unit variance and its tails end at
// about +-3.8 sigma (the quantile of 1/16384).
class NormalQuantiles {
 public:
  static const NormalQuantiles& Get() {
    static const NormalQuantiles table;
    return table;
  }
  // the standard normal of a uniform 32-bit value
  RGBDLAB_INLINE_IN_CLONES double operator()(std::uint32_t bits) const {
    const std::uint32_t i = bits >> (32 - kBits);
    const double frac = static_cast<double>(bits & ((1u << (32 - kBits)) - 1)) * kFracScale;
    return x_[i] + frac * (x_[i + 1] - x_[i]);
  }

 private:
  static constexpr int kBits = 12;
  static constexpr int kN = 1 << kBits;
  static constexpr double kFracScale = 1.0 / static_cast<double>(1u << (32 - kBits));

  NormalQuantiles() {
    // quantiles by bisection of Phi(x) = erfc(-x / sqrt 2) / 2
    for (int i = 0; i <= kN; ++i) {
      const double p = std::clamp(static_cast<double>(i) / kN, 0.25 / kN, 1.0 - 0.25 / kN);
      double lo = -10.0, hi = 10.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? lo : hi) = mid;
      }
      x_[i] = 0.5 * (lo + hi);
    }
    // variance of the piecewise-linear quantile function, exactly: mean of a^2 + ab + b^2 over 3
    double var = 0.0;
    for (int i = 0; i < kN; ++i) {
      var += (x_[i] * x_[i] + x_[i] * x_[i + 1] + x_[i + 1] * x_[i + 1]) / 3.0;
    }
    const double scale = 1.0 / std::sqrt(var / kN);
    for (double& x : x_) x *= scale;
  }

  double x_[kN + 1];
};

// two standard normal draws per 64-bit word of a RowRng, its low half first
class NormalDraws {
 public:
  explicit NormalDraws(std::uint64_t seed) : rng_(seed), table_(NormalQuantiles::Get()) {}
  RGBDLAB_INLINE_IN_CLONES double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return table_(static_cast<std::uint32_t>(spare_bits_));
    }
    const std::uint64_t bits = rng_.Bits();
    spare_bits_ = bits >> 32;
    has_spare_ = true;
    return table_(static_cast<std::uint32_t>(bits));
  }
  // the next `n` draws as floats, as n calls would give them, in passes over arrays: the words
  // (vectorised), then their halves' lookups. `halves`: n + 1 of scratch.
  RGBDLAB_INLINE_IN_CLONES void Floats(int n,
                                       std::uint32_t* __restrict halves,
                                       float* __restrict out) {
    int done = 0;
    if (has_spare_ && n > 0) out[done++] = static_cast<float>((*this)());
    const int words = (n - done) / 2;
    for (int j = 0; j < words; ++j) {
      const std::uint64_t bits = rng_.Ahead(static_cast<std::uint64_t>(j));
      halves[2 * j] = static_cast<std::uint32_t>(bits);
      halves[2 * j + 1] = static_cast<std::uint32_t>(bits >> 32);
    }
    rng_.Skip(static_cast<std::uint64_t>(words));
    for (int i = 0; i < 2 * words; ++i) out[done + i] = static_cast<float>(table_(halves[i]));
    done += 2 * words;
    if (done < n) out[done] = static_cast<float>((*this)());  // the last, odd one: keeps a spare
  }

 private:
  RowRng rng_;
  const NormalQuantiles& table_;
  std::uint64_t spare_bits_ = 0;
  bool has_spare_ = false;
};

// the rgb sensor's noise of one image row: `sigma` times three approximately normal draws per
// pixel, one per channel, interleaved as the row's bytes. Pixel u draws word u of the row's
// RowRng, and channel c sums its 7-bit fields at bits 21 c, 21 c + 7 and 21 c + 14 (Irwin-Hall,
// n = 3, scaled to unit variance: mean 3 * 127 / 2, variance 3 * (128^2 - 1) / 12). For the rgb
// noise, where a Box-Muller draw per channel would cost more than the ray casting. In passes over
// arrays, the words first (vectorised), then their fields. `words`: `width` of scratch.
RGBDLAB_INLINE_IN_CLONES void RgbRowNoise(std::uint64_t row_seed,
                                          float sigma,
                                          int width,
                                          std::uint64_t* __restrict words,
                                          float* __restrict noise) {
  // the three sums at once, in the 21-bit fields of a word (a sum is at most 381: no carry)
  constexpr std::uint64_t kFields = 127 | 127ull << 21 | 127ull << 42;
  const RowRng rng(row_seed);
  for (int u = 0; u < width; ++u) {
    const std::uint64_t bits = rng.Ahead(static_cast<std::uint64_t>(u));
    words[u] = (bits & kFields) + ((bits >> 7) & kFields) + ((bits >> 14) & kFields);
  }
  const auto draw = [sigma](std::uint64_t sum) {
    return sigma * ((static_cast<float>(static_cast<int>(sum & 511)) - 190.5f) * (1.0f / 63.9981f));
  };
  for (int u = 0; u < width; ++u) {
    noise[3 * u] = draw(words[u]);
    noise[3 * u + 1] = draw(words[u] >> 21);
    noise[3 * u + 2] = draw(words[u] >> 42);
  }
}

// the fields of a packet's rays that are the same for every tile of a camera (Embree writes
// only tfar and the hit)
void InitPacket(const RayCamera& camera, RTCRayHit16* rh) {
  for (int k = 0; k < kPacket; ++k) {
    rh->ray.org_x[k] = camera.origin.x();
    rh->ray.org_y[k] = camera.origin.y();
    rh->ray.org_z[k] = camera.origin.z();
    rh->ray.tnear[k] = 0.0f;
    rh->ray.time[k] = 0.0f;
    rh->ray.mask[k] = static_cast<unsigned>(-1);
    rh->ray.id[k] = static_cast<unsigned>(k);
    rh->ray.flags[k] = 0;
  }
}

// an intersection context for the coherent primary rays of a camera's tiles
RTCIntersectContext CoherentContext() {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return context;
}

// fills the rest of a packet (InitPacket made) for the tile whose top-left pixel is (u0, v0), and
// the lane validity (plain scalar code per lane on local copies, which the packet's float stores
// cannot alias, so that the compiler vectorises it)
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

// the projector's shadow in image space. The projector sits at +b along x of the ir camera with
// parallel optical axes, so the pair is rectified: the projector ray to the surface point of pixel
// (u, v) lies in image row v, at projector column u_p = u - f b / Z. A point is in shadow iff a
// pixel right of it (u_j > u) has u_p,j <= u_p: an occluder on its projector ray, nearer the
// projector. One right-to-left scan per row with the running minimum of u_p; the shadow behind a
// step from Z_fg to Z_bg is then f b (1/Z_fg - 1/Z_bg) px wide. Assumption: only surfaces the ir
// camera sees cast shadows (an occluder outside its view, or hidden from it, is ignored).
//
// The projector columns (a division per pixel) and the thresholds come first, in a loop that the
// compiler vectorises; the scan then runs two rows side by side: each row's running minimum is a
// chain of dependent operations, and two chains overlap. `scratch`: 4 * width.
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
RGBDLAB_INLINE_IN_CLONES void ShadowRows(float fb_px_m,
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

// the normal of a triangle in the world frame (unnormalised, as Embree's Ng), its norm, and the
// cosine to `to_light` before it is turned towards the camera: the same for all its pixels
struct TriangleLight {
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  float squared_norm_n = 1.0f;
  float norm_n = 1.0f;
  float n_dot_l = 0.0f;
};

// the TriangleLight of the last triangle hit, recomputed only when the hit triangle changes
// (neighbouring pixels mostly see the same one)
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

// true when all lanes of a packet are valid and hit the same triangle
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

// the rgb shading of CastRgbRays for a packet whose lanes all hit the triangle `t`: light
// [8-bit levels] and texture footprint [m] of each lane, in the same operations as lane by lane
// (Eigen's dot product of 3-vectors adds a0 + (a1 + a2)) but over arrays, so that the compiler
// vectorises it
RGBDLAB_INLINE_IN_CLONES void ShadeLanes(const TriangleLight& t,
                                         const RTCRayHit16& rh,
                                         float ambient,
                                         float inv_focal,
                                         float* __restrict lights,
                                         float* __restrict footprints_m) {
  const float nx = t.n.x(), ny = t.n.y(), nz = t.n.z();
  const float norm_n = t.norm_n, n_dot_l0 = t.n_dot_l;
  for (int k = 0; k < kPacket; ++k) {
    const float dx = rh.ray.dir_x[k], dy = rh.ray.dir_y[k], dz = rh.ray.dir_z[k];
    const float n_dot_d = nx * dx + (ny * dy + nz * dz);
    const float n_dot_l = (n_dot_d > 0.0f ? -1.0f : 1.0f) * n_dot_l0;
    lights[k] = 255.0f * (ambient + (1.0f - ambient) * (n_dot_l > 0.0f ? n_dot_l : 0.0f));
    const float norm_d = std::sqrt(dx * dx + (dy * dy + dz * dz));
    const float cos_floor = 1e-3f * norm_n * norm_d;
    const float abs_n_dot_d = std::abs(n_dot_d);
    footprints_m[k] = rh.ray.tfar[k] * inv_focal * norm_n * norm_d /
                      (abs_n_dot_d > cos_floor ? abs_n_dot_d : cos_floor);
  }
}

// the ir hits of CastIrRays for a packet whose lanes all hit the triangle `t`: |cos| of the
// incidence angle, and 1/Z where the hit is a candidate for a return (else 0); the same operations
// as lane by lane, over arrays, so that the compiler vectorises them
RGBDLAB_INLINE_IN_CLONES void IrLanes(const TriangleLight& t,
                                      const RTCRayHit16& rh,
                                      float min_z,
                                      float max_z,
                                      float cos_max,
                                      float* __restrict cos_incidence,
                                      float* __restrict inv) {
  const float nx = t.n.x(), ny = t.n.y(), nz = t.n.z(), squared_norm_n = t.squared_norm_n;
  for (int k = 0; k < kPacket; ++k) {
    const float dx = rh.ray.dir_x[k], dy = rh.ray.dir_y[k], dz = rh.ray.dir_z[k];
    const float z = rh.ray.tfar[k];
    const float n_dot_d = nx * dx + (ny * dy + nz * dz);
    const float c = std::abs(n_dot_d) / std::sqrt(squared_norm_n * (dx * dx + (dy * dy + dz * dz)));
    cos_incidence[k] = c;
    const bool candidate = (z >= min_z) & (z <= max_z) & (c >= cos_max);
    // 1/Z times 1 or 0 rather than a choice, which the compiler would turn into a branch
    inv[k] = (candidate ? 1.0f : 0.0f) * (1.0f / z);
  }
}

// step 1: ir rays; the pixels with a return are those hit, not too grazing, in range and lit by
// the projector
void CastIrRays(const KinectConfig& config,
                const WorldSnapshot& world,
                const Pose& T_world_ir,
                tbb::task_arena& arena,
                Workspace* ws) {
  const RayCamera ir = MakeRayCamera(T_world_ir, config.ir_intrinsics);
  const float fb_px_m = static_cast<float>(ir.K.fx * config.projector_baseline_m);
  const float cos_max =
      static_cast<float>(std::cos(config.max_incidence_deg * std::numbers::pi / 180.0));
  const float min_z = static_cast<float>(config.min_depth_m);
  const float max_z = static_cast<float>(config.max_depth_m);
  const int W = ir.K.width;
  const int H = ir.K.height;
  const RTCScene scene = world.embree_scene().get();
  const auto& objects = world.model().scene().objects;
  const Eigen::Vector3f no_light = Eigen::Vector3f::Zero();  // the ir rays need the normal only
  ParallelTileRows(arena, H, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    RTCIntersectContext context = CoherentContext();
    LastTriangleLight normals;
    RTCRayHit16 rh;
    InitPacket(ir, &rh);
    std::vector<float> shadow_scratch(4 * static_cast<size_t>(W));
    for (int tv = begin; tv < end; ++tv) {
      const int v0 = tv * kTileH;
      for (int u0 = 0; u0 < W; u0 += kTileW) {
        alignas(64) int valid[kPacket];
        FillPacket(ir, u0, v0, &rh, valid);
        rtcIntersect16(valid, scene, &context, &rh);

        // hits: depth, incidence, id, and 1/Z of the candidates for a return; at once when the
        // packet hit one triangle (the common case), else lane by lane
        const int object0 =
            OneTriangle(rh, valid) ? world.ObjectIndex(rh.hit.instID[0][0], rh.hit.geomID[0]) : -2;
        if (object0 >= 0) {
          const TriangleLight& t = normals.Of(world, object0, rh, 0, no_light);
          alignas(64) float cos_lanes[kPacket], inv_lanes[kPacket];
          IrLanes(t, rh, min_z, max_z, cos_max, cos_lanes, inv_lanes);
          const std::uint16_t id = objects[object0].id;
          // a tile row at a time: whole-vector copies
          for (int r = 0; r < kTileH; ++r) {
            const size_t i = static_cast<size_t>(v0 + r) * W + u0;
            std::copy_n(&rh.ray.tfar[kTileW * r], kTileW, &ws->z_ir[i]);
            std::copy_n(&cos_lanes[kTileW * r], kTileW, &ws->cos_ir[i]);
            std::fill_n(&ws->ids_ir[i], kTileW, id);
            std::copy_n(&inv_lanes[kTileW * r], kTileW, &ws->inv[i]);
          }
          continue;
        }
        for (int k = 0; k < kPacket; ++k) {
          if (valid[k] == 0) continue;
          const size_t i = static_cast<size_t>(v0 + k / kTileW) * W + (u0 + k % kTileW);
          ws->z_ir[i] = 0.0f;
          ws->cos_ir[i] = 0.0f;
          ws->ids_ir[i] = 0;
          ws->inv[i] = 0.0f;
          const int object = world.ObjectIndex(rh.hit.instID[0][k], rh.hit.geomID[k]);
          if (object < 0) continue;
          const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
          const TriangleLight& t = normals.Of(world, object, rh, k, no_light);
          const float z = rh.ray.tfar[k];
          const float cos_incidence =
              std::abs(t.n.dot(d)) / std::sqrt(t.squared_norm_n * d.squaredNorm());
          ws->z_ir[i] = z;
          ws->cos_ir[i] = cos_incidence;
          ws->ids_ir[i] = objects[object].id;
          if (z < min_z || z > max_z || cos_incidence < cos_max) continue;
          ws->inv[i] = 1.0f / z;
        }
      }

      // the projector's shadow, once the tile row's image rows are complete
      if (!config.projector_shadow) continue;
      static_assert(kTileH == 2);
      const size_t row_a = static_cast<size_t>(v0) * W;
      const size_t row_b = v0 + 1 < H ? row_a + W : row_a;  // a last odd row: scanned twice
      ShadowRows(fb_px_m,
                 &ws->z_ir[row_a],
                 &ws->inv[row_a],
                 &ws->z_ir[row_b],
                 &ws->inv[row_b],
                 W,
                 shadow_scratch.data());
    }
  });
}

// the disparity jump that separates two surfaces, in 1/Z [1/m] (disparity d = f b / Z)
float JumpInverseDepth(const KinectConfig& config) {
  return static_cast<float>(config.edges.jump_disparity_px /
                            (config.ir_intrinsics.fx * config.projector_baseline_m));
}

// min and max of `in` over [u - r, u + r] of each pixel u of a row of `width`, by doubling: with
// the row padded by r on each side (+inf for the min, -inf for the max: the window is clamped to
// the row), spans of 2s are the min of two spans of s, and the window of n = 2r + 1 is the union
// of two overlapping spans of p, the largest power of two <= n (about log2(n) + 1 passes instead
// of 2r, exact: min and max do not round). `min_span` and `max_span`: scratch of width + 2r.
RGBDLAB_INLINE_IN_CLONES void RowWindowMinMax(const float* __restrict in,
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

// step 2a: the pixels near a discontinuity: their correlation window holds another surface (a
// disparity jump) or no return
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
      RowWindowMinMax(&inv[row],
                      W,
                      r,
                      &ws->row_min[row],
                      &ws->row_max[row],
                      spans.data(),
                      spans.data() + W + 2 * r);
    }
  });
  // the column pass two rows at a time: rows v and v + 1 share 2r of their 2r + 1 window rows
  ParallelRows(arena, H, kRowsPerTask, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    std::vector<float> buffers(4 * static_cast<size_t>(W));
    float* const shared_lo = buffers.data();
    float* const shared_hi = shared_lo + W;
    float* const lo = shared_hi + W;
    float* const hi = lo + W;
    const auto row_min = [&](int y) {
      return &ws->row_min[static_cast<size_t>(y) * W];
    };
    const auto row_max = [&](int y) {
      return &ws->row_max[static_cast<size_t>(y) * W];
    };
    // min and max over image rows [y0, y1] (clamped to the image; y0 <= y1)
    const auto window = [&](int y0, int y1, float* out_lo, float* out_hi) {
      y0 = std::max(0, y0);
      y1 = std::min(H - 1, y1);
      std::copy_n(row_min(y0), W, out_lo);
      std::copy_n(row_max(y0), W, out_hi);
      for (int y = y0 + 1; y <= y1; ++y) MinMaxInto(row_min(y), row_max(y), W, out_lo, out_hi);
    };
    // the window of row v is `shared` and, if it is in the image, row `extra`
    const auto flag = [&](int v, int extra) {
      const float* window_lo = shared_lo;
      const float* window_hi = shared_hi;
      if (extra >= 0 && extra < H) {
        MinMaxOf(shared_lo, shared_hi, row_min(extra), row_max(extra), W, lo, hi);
        window_lo = lo;
        window_hi = hi;
      }
      EdgeFlags(&inv[static_cast<size_t>(v) * W],
                window_lo,
                window_hi,
                W,
                jump,
                &ws->near_edge[static_cast<size_t>(v) * W]);
    };
    int v = begin;
    for (; v + 1 < end; v += 2) {
      window(v + 1 - r, v + r, shared_lo, shared_hi);
      flag(v, v - r);
      flag(v + 1, v + 1 + r);
    }
    if (v < end) {  // an odd row left over
      window(v - r, v + r, shared_lo, shared_hi);
      flag(v, -1);
    }
  });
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

// step 2b: correlation-window effects at the edge pixels. A pixel keeps its depth only if
// `min_support` of its window is on its own surface (else the window does not match: a hole);
// between min_support and mixed_support it reports the window's mean disparity with probability
// mixed_probability (a mixed pixel).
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

// the depth of ir rows [begin, end), a row at a time in passes over arrays: the source pixel of
// each pixel (lateral noise), the axial draws, the axial noise (in float, four pixels at a time),
// the raw disparity (two at a time), the reported depth
RGBDLAB_VECTOR_CLONES void FormDepthRows(const DepthFormation& formation, int begin, int end) {
  const DepthFormation f = formation;
  const int W = f.width, H = f.height;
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
    // 1/Z and cos theta of each pixel; lateral noise moves depth edges: a pixel near one takes
    // those of the pixel sigma_L px away (the row's edge flags read eight at a time: most are 0)
    std::copy_n(&f.inv[row], W, inv);
    std::copy_n(&f.cos_ir[row], W, ratio);
    for (int u0 = 0; u0 < W && f.noise.lateral; u0 += 8) {
      const int n = std::min(8, W - u0);
      std::uint64_t flags = 0;
      std::memcpy(&flags, &f.near_edge[row + u0], n);
      if (flags == 0) continue;
      for (int u = u0; u < u0 + n; ++u) {
        if (f.near_edge[row + u] == 0) continue;
        const double sigma_px =
            f.noise.lateral_a_px + f.noise.lateral_b_px * AngleRatioOfCos(f.cos_ir[row + u]);
        const long du = RoundToLong(sigma_px * gaussian());
        const long dv = RoundToLong(sigma_px * gaussian());
        const long su = std::clamp<long>(u + du, 0, W - 1);
        const long sv = std::clamp<long>(v + dv, 0, H - 1);
        const size_t i = static_cast<size_t>(sv) * W + static_cast<size_t>(su);
        inv[u] = f.inv[i];
        ratio[u] = f.cos_ir[i];
      }
    }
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
    float* const depth = &f.depth_ir[row];
    if (f.q.enabled) {
      // 11-bit raw disparity and whole millimetres, by table (its raw_invalid entry is 0)
      for (int u = 0; u < W; ++u) {
        const int raw = RawDisparityOrInvalid(f.q, static_cast<double>(inv[u]) + noise[u]);
        raws[u] = inv[u] != 0.0f ? raw : f.q.raw_invalid;
      }
      for (int u = 0; u < W; ++u) depth[u] = f.depth_of_raw[raws[u]];
      continue;
    }
    for (int u = 0; u < W; ++u) {
      const double d = static_cast<double>(inv[u]) + noise[u];
      const double z = d > 0.0 ? 1.0 / d : 0.0;
      const bool in_range = inv[u] != 0.0f && z >= f.min_depth_m && z <= f.max_depth_m;
      depth[u] = in_range ? static_cast<float>(z) : 0.0f;
    }
  }
}

// the maths of the registration's projection for one ir row
struct RowProjection {
  Eigen::Matrix3f R;     // R_rgb_ir
  Eigen::Vector3f t;     // t_rgb_ir
  float fx, fy, cx, cy;  // of the rgb camera
  float cx_ir, inv_fx_ir;
  int width_ir, width, height;
  bool round_mm;
};

// ProjectRow for pixels [begin, end) of the row, one at a time
RGBDLAB_INLINE_IN_CLONES void ProjectPixels(const RowProjection& p,
                                            float y,
                                            int begin,
                                            int end,
                                            const float* __restrict z,
                                            std::uint32_t* __restrict cell,
                                            float* __restrict z_rgb,
                                            int* lo,
                                            int* hi) {
  const Eigen::Matrix3f& R = p.R;
  const float max_u = static_cast<float>(p.width) - 0.5f;
  const float max_v = static_cast<float>(p.height) - 0.5f;
  for (int u = begin; u < end; ++u) {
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
    *lo = std::min(*lo, in_image ? row : p.height);
    *hi = std::max(*hi, in_image ? row : -1);
    cell[u] = in_image ? static_cast<std::uint32_t>(row * p.width + col) : kNoCell;
    z_rgb[u] = in_front ? pz : 0.0f;
  }
}

// projects the measured depth `z` of one ir row (at y = (v - cy) / fy) into the rgb camera: the
// cell of each pixel or kNoCell, its depth there, and the rgb rows reached [first, last] (empty:
// first > last). Eight pixels at a time in GCC's vector types (one AVX register, or two SSE2 ones:
// the compiler does not vectorise the branch-free scalar loop), in the scalar loop's operations,
// so the same bits.
RGBDLAB_INLINE_IN_CLONES std::pair<int, int> ProjectRow(const RowProjection& p,
                                                        float y,
                                                        const float* __restrict z,
                                                        std::uint32_t* __restrict cell,
                                                        float* __restrict z_rgb) {
  int lo = p.height, hi = -1;
  int u = 0;
#if defined(__GNUC__)
  constexpr int kLanes = 8;
  using Floats = float __attribute__((vector_size(4 * kLanes)));
  using Ints = std::int32_t __attribute__((vector_size(4 * kLanes)));
  using Doubles = double __attribute__((vector_size(8 * kLanes)));
  const Eigen::Matrix3f& R = p.R;
  const Floats zero = Floats{}, one = zero + 1.0f;
  const Floats max_u = zero + (static_cast<float>(p.width) - 0.5f);
  const Floats max_v = zero + (static_cast<float>(p.height) - 0.5f);
  Ints lo8 = Ints{} + p.height, hi8 = Ints{} - 1;
  Floats u8;
  for (int k = 0; k < kLanes; ++k) u8[k] = static_cast<float>(k);
  for (; u + kLanes <= p.width_ir; u += kLanes, u8 += static_cast<float>(kLanes)) {
    Floats zu;
    std::memcpy(&zu, z + u, sizeof zu);
    const Floats x = (u8 - p.cx_ir) * p.inv_fx_ir;
    const Floats xz = x * zu, yz = y * zu;
    const Floats px = R(0, 0) * xz + R(0, 1) * yz + R(0, 2) * zu + p.t.x();
    const Floats py = R(1, 0) * xz + R(1, 1) * yz + R(1, 2) * zu + p.t.y();
    const Floats pz = R(2, 0) * xz + R(2, 1) * yz + R(2, 2) * zu + p.t.z();
    const Ints in_front = (zu != zero) & (pz > zero);
    const Floats inv_z = one / (in_front ? pz : one);
    const Floats ur = p.fx * px * inv_z + p.cx;
    const Floats vr = p.fy * py * inv_z + p.cy;
    const Ints in_image = in_front & (ur > -0.5f) & (vr > -0.5f) & (ur < max_u) & (vr < max_v);
    // off-image coordinates are replaced before the conversions, which would overflow
    const Ints row = __builtin_convertvector((in_image ? vr : zero) + 0.5f, Ints);
    const Ints col = __builtin_convertvector((in_image ? ur : zero) + 0.5f, Ints);
    lo8 = in_image & (row < lo8) ? row : lo8;
    hi8 = in_image & (row > hi8) ? row : hi8;
    const Ints cells = in_image ? row * p.width + col : Ints{} - 1;  // kNoCell
    std::memcpy(cell + u, &cells, sizeof cells);
    Floats z_out = in_front ? pz : zero;
    if (p.round_mm) {  // whole millimetres as below
      const Ints whole =
          __builtin_convertvector(__builtin_convertvector(z_out, Doubles) * 1000.0 + 0.5, Ints);
      z_out = __builtin_convertvector(__builtin_convertvector(whole, Doubles) * 1e-3, Floats);
    }
    std::memcpy(z_rgb + u, &z_out, sizeof z_out);
  }
  for (int k = 0; k < kLanes; ++k) {
    lo = std::min(lo, lo8[k]);
    hi = std::max(hi, hi8[k]);
  }
#endif
  const int first_scalar = u;
  ProjectPixels(p, y, u, p.width_ir, z, cell, z_rgb, &lo, &hi);
  // whole millimetres, half up (pz > 0 where it is used)
  if (p.round_mm) {
    for (int v = first_scalar; v < p.width_ir; ++v) {
      z_rgb[v] = static_cast<float>(static_cast<int>(z_rgb[v] * 1000.0 + 0.5) * 1e-3);
    }
  }
  return {lo, hi};
}

// the projection of ir rows [begin, end) of the measured depth into the rgb camera (step 4a of
// the registration, done with the depth of the rows, while it is in cache): where each ir
// pixel's point lands (cell index, or kNoCell), its depth there, and the rgb rows each ir row
// reaches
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
RGBDLAB_VECTOR_CLONES void ProjectToRgbRows(const RowProjection& projection,
                                            const CameraIntrinsics& Ki,
                                            int begin,
                                            int end,
                                            Workspace* ws) {
  for (int v = begin; v < end; ++v) {
    const float y = static_cast<float>((v - Ki.cy) / Ki.fy);
    const size_t row = static_cast<size_t>(v) * Ki.width;
    ws->reg_rows[v] =
        ProjectRow(projection, y, &ws->depth_ir[row], &ws->reg_cell[row], &ws->reg_z[row]);
  }
}

// step 2c: lateral noise near edges, axial noise in 1/Z, quantisation by `depth_of_raw` (the
// reported depth of each raw disparity); depth [m] in the ir camera. When registering, the rows
// are then projected into the rgb camera.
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
  ParallelRows(arena, formation.height, kRowsPerTask, [&](int begin, int end) {
    FormDepthRows(formation, begin, end);
    if (projection) ProjectToRgbRows(*projection, config.ir_intrinsics, begin, end, ws);
  });
}

// step 3: rgb rays: texture or colour times diffuse light, plus sensor noise; and the
// noise-free depth and object id of every rgb pixel
void CastRgbRays(const KinectConfig& config,
                 const WorldSnapshot& world,
                 const Pose& T_world_rgb,
                 std::uint64_t rgb_seed,
                 tbb::task_arena& arena,
                 RgbImage* rgb,
                 float* z_out,
                 std::uint16_t* ids_out) {
  const RayCamera camera = MakeRayCamera(T_world_rgb, config.rgb_intrinsics);
  const int W = camera.K.width;
  const int H = camera.K.height;
  rgb->width = W;
  rgb->height = H;
  rgb->rgb.resize(3 * static_cast<size_t>(W) * H);
  std::uint8_t* const out = rgb->rgb.data();  // byte stores alias everything: keep it in a local
  const float rgb_sigma = static_cast<float>(config.noise.rgb_sigma);
  const RTCScene scene = world.embree_scene().get();
  const scenes::Scene& scene_model = world.model().scene();
  const Eigen::Vector3f to_light = -scene_model.light_dir_world.normalized().cast<float>();
  const float ambient = static_cast<float>(scene_model.ambient);
  const float inv_focal = static_cast<float>(1.0 / camera.K.fx);
  ParallelTileRows(arena, H, [&](int begin, int end) RGBDLAB_VECTOR_CLONES {
    RTCIntersectContext context = CoherentContext();
    LastTriangleLight triangle_lights;
    RTCRayHit16 rh;
    InitPacket(camera, &rh);
    std::vector<std::uint64_t> noise_words(static_cast<size_t>(W));
    std::vector<float> noise(3 * static_cast<size_t>(kTileH) * W);
    for (int tv = begin; tv < end; ++tv) {
      const int v0 = tv * kTileH;
      // sensor noise: one generator per image row, drawn left to right
      if (rgb_sigma > 0.0f) {
        for (int r = 0; r < kTileH && v0 + r < H; ++r) {
          RgbRowNoise(DeriveSeed(rgb_seed, static_cast<std::uint64_t>(v0 + r)),
                      rgb_sigma,
                      W,
                      noise_words.data(),
                      &noise[3 * static_cast<size_t>(r) * W]);
        }
      }
      for (int u0 = 0; u0 < W; u0 += kTileW) {
        alignas(64) int valid[kPacket];
        FillPacket(camera, u0, v0, &rh, valid);
        rtcIntersect16(valid, scene, &context, &rh);
        // shading, texture level and texture colour of each lane's hit: at once when the packet
        // hit one triangle (the common case), else lane by lane
        float lights[kPacket], footprints_m[kPacket];
        float colours[3 * kPacket];
        const int object0 =
            OneTriangle(rh, valid) ? world.ObjectIndex(rh.hit.instID[0][0], rh.hit.geomID[0]) : -2;
        if (object0 >= 0) {
          const TriangleLight& t = triangle_lights.Of(world, object0, rh, 0, to_light);
          ShadeLanes(t, rh, ambient, inv_focal, lights, footprints_m);
          const std::uint16_t id = scene_model.objects[object0].id;
          for (int r = 0; r < kTileH; ++r) {
            const size_t i = static_cast<size_t>(v0 + r) * W + u0;
            std::copy_n(&rh.ray.tfar[kTileW * r], kTileW, &z_out[i]);
            std::fill_n(&ids_out[i], kTileW, id);
          }
          static_assert(WorldSnapshot::kAlbedoLanes == kPacket);
          float albedo[3][kPacket];
          world.AlbedoLanes(object0,
                            rh.hit.primID[0],
                            rh.hit.u,
                            rh.hit.v,
                            footprints_m,
                            albedo[0],
                            albedo[1],
                            albedo[2]);
          for (int k = 0; k < kPacket; ++k) {
            for (int c = 0; c < 3; ++c) colours[3 * k + c] = lights[k] * albedo[c][k];
          }
        } else {
          int objects[kPacket];
          for (int k = 0; k < kPacket; ++k) {
            objects[k] = -1;
            if (valid[k] == 0) continue;
            const size_t i = static_cast<size_t>(v0 + k / kTileW) * W + (u0 + k % kTileW);
            z_out[i] = 0.0f;
            ids_out[i] = 0;
            const int object = world.ObjectIndex(rh.hit.instID[0][k], rh.hit.geomID[k]);
            if (object < 0) continue;
            objects[k] = object;
            const float z = rh.ray.tfar[k];
            z_out[i] = z;
            ids_out[i] = scene_model.objects[object].id;
            // lambertian shading with the normal turned towards the camera (n unnormalised)
            const Eigen::Vector3f d(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
            const TriangleLight& t = triangle_lights.Of(world, object, rh, k, to_light);
            const float n_dot_d = t.n.dot(d);
            const float n_dot_l = (n_dot_d > 0.0f ? -1.0f : 1.0f) * t.n_dot_l;
            lights[k] = 255.0f * (ambient + (1.0f - ambient) * std::max(0.0f, n_dot_l));
            // the texture level of the pixel's footprint on the surface, z / (f cos theta),
            // with cos theta = |n.d| / (|n| |d|) and |d| = 1 / cos of the pixel's ray, about 1
            const float norm_d = std::sqrt(d.squaredNorm());
            footprints_m[k] = z * inv_focal * t.norm_n * norm_d /
                              std::max(std::abs(n_dot_d), 1e-3f * t.norm_n * norm_d);
          }
          // the texture lookups in a loop of their own, so that their cache misses overlap
          for (int k = 0; k < kPacket; ++k) {
            Eigen::Vector3f colour = Eigen::Vector3f::Zero();
            if (objects[k] >= 0) {
              colour = lights[k] *
                       world.Albedo(
                           objects[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k], footprints_m[k]);
            }
            for (int c = 0; c < 3; ++c) colours[3 * k + c] = colour[c];
          }
        }
        // sensor noise
        if (rgb_sigma > 0.0f) {
          for (int r = 0; r < kTileH && v0 + r < H; ++r) {
            const int n = 3 * std::min(kTileW, W - u0);
            float* const lanes = &colours[3 * kTileW * r];
            const float* const row_noise = &noise[3 * (static_cast<size_t>(r) * W + u0)];
            for (int i = 0; i < n; ++i) lanes[i] += row_noise[i];
          }
        }
        // the bytes, a tile row at a time (its valid lanes are a prefix, contiguous in the
        // image)
        for (int r = 0; r < kTileH && v0 + r < H; ++r) {
          const int n = 3 * std::min(kTileW, W - u0);
          const float* in = &colours[3 * kTileW * r];
          std::uint8_t* bytes = &out[3 * (static_cast<size_t>(v0 + r) * W + u0)];
          ToBytes(in, n, bytes);
        }
      }
    }
  });
}

// step 4b: the z-buffer, in parallel over bands of rgb rows: each band takes the points that land
// in it from the ir rows that reach it, nearest wins (no atomics; the minimum does not depend on
// the order); cells nothing lands in are 0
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

// `*image` as (width x height) copy of `pixels`, in its own capacity
template <typename Image, typename Pixel>
void AssignImage(int width,
                 int height,
                 const std::vector<Pixel>& pixels,
                 Image* image,
                 std::vector<Pixel> Image::*data) {
  image->width = width;
  image->height = height;
  (image->*data).assign(pixels.begin(), pixels.end());
}

// the depth [m] the device reports for each raw disparity in [0, raw_invalid]: 0 off the grid, out
// of range, and for raw_invalid (no measurement)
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

}  // namespace

KinectSensor::KinectSensor(const KinectConfig& config, const WorldModel& world, int threads)
    : config_(config), world_(world) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (threads < 0) throw std::invalid_argument("KinectSensor: threads must be >= 0");
  workers_ = std::make_unique<Workers>(threads);
  depth_of_raw_ = DepthOfRawTable(config_);
}

KinectSensor::~KinectSensor() = default;

KinectCapture KinectSensor::Capture(const Pose& T_world_ir,
                                    TimestampNs t_ns,
                                    std::uint64_t seed,
                                    std::uint64_t frame_index) const {
  KinectCapture capture;
  Capture(T_world_ir, t_ns, seed, frame_index, &capture);
  return capture;
}

void KinectSensor::Capture(const Pose& T_world_ir,
                           TimestampNs t_ns,
                           std::uint64_t seed,
                           std::uint64_t frame_index,
                           KinectCapture* out) const {
  const KinectConfig& c = config_;
  tbb::task_arena& arena = workers_->arena;
  std::unique_ptr<Workspace> ws = workers_->Take();
  const size_t n_ir = static_cast<size_t>(c.ir_intrinsics.width) * c.ir_intrinsics.height;
  const size_t n_rgb = static_cast<size_t>(c.rgb_intrinsics.width) * c.rgb_intrinsics.height;
  ws->Resize(n_ir, n_rgb);
  const WorldSnapshot world = world_.SceneAt(t_ns);

  // rgb camera: colour, and the truth of the rgb camera (kept when registered); every pixel is
  // written, so the reused images need no clearing
  const int Wr = c.rgb_intrinsics.width, Hr = c.rgb_intrinsics.height;
  if (c.register_depth) {
    out->truth_depth.width = out->labels.width = Wr;
    out->truth_depth.height = out->labels.height = Hr;
    out->truth_depth.depth_m.resize(n_rgb);
    out->labels.ids.resize(n_rgb);
  }
  const auto ir_chain = [&] {
    CastIrRays(c, world, T_world_ir, arena, ws.get());
    // depth formation in the ir camera: window edges, lateral and axial noise, raw grid
    if (c.edges.enabled || c.noise.lateral) FindEdges(c, arena, ws.get());
    if (c.edges.enabled) {
      ApplyEdgeEffects(c, DeriveSeed(seed, kStreamEdges, frame_index), arena, ws.get());
    }
    FormDepth(c, depth_of_raw_, DeriveSeed(seed, kStreamDepth, frame_index), arena, ws.get());
  };
  const auto rgb_camera = [&] {
    CastRgbRays(c,
                world,
                T_world_ir * c.T_ir_rgb,
                DeriveSeed(seed, kStreamRgb, frame_index),
                arena,
                &out->rgb,
                c.register_depth ? out->truth_depth.depth_m.data() : ws->z_rgb.data(),
                c.register_depth ? out->labels.ids.data() : ws->ids_rgb.data());
  };
  // the two are independent until registration: run at once, a thread that finishes its share
  // of one stage's rows takes rows of the other instead of waiting at the stage's end. Every
  // stage draws its noise by row, so the bytes do not depend on the schedule.
  arena.execute([&] { tbb::parallel_invoke(ir_chain, rgb_camera); });

  const int Wi = c.ir_intrinsics.width, Hi = c.ir_intrinsics.height;
  if (c.register_depth) {
    RegisterToRgb(c, arena, *ws, &out->depth);
  } else {
    AssignImage(Wi, Hi, ws->depth_ir, &out->depth, &DepthImage::depth_m);
    AssignImage(Wi, Hi, ws->z_ir, &out->truth_depth, &DepthImage::depth_m);
    AssignImage(Wi, Hi, ws->ids_ir, &out->labels, &LabelImage::ids);
  }
  out->intrinsics = depth_intrinsics();
  out->T_ir_camera = T_ir_camera();
  workers_->Give(std::move(ws));
}

}  // namespace rgbdlab::sim
