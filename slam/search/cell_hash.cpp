#include "slam/search/cell_hash.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/vector_clones.hpp"
#include "slam/search/next_above.hpp"

namespace rgbdlab::slam {

namespace {

constexpr int kBits = 21;  // per coordinate of a cell key
constexpr std::int64_t kOffset = std::int64_t{1} << (kBits - 1);

std::uint64_t Key(std::int64_t x, std::int64_t y, std::int64_t z) {
  return static_cast<std::uint64_t>(x + kOffset) |
         (static_cast<std::uint64_t>(y + kOffset) << kBits) |
         (static_cast<std::uint64_t>(z + kOffset) << (2 * kBits));
}

// Fibonacci hashing: the top bits of key * 2^64 / golden ratio
std::uint64_t Hash(std::uint64_t key) {
  return key * 0x9E3779B97F4A7C15ull;
}

}  // namespace

std::int64_t CellHash::CellOf(double x) const {
  // floor without libm's call (SSE2 has no rounding instruction); clamped far beyond the 2^20
  // cells of a key, so that the conversion is defined for every finite x
  const double scaled = std::clamp(x * inverse_, -1e12, 1e12);
  const auto truncated = static_cast<std::int64_t>(scaled);
  return truncated - (scaled < static_cast<double>(truncated) ? 1 : 0);
}

CellHash::CellHash(const PointCloud& points, double cell_size_m)
    : cell_size_m_(cell_size_m), inverse_(1.0 / cell_size_m) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    throw std::invalid_argument("CellHash: cell_size_m must be > 0 and finite");
  }
  if (points.size() >= static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw std::invalid_argument("CellHash: too many points");
  }
  // (key, input index) pairs are unique, so the sorted order is fully determined
  std::vector<std::pair<std::uint64_t, int>> keyed(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("CellHash: point " + std::to_string(i) + " is not finite");
    }
    std::int64_t c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = CellOf(points[i][d]);
      if (c[d] < -kOffset || c[d] >= kOffset) {
        throw std::invalid_argument("CellHash: point " + std::to_string(i) +
                                    " lies beyond 2^20 cells of " + std::to_string(cell_size_m) +
                                    " m from the origin");
      }
    }
    keyed[i] = {Key(c[0], c[1], c[2]), static_cast<int>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  points_.resize(points.size());
  indices_.resize(points.size());
  std::vector<Slot> cells;
  for (size_t i = 0; i < keyed.size(); ++i) {
    points_[i] = points[static_cast<size_t>(keyed[i].second)];
    indices_[i] = keyed[i].second;
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      if (!cells.empty()) cells.back().end = static_cast<int>(i);
      cells.push_back({keyed[i].first, static_cast<int>(i), static_cast<int>(i)});
    }
  }
  if (!cells.empty()) cells.back().end = static_cast<int>(keyed.size());

  // at most half full, so that a probe for an empty cell ends after a slot or two
  const std::uint64_t capacity = std::bit_ceil(std::max<std::uint64_t>(16, 2 * cells.size()));
  mask_ = capacity - 1;
  slots_.assign(capacity, Slot{kEmpty, 0, 0});
  shift_ = 64 - std::countr_zero(capacity);
  for (const Slot& cell : cells) {
    std::uint64_t s = Hash(cell.key) >> shift_;
    while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
    slots_[s] = cell;
  }
}

const CellHash::Slot* CellHash::Find(std::uint64_t key) const {
  for (std::uint64_t s = Hash(key) >> shift_;; s = (s + 1) & mask_) {
    const Slot& slot = slots_[s];
    if (slot.key == key) return &slot;
    if (slot.key == kEmpty) return nullptr;
  }
}

RGBDLAB_VECTOR_CLONES int CellHash::Nearest(const Eigen::Vector3d& q,
                                            double max_dist_sq,
                                            double* dist_sq) const {
  if (points_.empty() || !(max_dist_sq >= 0.0) || !q.allFinite()) return -1;
  // the cells of the box around the search ball; the margin covers the rounding of the bound
  const double r = std::sqrt(max_dist_sq) * (1.0 + 1e-12) + 1e-12;
  std::int64_t lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::max(CellOf(q[d] - r), -kOffset);
    hi[d] = std::min(CellOf(q[d] + r), kOffset - 1);
    if (lo[d] > hi[d]) return -1;
  }
  // best_d2 starts just above the bound so that a point at exactly the bound is accepted
  double best_d2 = NextAbove(max_dist_sq);
  int best = -1;
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
        const Slot* cell = Find(Key(x, y, z));
        if (cell == nullptr) continue;
        for (int i = cell->begin; i < cell->end; ++i) {
          const double d2 = (points_[static_cast<size_t>(i)] - q).squaredNorm();
          if (d2 < best_d2) {
            best_d2 = d2;
            best = i;
          }
        }
      }
    }
  }
  if (best < 0) return -1;
  if (dist_sq != nullptr) *dist_sq = best_d2;
  return indices_[static_cast<size_t>(best)];
}

}  // namespace rgbdlab::slam
