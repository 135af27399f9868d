#pragma once

/// Seeded random numbers that give the same values with every standard library.
///
/// `std::normal_distribution` and `std::uniform_real_distribution` are implementation-defined, so
/// rgbdlab draws from `std::mt19937_64` (whose output the standard fixes) through its own
/// transforms.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace rgbdlab {

/// Mixes a base seed with stream ids (frame index, pixel row, ...) into an independent seed
/// (splitmix64 finaliser).
constexpr std::uint64_t DeriveSeed(std::uint64_t base, std::uint64_t a, std::uint64_t b = 0) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (a + 1) + 0xBF58476D1CE4E5B9ull * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A seeded generator with portable uniform and Gaussian draws.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal by the Box-Muller transform (both values used).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }
  /// Normal with the given mean and standard deviation.
  double Gaussian(double mean, double sigma) { return mean + sigma * Gaussian(); }
  /// Raw 64 random bits.
  std::uint64_t Bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rgbdlab
