#include "sim/robot/kinematics.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab::sim {
namespace {

constexpr double kTol = 1e-12;

TEST(OmniKinematics, InverseThenForwardReturnsTheCommandedTwist) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d twist(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-3, 3));
    const Eigen::Vector3d wheels = OmniInverse(twist, 0.05, 0.2);
    const Eigen::Vector3d back = OmniForward(wheels, 0.05, 0.2);
    EXPECT_NEAR((back - twist).norm(), 0.0, kTol);
  }
}

TEST(OmniKinematics, WheelAtZeroDegreesDrivesAlongBodyY) {
  // the wheel on +x rolls along +y; pure rotation turns all wheels alike
  const Eigen::Vector3d sideways = OmniInverse({0.0, 0.1, 0.0}, 0.05, 0.2);
  EXPECT_NEAR(sideways[0], 0.1 / 0.05, kTol);
  const Eigen::Vector3d spin = OmniInverse({0.0, 0.0, 1.0}, 0.05, 0.2);
  EXPECT_NEAR(spin[0], 0.2 / 0.05, kTol);
  EXPECT_NEAR(spin[1], 0.2 / 0.05, kTol);
  EXPECT_NEAR(spin[2], 0.2 / 0.05, kTol);
  // forward motion: the front wheel does not turn, the others turn in opposite senses
  const Eigen::Vector3d forward = OmniInverse({0.3, 0.0, 0.0}, 0.05, 0.2);
  EXPECT_NEAR(forward[0], 0.0, kTol);
  EXPECT_NEAR(forward[1], -forward[2], kTol);
}

TEST(DiffDriveKinematics, InverseThenForwardReturnsTheCommandedTwist) {
  const Eigen::Vector2d wheels = DiffDriveInverse(0.2, 0.5, 0.0975, 0.33);
  EXPECT_NEAR(wheels[0], (0.2 - 0.5 * 0.165) / 0.0975, kTol);  // left is slower turning left
  const Eigen::Vector2d back = DiffDriveForward(wheels, 0.0975, 0.33);
  EXPECT_NEAR(back[0], 0.2, kTol);
  EXPECT_NEAR(back[1], 0.5, kTol);
}

TEST(PlanarPose, IntegrateFollowsACircleExactly) {
  // v = 1 m/s, omega = pi/2 rad/s for 1 s: a quarter circle of radius 2/pi
  const Pose2 end = Integrate({0, 0, 0}, 1.0, 0.0, std::numbers::pi / 2, 1.0);
  const double r = 2.0 / std::numbers::pi;
  EXPECT_NEAR(end.x_m, r, 1e-12);
  EXPECT_NEAR(end.y_m, r, 1e-12);
  EXPECT_NEAR(end.yaw_rad, std::numbers::pi / 2, 1e-12);
  // many small steps give the same
  Pose2 p;
  for (int i = 0; i < 1000; ++i) p = Integrate(p, 1.0, 0.0, std::numbers::pi / 2, 1e-3);
  EXPECT_NEAR(p.x_m, r, 1e-9);
  EXPECT_NEAR(p.y_m, r, 1e-9);
}

TEST(PlanarPose, RoundTripsThrough3d) {
  const Pose2 p{1.5, -2.0, 3.0};
  const Pose2 q = ToPose2(ToPose(p));
  EXPECT_NEAR(q.x_m, p.x_m, kTol);
  EXPECT_NEAR(q.y_m, p.y_m, kTol);
  EXPECT_NEAR(q.yaw_rad, p.yaw_rad, kTol);
  EXPECT_NEAR(WrapAngle(3.0 * std::numbers::pi), std::numbers::pi, kTol);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, kTol);
}

}  // namespace
}  // namespace rgbdlab::sim
