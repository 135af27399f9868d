#include "core/geometry/gate_distance.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace rgbdlab::geometry {

namespace {
constexpr double kMaxCells = 1 << 24;
}  // namespace

GateDistance::GateDistance(const PointCloud& points, double gate_m) : gate_m_(gate_m) {
  if (points.empty() || !(gate_m > 0.0)) return;
  Eigen::Vector3d lo = points[0];
  Eigen::Vector3d hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // cells of a sixth of the gate, coarser when the grid would exceed kMaxCells
  cell_m_ = gate_m / 6.0;
  const Eigen::Vector3d span = (hi - lo).array() + 2.0 * gate_m;
  while (((span / cell_m_).array().floor() + 1.0).prod() > kMaxCells) cell_m_ *= 2.0;
  origin_ = lo.array() - gate_m;
  inverse_ = 1.0 / cell_m_;
  for (int d = 0; d < 3; ++d) size_[d] = static_cast<int>(std::floor(span[d] * inverse_)) + 1;

  // the offsets (and their gaps, squared) of the cells within the gate of a cell
  const double reach = gate_m * inverse_ * (1.0 + 1e-9);
  const int r = static_cast<int>(std::ceil(reach)) + 1;
  std::vector<std::pair<std::ptrdiff_t, std::uint16_t>> stencil;
  const std::ptrdiff_t sy = size_[0], sz = std::ptrdiff_t{size_[0]} * size_[1];
  for (int c = -r; c <= r; ++c) {
    for (int b = -r; b <= r; ++b) {
      for (int a = -r; a <= r; ++a) {
        const int gap2 = Gap2(a, b, c);
        if (gap2 <= reach * reach) {
          stencil.emplace_back(a + b * sy + c * sz, static_cast<std::uint16_t>(gap2));
        }
      }
    }
  }
  gap2_.assign(static_cast<size_t>(size_[0]) * size_[1] * size_[2], kFar);
  std::vector<std::uint8_t> seeded(gap2_.size(), 0);
  for (const Eigen::Vector3d& p : points) {
    int c[3];
    if (!CellCoord(p, c)) continue;
    const size_t cell = Linear(c);
    if (seeded[cell] != 0) continue;
    seeded[cell] = 1;
    if (c[0] < r || c[1] < r || c[2] < r || c[0] + r >= size_[0] || c[1] + r >= size_[1] ||
        c[2] + r >= size_[2]) {
      MarkClipped(c, r, reach);  // near the grid's faces, where offsets would wrap
      continue;
    }
    for (const auto& [offset, gap2] : stencil) {
      std::uint16_t& g = gap2_[static_cast<size_t>(static_cast<std::ptrdiff_t>(cell) + offset)];
      g = std::min(g, gap2);
    }
  }
}

double GateDistance::LowerBoundSq(const Eigen::Vector3d& q) const {
  const double gate_d2 = gate_m_ * gate_m_;
  if (gap2_.empty()) return 0.0;
  int c[3];
  if (!CellCoord(q, c)) return gate_d2;
  const std::uint16_t gap2 = gap2_[Linear(c)];
  if (gap2 == kFar) return gate_d2;
  // the margin covers the rounding of the cell coordinates
  const double bound = std::max(cell_m_ * std::sqrt(static_cast<double>(gap2)) - 1e-9, 0.0);
  return std::min(bound * bound, gate_d2);
}

int GateDistance::Gap2(int a, int b, int c) {
  const auto gap = [](int k) {
    return std::max(std::abs(k) - 1, 0);
  };
  return gap(a) * gap(a) + gap(b) * gap(b) + gap(c) * gap(c);
}

bool GateDistance::CellCoord(const Eigen::Vector3d& q, int* c) const {
  for (int d = 0; d < 3; ++d) {
    const double x = (q[d] - origin_[d]) * inverse_;
    if (!(x >= 0.0 && x < size_[d])) return false;
    c[d] = static_cast<int>(x);
  }
  return true;
}

void GateDistance::MarkClipped(const int* c, int r, double reach) {
  for (int z = std::max(0, c[2] - r); z <= std::min(size_[2] - 1, c[2] + r); ++z) {
    for (int y = std::max(0, c[1] - r); y <= std::min(size_[1] - 1, c[1] + r); ++y) {
      for (int x = std::max(0, c[0] - r); x <= std::min(size_[0] - 1, c[0] + r); ++x) {
        const int gap2 = Gap2(x - c[0], y - c[1], z - c[2]);
        if (gap2 > reach * reach) continue;
        const int at[3] = {x, y, z};
        std::uint16_t& g = gap2_[Linear(at)];
        g = std::min(g, static_cast<std::uint16_t>(gap2));
      }
    }
  }
}

}  // namespace rgbdlab::geometry
