#include "core/geometry/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab::geometry {
namespace {

PointCloud RandomCloud(int n, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud cloud;
  for (int i = 0; i < n; ++i) cloud.emplace_back(rng.Uniform(), rng.Uniform(), 0.2 * rng.Uniform());
  return cloud;
}

std::vector<std::pair<double, int>> BruteForce(const PointCloud& cloud, const Eigen::Vector3d& q) {
  std::vector<std::pair<double, int>> all;
  for (size_t i = 0; i < cloud.size(); ++i)
    all.emplace_back((cloud[i] - q).squaredNorm(), static_cast<int>(i));
  std::sort(all.begin(), all.end());
  return all;
}

TEST(KdTree, NearestKnnAndRadiusMatchBruteForce) {
  const PointCloud cloud = RandomCloud(3000, 1);
  const KdTree tree(cloud, 7);
  const PointCloud queries = RandomCloud(200, 2);
  std::vector<int> idx;
  std::vector<double> d2;
  for (const auto& q : queries) {
    const auto truth = BruteForce(cloud, q);
    double best = 0;
    EXPECT_EQ(tree.Nearest(q, 1.0, &best), truth[0].second);
    EXPECT_EQ(best, truth[0].first);
    EXPECT_EQ(tree.Nearest(q, truth[0].first * 0.999, nullptr), -1);
    tree.Knn(q, 15, &idx, &d2);
    ASSERT_EQ(idx.size(), 15u);
    for (int k = 0; k < 15; ++k) {
      EXPECT_EQ(idx[k], truth[k].second);
      EXPECT_EQ(d2[k], truth[k].first);
    }
    tree.Radius(q, 0.05, &idx, &d2);
    size_t expected = 0;
    while (expected < truth.size() && truth[expected].first <= 0.05 * 0.05) ++expected;
    ASSERT_EQ(idx.size(), expected);
    for (size_t k = 0; k < expected; ++k) EXPECT_EQ(idx[k], truth[k].second);
  }
}

// queries far outside the cloud, as PCL's fitness asks for every source point: the nodes'
// bounding boxes prune the search, and the answer must stay the exact nearest, a point at exactly
// the bound accepted
TEST(KdTree, NearestFarOutsideTheCloudMatchesBruteForce) {
  // two walls of a corridor, 2 m apart, and queries in front of them, beyond their ends and
  // above them
  Rng rng(5);
  PointCloud walls;
  for (int i = 0; i < 4000; ++i) {
    walls.emplace_back(6.0 * rng.Uniform(), i % 2 == 0 ? -1.0 : 1.0, 2.5 * rng.Uniform());
  }
  const KdTree tree(walls, 10);
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d q(
        -4.0 + 14.0 * rng.Uniform(), -0.9 + 1.8 * rng.Uniform(), -2.0 + 7.0 * rng.Uniform());
    const auto truth = BruteForce(walls, q);
    double d2 = 0.0;
    ASSERT_EQ(tree.Nearest(q, std::numeric_limits<double>::max(), &d2), truth[0].second);
    EXPECT_EQ(d2, truth[0].first);
    EXPECT_EQ(tree.Nearest(q, truth[0].first, &d2), truth[0].second);
    EXPECT_EQ(tree.Nearest(q, std::nextafter(truth[0].first, 0.0), nullptr), -1);
  }
}

TEST(KdTree, HandlesEmptyAndTinyClouds) {
  const KdTree empty(PointCloud{});
  EXPECT_EQ(empty.Nearest({0, 0, 0}, 1.0, nullptr), -1);
  const KdTree two(PointCloud{{0, 0, 0}, {1, 0, 0}});
  std::vector<int> idx;
  std::vector<double> d2;
  two.Knn({0.9, 0, 0}, 5, &idx, &d2);
  ASSERT_EQ(idx.size(), 2u);
  EXPECT_EQ(idx[0], 1);
}

TEST(CheckKdTreeSize, RefusesMoreThanTheLimitNamingTheSourceAndTheNumbers) {
  EXPECT_NO_THROW(CheckKdTreeSize(kMaxKdTreePoints, "RES/map.ply"));
  try {
    CheckKdTreeSize(kMaxKdTreePoints + 1, "RES/map.ply");
    ADD_FAILURE() << "no error past the limit";
  } catch (const std::length_error& e) {
    EXPECT_STREQ(e.what(),
                 "RES/map.ply: 50000001 points, more than the limit of 5e+07 of a k-d tree over "
                 "them (docs/bad_input.md)");
  }
}

}  // namespace
}  // namespace rgbdlab::geometry
