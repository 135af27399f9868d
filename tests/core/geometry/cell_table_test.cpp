#include "core/geometry/cell_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab::geometry {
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

TEST(CellTable, NearestMatchesBruteForceForShortAndLongSearches) {
  const PointCloud cloud = RandomPatch(10000, 1);
  const CellTable table(cloud, 0.04);
  const PointCloud queries = RandomPatch(300, 2);
  int found = 0, missed = 0;
  for (const Eigen::Vector3d& q : queries) {
    // radii below, at and well beyond a cell, the last one covering cells far from q's own
    for (const double radius : {0.005, 0.01, 0.04, 0.15}) {
      const auto [index, d2] = BruteForce(cloud, q, radius * radius);
      double got_d2 = -1.0;
      EXPECT_EQ(table.Nearest(q, radius * radius, &got_d2), index) << "radius " << radius;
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

TEST(CellTable, ABoundExactlyAtAPointsDistanceFindsIt) {
  const PointCloud cloud = RandomPatch(2000, 3);
  const CellTable table(cloud, 0.04);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d q = cloud[static_cast<size_t>(i)] + Eigen::Vector3d(0.013, -0.007, 0.002);
    const auto [index, d2] = BruteForce(cloud, q, 1.0);
    EXPECT_EQ(table.Nearest(q, d2, nullptr), index);
    EXPECT_NE(table.Nearest(q, std::nextafter(d2, 0.0), nullptr), index);
  }
}

TEST(CellTable, OfPointsAtTheSameDistanceTheFirstInCellOrderWins) {
  // cells of 1/16 m and offsets of 3/64 m, all exact in binary, so that the distances tie
  // exactly: q sits in cell (1, 1, 1), each point in a neighbouring cell
  const double cell = 1.0 / 16.0, step = 3.0 / 64.0;
  const Eigen::Vector3d q = Eigen::Vector3d::Constant(1.5 * cell);
  const PointCloud ties{q + Eigen::Vector3d(step, 0, 0),    // (2, 1, 1)
                        q + Eigen::Vector3d(0, 0, step),    // (1, 1, 2)
                        q + Eigen::Vector3d(-step, 0, 0),   // (0, 1, 1)
                        q + Eigen::Vector3d(0, -step, 0),   // (1, 0, 1)
                        q + Eigen::Vector3d(0, 0, -step)};  // (1, 1, 0)
  // cell order, x fastest, then y, z: (1, 1, 0), (1, 0, 1), (0, 1, 1), (2, 1, 1), (1, 1, 2)
  for (const int first : {4, 3, 2, 0, 1}) {
    PointCloud cloud = ties;
    for (const int earlier : {4, 3, 2, 0, 1}) {
      if (earlier == first) break;
      cloud[static_cast<size_t>(earlier)] = Eigen::Vector3d::Constant(0.5);  // out of the way
    }
    double d2 = 0.0;
    EXPECT_EQ(CellTable(cloud, cell).Nearest(q, 1.0, &d2), first);
    EXPECT_EQ(d2, step * step);
  }
  // within one cell, input order
  const PointCloud same_cell{q + Eigen::Vector3d(cell / 4, 0, 0),
                             q - Eigen::Vector3d(cell / 4, 0, 0)};
  EXPECT_EQ(CellTable(same_cell, cell).Nearest(q, 1.0, nullptr), 0);
}

TEST(CellTable, ACloudTooWideForTheTableGetsCoarserCellsAndTheSameAnswers) {
  // a patch at the origin and one 300 m away: (7500 cells)^2 of 4 cm in the box
  PointCloud cloud = RandomPatch(3000, 4);
  for (const Eigen::Vector3d& p : RandomPatch(3000, 5)) {
    cloud.push_back(p + Eigen::Vector3d(300.0, 300.0, 0.0));
  }
  const CellTable table(cloud, 0.04);
  EXPECT_GT(table.cell_size_m(), 0.04);
  EXPECT_EQ(table.size(), cloud.size());
  for (const Eigen::Vector3d& q : RandomPatch(200, 6)) {
    for (const Eigen::Vector3d& at : {q, Eigen::Vector3d(q + Eigen::Vector3d(300.0, 300.0, 0.0))}) {
      const auto [index, d2] = BruteForce(cloud, at, 0.01 * 0.01);
      double got_d2 = -1.0;
      EXPECT_EQ(table.Nearest(at, 0.01 * 0.01, &got_d2), index);
      if (index >= 0) {
        EXPECT_EQ(got_d2, d2);
      }
    }
  }
}

TEST(CellTable, HandlesNegativeCoordinatesEmptyAndOnePointCloudsAndBadInput) {
  const CellTable empty(PointCloud{}, 0.04);
  EXPECT_EQ(empty.Nearest({0, 0, 0}, 1.0, nullptr), -1);
  // one point: an unbounded search finds it from anywhere, a bounded one only nearby
  const CellTable one(PointCloud{{1.0, -2.0, 3.0}}, 0.04);
  const double inf = std::numeric_limits<double>::infinity();
  double d2 = 0.0;
  EXPECT_EQ(one.Nearest({-50.0, 70.0, 0.0}, inf, &d2), 0);
  EXPECT_EQ(d2,
            (Eigen::Vector3d(1.0, -2.0, 3.0) - Eigen::Vector3d(-50.0, 70.0, 0.0)).squaredNorm());
  EXPECT_EQ(one.Nearest({1.01, -2.0, 3.0}, 0.02 * 0.02, nullptr), 0);
  EXPECT_EQ(one.Nearest({1.03, -2.0, 3.0}, 0.02 * 0.02, nullptr), -1);
  EXPECT_EQ(one.Nearest({1.0, -2.0, 3.0}, std::nan(""), nullptr), -1);
  // points on both sides of the cell boundaries at 0
  const CellTable two(PointCloud{{-0.001, -0.001, -0.001}, {0.001, 0.001, 0.001}}, 0.04);
  EXPECT_EQ(two.Nearest({-0.0004, -0.0004, -0.0004}, 1e-4, nullptr), 0);
  EXPECT_EQ(two.Nearest({0.0004, 0.0004, 0.0004}, 1e-4, nullptr), 1);
  EXPECT_EQ(two.Nearest({0.5, 0.5, 0.5}, 1e-4, nullptr), -1);
  EXPECT_THROW(CellTable(PointCloud{{0, 0, 0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(CellTable(PointCloud{{0, 0, 0}}, 1e-320), std::invalid_argument);
  EXPECT_THROW(CellTable(PointCloud{{1e9, 0, 0}}, 0.04), std::invalid_argument);
  EXPECT_THROW(CellTable(PointCloud{{0, std::nan(""), 0}}, 0.04), std::invalid_argument);
  EXPECT_EQ(two.Nearest({std::nan(""), 0, 0}, 1.0, nullptr), -1);
}

}  // namespace
}  // namespace rgbdlab::geometry
