#include "core/geometry/cell_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/geometry/next_above.hpp"
#include "core/vector_clones.hpp"

namespace rgbdlab::geometry {

namespace {
constexpr std::int64_t kReach = std::int64_t{1} << 20;  // cells from the origin, per axis
}  // namespace

std::int64_t CellTable::CellOf(double x) const {
  // floor without libm's call (SSE2 has no rounding instruction); clamped far beyond the 2^20
  // cells of a point, so that the conversion is defined for every finite x
  const double scaled = std::clamp(x * inverse_, -1e12, 1e12);
  const auto truncated = static_cast<std::int64_t>(scaled);
  return truncated - (scaled < static_cast<double>(truncated) ? 1 : 0);
}

CellTable::CellTable(const PointCloud& points, double cell_size_m)
    : cell_size_m_(cell_size_m), inverse_(1.0 / cell_size_m) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m) || !std::isfinite(inverse_)) {
    throw std::invalid_argument("CellTable: cell_size_m must be > 0 and finite");
  }
  if (points.size() >= static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw std::invalid_argument("CellTable: too many points");
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw std::invalid_argument("CellTable: point " + std::to_string(i) + " is not finite");
    }
    for (int d = 0; d < 3; ++d) {
      const std::int64_t c = CellOf(points[i][d]);
      if (c < -kReach || c >= kReach) {
        throw std::invalid_argument("CellTable: point " + std::to_string(i) +
                                    " lies beyond 2^20 cells of " + std::to_string(cell_size_m) +
                                    " m from the origin");
      }
    }
  }
  if (points.empty()) return;

  // the box of the points' cells; twice the cells' size while it would not fit the table
  double cells = BoundingCells(points);
  while (cells > static_cast<double>(kMaxCells)) {
    cell_size_m_ *= 2.0;
    inverse_ = 1.0 / cell_size_m_;
    cells = BoundingCells(points);
  }

  // counting sort by cell, in input order within a cell
  std::vector<int> cell_of(points.size());
  start_.assign(static_cast<size_t>(cells) + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    const std::int64_t linear =
        (CellOf(p.x()) - cell0_[0]) +
        extent_[0] * ((CellOf(p.y()) - cell0_[1]) + extent_[1] * (CellOf(p.z()) - cell0_[2]));
    cell_of[i] = static_cast<int>(linear);
    ++start_[static_cast<size_t>(linear) + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  points_.resize(points.size());
  indices_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const int k = start_[static_cast<size_t>(cell_of[i])]++;
    points_[static_cast<size_t>(k)] = points[i];
    indices_[static_cast<size_t>(k)] = static_cast<int>(i);
  }
  // each cell's cursor has reached where the next cell begins
  std::copy_backward(start_.begin(), start_.end() - 1, start_.end());
  start_[0] = 0;
}

double CellTable::BoundingCells(const PointCloud& points) {
  std::int64_t hi[3];
  for (int d = 0; d < 3; ++d) {
    cell0_[d] = std::numeric_limits<std::int64_t>::max();
    hi[d] = std::numeric_limits<std::int64_t>::min();
  }
  for (const Eigen::Vector3d& p : points) {
    for (int d = 0; d < 3; ++d) {
      const std::int64_t c = CellOf(p[d]);
      cell0_[d] = std::min(cell0_[d], c);
      hi[d] = std::max(hi[d], c);
    }
  }
  double cells = 1.0;
  for (int d = 0; d < 3; ++d) {
    extent_[d] = hi[d] - cell0_[d] + 1;
    cells *= static_cast<double>(extent_[d]);
  }
  return cells;
}

RGBDLAB_VECTOR_CLONES int CellTable::Nearest(const Eigen::Vector3d& q,
                                             double max_dist_sq,
                                             double* dist_sq) const {
  if (points_.empty() || !(max_dist_sq >= 0.0) || !q.allFinite()) return -1;
  // the cells of the box around the search ball, within the table; the margin covers the
  // rounding of the bound
  const double r = std::sqrt(max_dist_sq) * (1.0 + 1e-12) + 1e-12;
  std::int64_t lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::max(CellOf(q[d] - r) - cell0_[d], std::int64_t{0});
    hi[d] = std::min(CellOf(q[d] + r) - cell0_[d], extent_[d] - 1);
    if (lo[d] > hi[d]) return -1;
  }
  // best_d2 starts just above the bound so that a point at exactly the bound is accepted. (A
  // row whose distance from q exceeds the best so far could be skipped, but on ICP's searches
  // the test costs more than the rows it skips.)
  double best_d2 = NextAbove(max_dist_sq);
  int best = -1;
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
      // the row's cells lo[0]..hi[0] hold one run of sorted points
      const std::int64_t row = extent_[0] * (y + extent_[1] * z);
      const int end = start_[static_cast<size_t>(row + hi[0] + 1)];
      for (int i = start_[static_cast<size_t>(row + lo[0])]; i < end; ++i) {
        const double d2 = (points_[static_cast<size_t>(i)] - q).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = i;
        }
      }
    }
  }
  if (best < 0) return -1;
  if (dist_sq != nullptr) *dist_sq = best_d2;
  return indices_[static_cast<size_t>(best)];
}

}  // namespace rgbdlab::geometry
