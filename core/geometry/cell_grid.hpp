#pragma once

/// A uniform grid of cubic cells over a point cloud, for exact radius and k-nearest queries on
/// dense clouds (voxelized scans), where it is several times faster than a k-d tree because the
/// neighbours of all the points of one cell come from the same block of cells.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"
#include "core/vector_clones.hpp"

namespace rgbdlab::geometry {

/// Cells of edge cell_size_m, anchored at the cloud's minimum corner. The points are stored
/// sorted by cell (cells in linear order, x fastest, then y, then z; input order within a cell),
/// so that the points of a cell, and of a row of cells along x, are contiguous. Immutable after
/// construction: queries may run from many threads. Everything is deterministic.
class CellGrid {
 public:
  /// A contiguous range [begin, end) of sorted points.
  using Range = std::pair<int, int>;

  /// Builds the grid. @pre every point is finite and cell_size_m > 0.
  /// @throws std::exception if the cloud spans more than 2^62 cells or 2^31 points.
  CellGrid(const PointCloud& points, double cell_size_m) : cell_size_m_(cell_size_m) {
    if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
      throw std::invalid_argument("CellGrid: cell_size_m must be > 0 and finite");
    }
    if (points.size() >= static_cast<size_t>(std::numeric_limits<int>::max())) {
      throw std::invalid_argument("CellGrid: too many points");
    }
    if (points.empty()) return;
    lo_ = points[0];
    Eigen::Vector3d hi = points[0];
    for (const Eigen::Vector3d& p : points) {
      lo_ = lo_.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double inverse = 1.0 / cell_size_m;
    double cells = 1.0;
    for (int d = 0; d < 3; ++d) {
      const double e = std::floor((hi[d] - lo_[d]) * inverse) + 1.0;
      cells *= e;
      if (!(cells < 4.0e18)) {
        throw std::invalid_argument("CellGrid: the cloud spans too many cells of " +
                                    std::to_string(cell_size_m) + " m");
      }
      extent_[d] = static_cast<std::int64_t>(e);
    }

    // (linear cell key, input index) pairs are unique, so the sorted order is fully determined
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      std::int64_t c[3];
      for (int d = 0; d < 3; ++d) {
        c[d] = std::clamp(static_cast<std::int64_t>((points[i][d] - lo_[d]) * inverse),
                          std::int64_t{0},
                          extent_[d] - 1);
      }
      keys[i] = {Linear(c[0], c[1], c[2]), static_cast<std::uint32_t>(i)};
    }
    std::sort(keys.begin(), keys.end());
    points_.resize(points.size());
    indices_.resize(points.size());
    for (size_t i = 0; i < keys.size(); ++i) {
      points_[i] = points[keys[i].second];
      indices_[i] = static_cast<int>(keys[i].second);
      if (i == 0 || keys[i].first != keys[i - 1].first) {
        cell_keys_.push_back(keys[i].first);
        cell_begin_.push_back(static_cast<int>(i));
      }
    }
    cell_begin_.push_back(static_cast<int>(points.size()));
  }

  double cell_size_m() const { return cell_size_m_; }
  /// Number of points (all of the cloud's).
  size_t size() const { return points_.size(); }
  /// Number of occupied cells.
  size_t num_cells() const { return cell_keys_.size(); }
  /// The points of occupied cell `cell` (0 <= cell < num_cells()), as a range of sorted points.
  Range CellRange(size_t cell) const { return {cell_begin_[cell], cell_begin_[cell + 1]}; }
  /// Sorted point i (0 <= i < size()).
  const Eigen::Vector3d& point(int i) const { return points_[static_cast<size_t>(i)]; }
  /// Index in the input cloud of sorted point i.
  int index(int i) const { return indices_[static_cast<size_t>(i)]; }

  /// Integer coordinates of occupied cell `cell`.
  Eigen::Matrix<std::int64_t, 3, 1> CellCoord(size_t cell) const {
    const std::uint64_t key = cell_keys_[cell];
    const auto plane = static_cast<std::uint64_t>(extent_[0] * extent_[1]);
    const auto row = static_cast<std::uint64_t>(extent_[0]);
    return {static_cast<std::int64_t>(key % row),
            static_cast<std::int64_t>((key % plane) / row),
            static_cast<std::int64_t>(key / plane)};
  }

  /// Replaces *ranges by the point ranges of the occupied cells within Chebyshev distance
  /// `radius` [cells] of cell coordinate c: one range per row along x, rows ordered by z, then y.
  void BlockRanges(const Eigen::Matrix<std::int64_t, 3, 1>& c,
                   std::int64_t radius,
                   std::vector<Range>* ranges) const {
    ranges->clear();
    const std::int64_t x0 = std::max<std::int64_t>(c[0] - radius, 0);
    const std::int64_t x1 = std::min<std::int64_t>(c[0] + radius, extent_[0] - 1);
    const std::int64_t y0 = std::max<std::int64_t>(c[1] - radius, 0);
    const std::int64_t y1 = std::min<std::int64_t>(c[1] + radius, extent_[1] - 1);
    const std::int64_t z0 = std::max<std::int64_t>(c[2] - radius, 0);
    const std::int64_t z1 = std::min<std::int64_t>(c[2] + radius, extent_[2] - 1);
    for (std::int64_t z = z0; z <= z1; ++z) {
      for (std::int64_t y = y0; y <= y1; ++y) {
        const auto first = std::lower_bound(cell_keys_.begin(), cell_keys_.end(), Linear(x0, y, z));
        const auto last = std::upper_bound(first, cell_keys_.end(), Linear(x1, y, z));
        if (first == last) continue;
        ranges->emplace_back(cell_begin_[static_cast<size_t>(first - cell_keys_.begin())],
                             cell_begin_[static_cast<size_t>(last - cell_keys_.begin())]);
      }
    }
  }

