#pragma once

/// Custom assertions that return ::testing::AssertionResult (manif `isManifNear`, Drake
/// `CompareMatrices`), so a failure says what differed and by how much.

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/types.hpp"

namespace rgbdlab::testing {

/// Poses agree within `rot_tol_rad` (angle of a^-1 b) and `trans_tol_m`.
inline ::testing::AssertionResult PoseNear(const Pose& a,
                                           const Pose& b,
                                           double rot_tol_rad,
                                           double trans_tol_m) {
  const Pose delta = a.inverse() * b;
  const double angle = Eigen::AngleAxisd(delta.linear()).angle();
  const double dist = (a.translation() - b.translation()).norm();
  if (angle <= rot_tol_rad && dist <= trans_tol_m) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ by " << angle << " rad (tol " << rot_tol_rad
                                       << ") and " << dist << " m (tol " << trans_tol_m << ")";
}

/// Two vectors hold the same bytes; on failure names the first differing element.
template <typename T>
::testing::AssertionResult SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.size() << " vs " << b.size();
  }
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(T)) != 0) {
      return ::testing::AssertionFailure()
             << "element " << i << " differs: " << +a[i] << " vs " << +b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

/// Depth images of the same size and bytes.
inline ::testing::AssertionResult SameDepth(const DepthImage& a, const DepthImage& b) {
  if (a.width != b.width || a.height != b.height) {
    return ::testing::AssertionFailure() << "sizes differ: " << a.width << "x" << a.height << " vs "
                                         << b.width << "x" << b.height;
  }
  return SameBytes(a.depth_m, b.depth_m);
}

}  // namespace rgbdlab::testing
