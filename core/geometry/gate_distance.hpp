#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::geometry {

/// Lower bounds on the distance from a point to the nearest of a cloud, out to a gate: a dense
/// grid of cells over the cloud's bounding box grown by the gate, each cell holding the smallest
/// gap (in whole cells along each axis) between its box and the box of a cell with a point.
/// A query costs one lookup. SAC-IA's error uses it to rule out wrong hypotheses, and to skip
/// the searches of points far from every target, without changing a result. Immutable after
/// construction; deterministic.
class GateDistance {
 public:
  /// Builds the grid, with cells of a sixth of the gate (coarser where the grid would pass
  /// 2^24 cells). @pre every point is finite.
  GateDistance(const PointCloud& points, double gate_m);

  /// A lower bound on the squared distance from q to the nearest point, capped at gate^2 [m^2].
  /// The cap means no point lies within the gate (or nearer than the cap). With no points, or
  /// a gate that is not > 0, 0 (no bound).
  double LowerBoundSq(const Eigen::Vector3d& q) const;

 private:
  static constexpr std::uint16_t kFar = 0xFFFF;  // beyond the gate

  static int Gap2(int a, int b, int c);
  bool CellCoord(const Eigen::Vector3d& q, int* c) const;
  size_t Linear(const int* c) const {
    return (static_cast<size_t>(c[2]) * size_[1] + c[1]) * size_[0] + c[0];
  }
  void MarkClipped(const int* c, int r, double reach);

  double gate_m_;
  double cell_m_ = 1.0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double inverse_ = 1.0;
  int size_[3] = {0, 0, 0};
  std::vector<std::uint16_t> gap2_;  // squared gaps [cells^2], x fastest, then y, z
};

}  // namespace rgbdlab::geometry