  /// A lower bound on the distance from q, a point of cell c, to any point outside the block
  /// of `radius` around c [m]; infinite when the block covers the whole grid. A point at a
  /// smaller distance than this is inside the block.
  double BlockClearance(const Eigen::Vector3d& q,
                        const Eigen::Matrix<std::int64_t, 3, 1>& c,
                        std::int64_t radius) const {
    double clearance = std::numeric_limits<double>::infinity();
    for (int d = 0; d < 3; ++d) {
      if (c[d] - radius > 0) {
        const double face = lo_[d] + static_cast<double>(c[d] - radius) * cell_size_m_;
        clearance = std::min(clearance, q[d] - face);
      }
      if (c[d] + radius < extent_[d] - 1) {
        const double face = lo_[d] + static_cast<double>(c[d] + radius + 1) * cell_size_m_;
        clearance = std::min(clearance, face - q[d]);
      }
    }
    // margin for the rounding of the cell keys (1 nm at coordinates up to 1e6 m)
    return clearance - 1e-9 * (1.0 + lo_.cwiseAbs().maxCoeff() * 1e-3);
  }

  /// True when the block of `radius` around c covers every cell.
  bool BlockCoversGrid(const Eigen::Matrix<std::int64_t, 3, 1>& c, std::int64_t radius) const {
    for (int d = 0; d < 3; ++d) {
      if (c[d] - radius > 0 || c[d] + radius < extent_[d] - 1) return false;
    }
    return true;
  }

 private:
  std::uint64_t Linear(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::uint64_t>(x + extent_[0] * (y + extent_[1] * z));
  }

  double cell_size_m_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();  // minimum corner of the cloud [m]
  std::int64_t extent_[3] = {0, 0, 0};            // cells per axis
  std::vector<Eigen::Vector3d> points_;           // sorted by cell
  std::vector<int> indices_;                      // sorted position -> input index
  std::vector<std::uint64_t> cell_keys_;          // occupied cells, ascending linear key
  std::vector<int> cell_begin_;                   // first sorted point of each cell, + size()
};

/// The points of a block of cells (CellGrid::BlockRanges), coordinate by coordinate, so that the
/// distance loops over them vectorise; the sums of squares run in squaredNorm()'s order, so the
/// distances are the bits of (p - q).squaredNorm(). Inlined into the caller's clones.
struct BlockPoints {
  std::vector<double> x, y, z;

  RGBDLAB_INLINE_IN_CLONES void Fill(const CellGrid& grid,
                                     const std::vector<CellGrid::Range>& ranges) {
    x.clear();
    y.clear();
    z.clear();
    for (const auto& [b, e] : ranges) {
      for (int j = b; j < e; ++j) {
        const Eigen::Vector3d& p = grid.point(j);
        x.push_back(p.x());
        y.push_back(p.y());
        z.push_back(p.z());
      }
    }
  }
  size_t size() const { return x.size(); }
  Eigen::Vector3d operator[](size_t j) const { return {x[j], y[j], z[j]}; }

  /// The squared distances to q that are <= bound_d2, appended to *d2 in block order.
  /// Branch-free: every distance is stored, and the slot advances only for those kept.
  RGBDLAB_INLINE_IN_CLONES void Within(const Eigen::Vector3d& q,
                                       double bound_d2,
                                       std::vector<double>* d2) const {
    const size_t n = x.size();
    const size_t base = d2->size();
    d2->resize(base + n);
    double* const out = d2->data() + base;
    size_t kept = 0;
    ForEachDistance(q, [&](size_t, double d) {
      out[kept] = d;
      kept += d <= bound_d2 ? 1 : 0;
    });
    d2->resize(base + kept);
  }

  /// The indices of the points strictly closer to q than sqrt(r2), in block order, into
  /// *indices (resized to the block); returns their count. Branch-free as Within().
  RGBDLAB_INLINE_IN_CLONES int Inside(const Eigen::Vector3d& q,
                                      double r2,
                                      std::vector<int>* indices) const {
    indices->resize(x.size());
    int* const out = indices->data();
    int count = 0;
    ForEachDistance(q, [&](size_t j, double d) {
      out[count] = static_cast<int>(j);
      count += d < r2 ? 1 : 0;
    });
    return count;
  }

 private:
  template <typename Body>
  RGBDLAB_INLINE_IN_CLONES void ForEachDistance(const Eigen::Vector3d& q, const Body& body) const {
    const double qx = q.x(), qy = q.y(), qz = q.z();
    for (size_t j = 0; j < x.size(); ++j) {
      const double dx = x[j] - qx;
      const double dy = y[j] - qy;
      const double dz = z[j] - qz;
      body(j, dx * dx + dy * dy + dz * dz);
    }
  }
};

}  // namespace rgbdlab::geometry
