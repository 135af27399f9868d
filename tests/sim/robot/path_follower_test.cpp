#include "sim/robot/path_follower.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/sim/robot/corridor_mesh.hpp"

namespace rgbdlab::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

MotionLimits Limits(double v, double w_dps) {
  return {v, w_dps * kDeg, 0.3, 100.0 * kDeg};
}

TEST(ReferencePath, StraightLegIsATrapezoidAtTheCruiseSpeed) {
  const ReferencePath ref({Waypoint{.x_m = 0.0}, Waypoint{.x_m = 10.0}}, Limits(0.2, 20));
  // 10 m at 0.2 m/s with 0.3 m/s^2 ramps: 10 / 0.2 + 0.2 / 0.3 s
  EXPECT_NEAR(ref.duration_s(), 50.0 + 0.2 / 0.3, 1e-3);
  EXPECT_NEAR(ref.length_m(), 10.0, 1e-12);
  EXPECT_NEAR(ref.At(25.0).v_mps, 0.2, 1e-12);
  EXPECT_NEAR(ref.At(25.0).pose.x_m, 0.2 * 25.0 - 0.5 * 0.2 * 0.2 / 0.3, 1e-5);  // 2 mm grid
  EXPECT_NEAR(ref.At(0.5).v_mps, 0.15, 1e-3);
  EXPECT_EQ(ref.At(1e6).pose.x_m, 10.0);
}

TEST(ReferencePath, TurnsOnTheSpotAtTheConfiguredRate) {
  const ReferencePath ref({Waypoint{.use_yaw = true}, Waypoint{.use_yaw = true, .yaw_deg = 90}},
                          Limits(0.2, 20));
  EXPECT_NEAR(ref.duration_s(), 90.0 / 20.0 + 20.0 / 100.0, 1e-9);
  EXPECT_NEAR(ref.At(2.0).omega_rps, 20.0 * kDeg, 1e-12);
  EXPECT_NEAR(ref.At(2.0).pose.x_m, 0.0, 1e-12);
  EXPECT_NEAR(ref.goal().yaw_rad, 90.0 * kDeg, 1e-12);
}

TEST(ReferencePath, ArcFilletIsTangentAndRespectsTheTurnRate) {
  // a left corner with a 0.6 m fillet; 0.2 m/s on it needs 0.33 rad/s < 20 deg/s
  const ReferencePath ref({Waypoint{.x_m = 0.0},
                           Waypoint{.x_m = 5.0, .turn = "arc", .arc_radius_m = 0.6},
                           Waypoint{.x_m = 5.0, .y_m = 5.0}},
                          Limits(0.2, 20));
  EXPECT_NEAR(ref.length_m(), 2 * (5.0 - 0.6) + 0.6 * std::numbers::pi / 2, 1e-9);
  double max_w = 0.0, min_corner_dist = 1e9;
  for (double t = 0.0; t < ref.duration_s(); t += 0.01) {
    const ReferenceSample s = ref.At(t);
    max_w = std::max(max_w, std::abs(s.omega_rps));
    EXPECT_LE(s.v_mps, 0.2 + 1e-12);
    // the fillet stays inside the corner by at most r (1 / cos 45 - 1)
    min_corner_dist = std::min(min_corner_dist, std::hypot(s.pose.x_m - 5.0, s.pose.y_m));
    EXPECT_LE(s.pose.x_m, 5.0 + 1e-9);
    EXPECT_GE(s.pose.y_m, -1e-9);
  }
  EXPECT_LE(max_w, 20.0 * kDeg + 1e-9);
  EXPECT_NEAR(min_corner_dist, 0.6 * (std::sqrt(2.0) - 1.0), 1e-3);
  EXPECT_NEAR(ref.goal().yaw_rad, 90.0 * kDeg, 1e-12);
}

TEST(ReferencePath, CorridorPathIsAbout30m) {
  const ReferencePath ref(testing::Corridor3dlmPath(), Limits(0.1, 20));
  EXPECT_NEAR(ref.length_m(), 31.4, 0.1);
  EXPECT_NEAR(ref.goal().x_m, 6.5, 1e-9);
  EXPECT_NEAR(std::abs(ref.goal().yaw_rad), std::numbers::pi, 1e-9);
}

TEST(ReferencePath, RejectsAFilletThatDoesNotFit) {
  EXPECT_THROW(ReferencePath({Waypoint{.x_m = 0.0},
                              Waypoint{.x_m = 0.5, .turn = "arc", .arc_radius_m = 2.0},
                              Waypoint{.x_m = 0.5, .y_m = 5.0}},
                             Limits(0.2, 20)),
               std::invalid_argument);
}

TEST(LimitCommand, ClampsSpeedAndAcceleration) {
  const MotionLimits limits = Limits(0.2, 20);
  const Twist cmd = LimitCommand({1.0, 0.0, 1.0}, Twist::Zero(), limits, 0.1);
  EXPECT_NEAR(cmd[0], 0.03, 1e-12);  // 0.3 m/s^2 * 0.1 s
  EXPECT_NEAR(cmd[2], 100.0 * kDeg * 0.1, 1e-12);
  Twist c = Twist::Zero();
  for (int i = 0; i < 100; ++i) c = LimitCommand({1.0, 0.0, -1.0}, c, limits, 0.1);
  EXPECT_NEAR(c[0], 0.2, 1e-12);
  EXPECT_NEAR(c[2], -20.0 * kDeg, 1e-12);
}

TEST(TrackUnicycle, CorrectsCrossTrackAndHeadingErrors) {
  const FollowerConfig gains;
  const ReferenceSample ref{{1.0, 0.0, 0.0}, 0.2, 0.0};
  // robot to the right of the path: turn left
  EXPECT_GT(TrackUnicycle(ref, {1.0, -0.1, 0.0}, gains)[2], 0.0);
  // robot behind: speed up
  EXPECT_GT(TrackUnicycle(ref, {0.9, 0.0, 0.0}, gains)[0], 0.2);
  // heading error while turning on the spot is fed back too
  const ReferenceSample spot{{0.0, 0.0, 0.5}, 0.0, 0.0};
  EXPECT_GT(TrackUnicycle(spot, {0.0, 0.0, 0.0}, gains)[2], 0.0);
}

}  // namespace
}  // namespace rgbdlab::sim
