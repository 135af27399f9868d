#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::slam {

/// Exact nearest-neighbour queries over short distances: the points hashed by cubic cell.
///
/// A query visits the cells that the box of its search radius overlaps, so it costs a handful of
/// hash probes when the radius is about a cell or less, however far from the tree's root the
/// answer would lie. ICP's later iterations are such queries: the last iteration's match bounds
/// the search to a few millimetres (AlignIcpFast). For wide searches a KdTree is faster.
/// Immutable after construction, so queries may run from many threads; deterministic.
class CellHash {
 public:
  /// Builds the hash. @pre every point is finite and cell_size_m > 0.
  /// @throws std::exception if a point lies more than 2^20 cells from the origin.
  CellHash(const PointCloud& points, double cell_size_m);

  size_t size() const { return points_.size(); }
  double cell_size_m() const { return cell_size_m_; }

  /// Index of the nearest point to q with squared distance <= max_dist_sq [m^2], or -1 when none
  /// is that close; on success writes its squared distance to *dist_sq (may be null). Among
  /// points at the same distance the first in cell order (x fastest, then y, z; input order
  /// within a cell) wins.
  int Nearest(const Eigen::Vector3d& q, double max_dist_sq, double* dist_sq) const;

 private:
  struct Slot {
    std::uint64_t key;
    int begin;  // the cell's sorted points [begin, end)
    int end;
  };
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  std::int64_t CellOf(double x) const;
  // the slot of a cell key, or null when no point lies in that cell
  const Slot* Find(std::uint64_t key) const;

  double cell_size_m_;
  double inverse_;
  std::vector<Eigen::Vector3d> points_;  // sorted by cell key, then input index
  std::vector<int> indices_;             // sorted position -> input index
  std::vector<Slot> slots_;              // open addressing, linear probing; size a power of 2
  std::uint64_t mask_ = 0;
  int shift_ = 64;  // a hash's top bits index the slots
};

}  // namespace rgbdlab::slam
