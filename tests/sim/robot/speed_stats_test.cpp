#include "sim/robot/speed_stats.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace rgbdlab::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(SpeedStats, MatchesHandComputedValues) {
  // linear 0.05, 0.1, 0.1, 0.15 m/s with v_max 0.2; angular 0, 5, 15, -20 deg/s
  const std::vector<Eigen::Vector2d> speeds = {
      {0.05, 0.0}, {0.1, 5 * kDeg}, {0.1, 15 * kDeg}, {0.15, -20 * kDeg}};
  const SpeedStats s = ComputeSpeedStats(speeds, 0.2);
  EXPECT_EQ(s.samples, 4);
  EXPECT_NEAR(s.linear_mean_mps, 0.1, 1e-12);
  EXPECT_NEAR(s.linear_std_mps, std::sqrt(0.0025 / 2.0), 1e-12);
  EXPECT_NEAR(s.linear_above_half_max_pct, 25.0, 1e-12);  // only 0.15 > 0.1
  EXPECT_NEAR(s.angular_mean_dps, 10.0, 1e-9);
  EXPECT_NEAR(s.angular_std_dps, std::sqrt((100.0 + 25.0 + 25.0 + 100.0) / 4.0), 1e-9);
  EXPECT_NEAR(s.angular_above_10dps_pct, 50.0, 1e-12);
}

TEST(SpeedStats, NoSamplesGiveNaN) {
  const SpeedStats s = ComputeSpeedStats({}, 0.2);
  EXPECT_EQ(s.samples, 0);
  EXPECT_TRUE(std::isnan(s.linear_mean_mps));
  EXPECT_TRUE(std::isnan(s.angular_above_10dps_pct));
}

TEST(SpeedStats, NoMaximumGivesNaNPercentage) {
  const SpeedStats s = ComputeSpeedStats({{0.1, 0.0}}, std::nan(""));
  EXPECT_TRUE(std::isnan(s.linear_above_half_max_pct));
  EXPECT_NEAR(s.linear_mean_mps, 0.1, 1e-12);
}

}  // namespace
}  // namespace rgbdlab::sim
