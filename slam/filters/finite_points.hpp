#pragma once

#include <algorithm>

#include "core/types.hpp"

namespace rgbdlab::slam {

/// The finite points of `cloud`: `cloud` itself when all are finite (no copy), else a copy of
/// them, in order, kept in `*storage`.
inline const PointCloud& FinitePoints(const PointCloud& cloud, PointCloud* storage) {
  const bool all_finite = std::all_of(
      cloud.begin(), cloud.end(), [](const Eigen::Vector3d& p) { return p.allFinite(); });
  if (all_finite) return cloud;
  storage->clear();
  for (const Eigen::Vector3d& p : cloud) {
    if (p.allFinite()) storage->push_back(p);
  }
  return *storage;
}

}  // namespace rgbdlab::slam
