#include "slam/filters/random_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/check.hpp"

namespace rgbdlab::slam {

namespace {

// uniform integer in [0, bound) by rejection, so no modulo bias and no library distribution
std::uint64_t UniformIndex(Rng* rng, std::uint64_t bound) {
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t bits = rng->Bits();
  while (bits >= limit) bits = rng->Bits();
  return bits % bound;
}

}  // namespace

std::optional<std::string> RandomSamplingConfig::Validate() const {
  if (!(ratio >= 0.0 && ratio <= 1.0)) return "RandomSamplingConfig::ratio must be in [0, 1]";
  if (target_count < -1) return "RandomSamplingConfig::target_count must be >= -1";
  return std::nullopt;
}

std::vector<size_t> SampleIndices(size_t n, size_t m, Rng* rng) {
  RGBDLAB_CHECK(m <= n, "SampleIndices: m must be <= n");
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  for (size_t i = 0; i < m; ++i) {
    const size_t j = i + static_cast<size_t>(UniformIndex(rng, n - i));
    std::swap(order[i], order[j]);
  }
  // the chosen indices in increasing order (a sort of them, in O(n))
  std::vector<char> chosen(n, 0);
  for (size_t i = 0; i < m; ++i) chosen[order[i]] = 1;
  std::vector<size_t> out;
  out.reserve(m);
  for (size_t i = 0; i < n; ++i) {
    if (chosen[i]) out.push_back(i);
  }
  return out;
}

PointCloud RandomSample(const PointCloud& cloud, const RandomSamplingConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const size_t n = cloud.size();
  const size_t m = config.target_count >= 0
                       ? std::min(n, static_cast<size_t>(config.target_count))
                       : static_cast<size_t>(std::llround(config.ratio * static_cast<double>(n)));
  Rng rng(config.seed);
  PointCloud out;
  out.reserve(m);
  for (const size_t i : SampleIndices(n, m, &rng)) out.push_back(cloud[i]);
  return out;
}

}  // namespace rgbdlab::slam
