#include "slam/search/cell_hash.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab::slam {
namespace {

// a 2 m x 2 m patch a little rough in z, about a cloud's density on a 2 cm voxel grid
PointCloud RandomPatch(int n, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud cloud;
  for (int i = 0; i < n; ++i) {
    cloud.emplace_back(2.0 * rng.Uniform() - 1.0, 2.0 * rng.Uniform() - 1.0, 0.05 * rng.Uniform());
  }
  return cloud;
}

// the nearest point within max_d2 by brute force: index and squared distance, -1 when none
std::pair<int, double> BruteForce(const PointCloud& cloud,
                                  const Eigen::Vector3d& q,
                                  double max_d2) {
  int best = -1;
  double best_d2 = 0.0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const double d2 = (cloud[i] - q).squaredNorm();
    if (d2 <= max_d2 && (best < 0 || d2 < best_d2)) {
      best = static_cast<int>(i);
      best_d2 = d2;
    }
  }
  return {best, best_d2};
}

TEST(CellHash, NearestMatchesBruteForceForShortAndLongSearches) {
  const PointCloud cloud = RandomPatch(10000, 1);
  const CellHash hash(cloud, 0.04);
  const PointCloud queries = RandomPatch(300, 2);
  int found = 0, missed = 0;
  for (const Eigen::Vector3d& q : queries) {
    // radii below, at and well beyond a cell, the last one covering cells far from q's own
    for (const double radius : {0.005, 0.01, 0.04, 0.15}) {
      const auto [index, d2] = BruteForce(cloud, q, radius * radius);
      double got_d2 = -1.0;
      EXPECT_EQ(hash.Nearest(q, radius * radius, &got_d2), index) << "radius " << radius;
      if (index >= 0) {
        EXPECT_EQ(got_d2, d2);
        ++found;
      } else {
        ++missed;
      }
    }
  }
  // both outcomes were exercised
  EXPECT_GT(found, 300);
  EXPECT_GT(missed, 100);
}

TEST(CellHash, ABoundExactlyAtAPointsDistanceFindsIt) {
  const PointCloud cloud = RandomPatch(2000, 3);
  const CellHash hash(cloud, 0.04);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d q = cloud[static_cast<size_t>(i)] + Eigen::Vector3d(0.013, -0.007, 0.002);
    const auto [index, d2] = BruteForce(cloud, q, 1.0);
    EXPECT_EQ(hash.Nearest(q, d2, nullptr), index);
    EXPECT_NE(hash.Nearest(q, std::nextafter(d2, 0.0), nullptr), index);
  }
}

TEST(CellHash, NegativeCoordinatesEmptyCloudsAndBadInput) {
  const CellHash empty(PointCloud{}, 0.04);
  EXPECT_EQ(empty.Nearest({0, 0, 0}, 1.0, nullptr), -1);
  // points on both sides of the cell boundaries at 0
  const CellHash two(PointCloud{{-0.001, -0.001, -0.001}, {0.001, 0.001, 0.001}}, 0.04);
  EXPECT_EQ(two.Nearest({-0.0004, -0.0004, -0.0004}, 1e-4, nullptr), 0);
  EXPECT_EQ(two.Nearest({0.0004, 0.0004, 0.0004}, 1e-4, nullptr), 1);
  EXPECT_EQ(two.Nearest({0.5, 0.5, 0.5}, 1e-4, nullptr), -1);
  EXPECT_THROW(CellHash(PointCloud{{0, 0, 0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(CellHash(PointCloud{{1e9, 0, 0}}, 0.04), std::invalid_argument);
  EXPECT_THROW(CellHash(PointCloud{{0, std::nan(""), 0}}, 0.04), std::invalid_argument);
  EXPECT_EQ(two.Nearest({std::nan(""), 0, 0}, 1.0, nullptr), -1);
}

}  // namespace
}  // namespace rgbdlab::slam
