#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/random.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of RandomSample().
struct RandomSamplingConfig {
  /// Fraction of the points to keep [1]; the output has round(ratio * n) points. Paper 000 uses
  /// random sampling as the baseline of the bionic filter; 0.5 is our default. @pre in [0, 1].
  double ratio = 0.5;
  /// When >= 0, keep min(target_count, n) points instead of using `ratio` [points]. @pre >= -1.
  int target_count = -1;
  std::uint64_t seed = 0;  ///< Seed of the selection (DESIGN.md determinism rule).

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(ratio));
    a->Visit(RGBDLAB_NVP(target_count));
    a->Visit(RGBDLAB_NVP(seed));
  }
};

/// Keeps a uniformly random subset of the points (without replacement), in input order. The same
/// seed gives the same subset with every compiler and standard library.
/// @throws std::exception if the config is invalid.
PointCloud RandomSample(const PointCloud& cloud, const RandomSamplingConfig& config = {});

/// Chooses m distinct indices out of [0, n) uniformly (partial Fisher-Yates on `rng`, unbiased
/// integer draws) and returns them sorted ascending. @pre m <= n.
std::vector<size_t> SampleIndices(size_t n, size_t m, Rng* rng);

}  // namespace rgbdlab::slam
