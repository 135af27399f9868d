#pragma once

/// The Kinect v1 depth error model as plain functions, each tested against its source's numbers,
/// and the emulator's random draws: a counter-based generator per image row and normal draws by
/// table (tests/sim/sensors/kinect_noise_test.cpp). Inline: they run once per pixel.

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/vector_clones.hpp"
#include "sim/sensors/kinect_config.hpp"

namespace rgbdlab::sim {

/// `choose ? a : b` for floats by bit masks, which GCC vectorises in loops over pixels (with its
/// default -ftrapping-math, a ?: of computed values often stays a branch).
inline float SelectFloat(bool choose, float a, float b) {
  const std::uint32_t mask = choose ? ~0u : 0u;
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) |
                              (std::bit_cast<std::uint32_t>(b) & ~mask));
}

/// Axial noise [m], the standard deviation of depth along z ([Nguyen] eq. (1)-(2)):
/// sigma_z = a + b (z - z0)^2, plus c / sqrt(z) * theta^2 / (pi/2 - theta)^2 beyond theta_0.
/// `z_m` > 0 [m]; `theta_rad` in [0, pi/2) is the incidence angle.
inline double AxialSigmaM(const KinectNoiseConfig& noise, double z_m, double theta_rad) {
  const double dz = z_m - noise.axial_z0_m;
  double sigma = noise.axial_a_m + noise.axial_b_per_m * dz * dz;
  // the angle term of eq. (2) beyond theta_0 (60 deg)
  if (theta_rad > noise.axial_angle_from_deg * std::numbers::pi / 180.0) {
    const double r = theta_rad / (std::numbers::pi / 2.0 - theta_rad);
    sigma += noise.axial_c_m / std::sqrt(z_m) * r * r;
  }
  return sigma;
}

/// The axial noise in 1/Z [1/m], sigma_z(z, theta) / z^2 written in d = 1/Z without a division or
/// an acos: a d^2 + b (1 - z0 d)^2, plus c d^2.5 r^2 beyond theta_0, where `angle_ratio` r is
/// theta / (pi/2 - theta) (pass 0 below theta_0). `inv_depth_per_m` >= 0. In double, or in float
/// (the sensor's per-pixel loops, four pixels at a time).
template <typename Real>
inline Real AxialInverseDepthSigma(const KinectNoiseConfig& noise,
                                   Real inv_depth_per_m,
                                   Real angle_ratio = 0) {
  const Real d = inv_depth_per_m;
  const Real e = Real{1} - static_cast<Real>(noise.axial_z0_m) * d;
  // the angle term adds 0 below theta_0: no branch, so that loops over pixels vectorise
  return static_cast<Real>(noise.axial_a_m) * d * d +
         static_cast<Real>(noise.axial_b_per_m) * e * e +
         static_cast<Real>(noise.axial_c_m) * std::sqrt(d) * d * d * angle_ratio * angle_ratio;
}

/// The angle factor r = theta / (pi/2 - theta) of [Nguyen] eq. (2) and (3) from cos theta, in float
/// and without acos, branches or tables, so that loops over pixels vectorise: pi/2 - theta =
/// asin(cos theta) by the polynomial of Cephes' asinf (relative error of r < 1e-6). `cos_theta` is
/// clamped to [1/8192, 1]: r grows without bound as theta nears 90 deg.
inline float AngleRatioOfCos(float cos_theta) {
  constexpr float kHalfPi = std::numbers::pi_v<float> / 2.0f;
  const float floored = SelectFloat(cos_theta > 1.0f / 8192.0f, cos_theta, 1.0f / 8192.0f);
  const float c = SelectFloat(floored < 1.0f, floored, 1.0f);
  // asin(c) for c <= 1/2 (x = c, z = c^2); above, asin(c) = pi/2 - 2 asin(x) with x = sqrt(z),
  // z = (1 - c) / 2, which gives theta = 2 asin(x) without cancellation
  const bool above_half = c > 0.5f;
  const float z_above = 0.5f * (1.0f - c);
  const float x = SelectFloat(above_half, std::sqrt(z_above), c);
  const float z = SelectFloat(above_half, z_above, c * c);
  // asin(x) = x + x z P(z) with Cephes' polynomial P
  float poly = 4.2163199048e-2f;
  poly = poly * z + 2.4181311049e-2f;
  poly = poly * z + 4.5470025998e-2f;
  poly = poly * z + 7.4953002686e-2f;
  poly = poly * z + 1.6666752422e-1f;
  const float p = x + x * z * poly;
  const float theta = SelectFloat(above_half, 2.0f * p, kHalfPi - p);
  const float complement = SelectFloat(above_half, kHalfPi - 2.0f * p, p);  // pi/2 - theta
  return theta / complement;
}

