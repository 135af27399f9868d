#include "core/geometry/gate_distance.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab::geometry {
namespace {

constexpr double kGate = 0.3;  // SAC-IA's max_correspondence_m in 3DLM Table B.3

// two walls of a corridor and its floor, 6 cm apart as SAC-IA's feature clouds are
PointCloud CorridorFeatures() {
  PointCloud cloud;
  for (double x = 0.0; x < 4.0; x += 0.06) {
    for (double s = 0.0; s < 2.2; s += 0.06) {
      cloud.emplace_back(x, -1.1, s);       // left wall
      cloud.emplace_back(x, 1.1, s);        // right wall
      cloud.emplace_back(x, s - 1.1, 0.0);  // floor
    }
  }
  return cloud;
}

double NearestSq(const PointCloud& cloud, const Eigen::Vector3d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : cloud) best = std::min(best, (p - q).squaredNorm());
  return best;
}

TEST(GateDistance, IsALowerBoundAndCapsOnlyBeyondTheGate) {
  const PointCloud cloud = CorridorFeatures();
  const GateDistance bound(cloud, kGate);
  Rng rng(7);
  int capped = 0;
  for (int i = 0; i < 20000; ++i) {
    // around and beyond the cloud's box, where a wrong hypothesis puts points
    const Eigen::Vector3d q(
        6.0 * rng.Uniform() - 1.0, 3.6 * rng.Uniform() - 1.8, 3.4 * rng.Uniform() - 0.6);
    const double d2 = NearestSq(cloud, q);
    const double lb2 = bound.LowerBoundSq(q);
    ASSERT_LE(lb2, std::min(d2, kGate * kGate)) << "at " << q.transpose();
    if (lb2 == kGate * kGate) {
      ASSERT_GT(d2, kGate * kGate) << "capped within the gate at " << q.transpose();
      ++capped;
    }
  }
  EXPECT_GT(capped, 5000);  // most of that volume lies beyond the gate
}

TEST(GateDistance, IsWithinTwoCellDiagonalsOfTheTruth) {
  const PointCloud cloud = CorridorFeatures();
  const GateDistance bound(cloud, kGate);
  const double slack = 2.0 * std::sqrt(3.0) * kGate / 6.0;  // cells of a sixth of the gate
  Rng rng(11);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d q(4.0 * rng.Uniform(), 2.2 * rng.Uniform() - 1.1, 2.2 * rng.Uniform());
    const double d = std::sqrt(NearestSq(cloud, q));
    const double lb2 = bound.LowerBoundSq(q);
    if (d >= kGate + slack) {
      EXPECT_EQ(lb2, kGate * kGate) << "at " << q.transpose();
    } else if (d > slack) {
      EXPECT_GE(std::sqrt(lb2), d - slack - 1e-9) << "at " << q.transpose();
    }
  }
}

TEST(GateDistance, AnEmptyCloudBoundsNothing) {
  const GateDistance bound({}, kGate);
  EXPECT_EQ(bound.LowerBoundSq(Eigen::Vector3d(1.0, 2.0, 3.0)), 0.0);
}

}  // namespace
}  // namespace rgbdlab::geometry
