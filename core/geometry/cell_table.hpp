#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::geometry {

/// Exact nearest-neighbour queries over short distances: the points sorted by cubic cell, and a
/// dense table, over the cells of their bounding box, of where each cell's points begin.
///
/// The cells of a row along x are contiguous, so a query reads two table entries and scans one
/// run of points for each row that the box of its search radius overlaps: a few rows when the
/// radius is about a cell or less, however far from a tree's root the answer would lie. ICP's
/// later iterations are such queries: the last iteration's match bounds the search to a few
/// millimetres (AlignIcpFast). For wide searches a KdTree is faster.
/// Immutable after construction, so queries may run from many threads; deterministic.
class CellTable {
 public:
  /// Most cells the table holds (16 MB): a cloud whose box needs more gets coarser cells.
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 22;

  /// Builds the table, with cells of cell_size_m, or of a power of two times it where the
  /// cloud's box would need more than kMaxCells of them (cell_size_m() tells).
  /// @pre every point is finite and cell_size_m > 0.
  /// @throws std::exception if a point lies more than 2^20 cells of cell_size_m from the origin.
  CellTable(const PointCloud& points, double cell_size_m);

  size_t size() const { return points_.size(); }
  double cell_size_m() const { return cell_size_m_; }

  /// Index of the nearest point to q with squared distance <= max_dist_sq [m^2], or -1 when none
  /// is that close; on success writes its squared distance to *dist_sq (may be null). Among
  /// points at the same distance the first in cell order (the cells of cell_size_m(), x fastest,
  /// then y, z; input order within a cell) wins.
  int Nearest(const Eigen::Vector3d& q, double max_dist_sq, double* dist_sq) const;

 private:
  std::int64_t CellOf(double x) const;
  // sets cell0_ and extent_ to the box of the points' cells; returns its number of cells
  double BoundingCells(const PointCloud& points);

  double cell_size_m_;
  double inverse_;
  std::int64_t cell0_[3] = {0, 0, 0};    // the box's first cell
  std::int64_t extent_[3] = {0, 0, 0};   // and its cells per axis
  std::vector<Eigen::Vector3d> points_;  // sorted by cell (linear index, x fastest), then input
  std::vector<int> indices_;             // sorted position -> input index
  // first sorted point of each cell of the box, by linear index, then size() (where the last
  // cell ends)
  std::vector<int> start_;
};

}  // namespace rgbdlab::geometry