/// Lateral noise [px] ([Nguyen] eq. (3)): sigma_L = a + b theta / (pi/2 - theta).
inline double LateralSigmaPx(const KinectNoiseConfig& noise, double theta_rad) {
  return noise.lateral_a_px + noise.lateral_b_px * theta_rad / (std::numbers::pi / 2.0 - theta_rad);
}

/// The standard deviation in 1/Z [1/m] that gives `sigma_z_m` at depth `z_m`:
/// sigma_d = sigma_z / z^2 (first order of 1/Z).
inline double InverseDepthSigma(double sigma_z_m, double z_m) {
  return sigma_z_m / (z_m * z_m);
}

/// The raw disparity of an inverse depth [1/m], rounded half away from zero; may be outside
/// [0, raw_invalid).
inline long RawDisparity(const KinectQuantisationConfig& q, double inv_depth_per_m) {
  return RawDisparityOf(q.law(), inv_depth_per_m);
}

/// RawDisparity(), or `raw_invalid` where that is outside [0, raw_invalid): without a branch, so
/// that loops over pixels vectorise.
inline int RawDisparityOrInvalid(const KinectQuantisationConfig& q, double inv_depth_per_m) {
  const double raw = (q.offset_inv_m - inv_depth_per_m) * (1.0 / q.step_inv_m);
  const double rounded = raw + (raw < 0.0 ? -0.5 : 0.5);  // truncated below: half away from 0
  // its truncation is in [0, raw_invalid) iff it is in (-1, raw_invalid); false for NaN
  const double invalid = q.raw_invalid;
  const bool valid = (rounded > -1.0) & (rounded < invalid);
  return static_cast<int>(valid ? rounded : invalid);
}

/// The depth [m] the device reports for a raw disparity in [0, raw_invalid) (whole millimetres
/// when `round_to_mm`), or 0 when its inverse depth is not positive.
inline double DepthOfRawDisparity(const KinectQuantisationConfig& q, long raw) {
  return rgbdlab::DepthOfRawDisparity(q.law(), raw, q.round_to_mm);
}

/// Snaps an inverse depth [1/m] to the raw 11-bit disparity grid and returns the depth [m] the
/// device reports (whole millimetres when `round_to_mm`), or 0 when the raw value is off the grid.
inline double QuantiseInverseDepth(const KinectQuantisationConfig& q, double inv_depth_per_m) {
  const long raw = RawDisparity(q, inv_depth_per_m);
  if (raw < 0 || raw >= q.raw_invalid) return 0.0;
  return DepthOfRawDisparity(q, raw);
}

/// The random numbers of one image row: splitmix64 from a seed (DeriveSeed(stream seed, row)), so
/// rows draw the same numbers whichever thread runs them; seeding is free, unlike mt19937_64's 312
/// words.
class RowRng {
 public:
  explicit RowRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Bits() { return Mix(state_ += kGamma); }
  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Bits() >> 11) * 0x1.0p-53; }
  /// The word that the k-th next call of Bits() (from 0) will return: words depend on their index
  /// only, so that a loop over a row's pixels draws them all at once (vectorised).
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

/// Standard normal draws by inverse-CDF lookup: a uniform 32-bit draw picks a point of the
/// normal's quantile function, tabulated at 4096 probabilities and linearly interpolated. Five
/// times cheaper than Box-Muller; the table is scaled to exactly unit variance and its tails end
/// at about +-3.8 sigma (the quantile of 1/16384).
class NormalQuantiles {
 public:
  /// The one table (built on first use).
  static const NormalQuantiles& Get();
  /// The standard normal of a uniform 32-bit value.
  RGBDLAB_INLINE_IN_CLONES double operator()(std::uint32_t bits) const {
    const std::uint32_t i = bits >> (32 - kBits);
    const double frac = static_cast<double>(bits & ((1u << (32 - kBits)) - 1)) * kFracScale;
    return x_[i] + frac * (x_[i + 1] - x_[i]);
  }

 private:
  static constexpr int kBits = 12;
  static constexpr int kN = 1 << kBits;
  static constexpr double kFracScale = 1.0 / static_cast<double>(1u << (32 - kBits));

  NormalQuantiles();

  double x_[kN + 1];
};

/// Two standard normal draws per 64-bit word of a RowRng, its low half first.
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
  /// The next `n` draws as floats, as n calls would give them, in passes over arrays: the words
  /// (vectorised), then their halves' lookups. `halves`: n + 1 of scratch.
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

}  // namespace rgbdlab::sim
