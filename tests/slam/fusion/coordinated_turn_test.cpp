#include "slam/fusion/coordinated_turn.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab::slam {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kStepH = 1e-6;        // central-difference step
constexpr double kJacobianTol = 1e-7;  // absolute, on entries of order 1

EkfState RandomState(Rng* rng, double omega) {
  EkfState x;
  x << rng->Uniform(-5, 5), rng->Uniform(-5, 5), rng->Uniform(-1, 1), rng->Uniform(-kPi, kPi),
      rng->Uniform(-1.5, 1.5), rng->Uniform(-kPi, kPi), rng->Uniform(-1.5, 1.5), omega;
  return x;
}

// dF/dx by central differences, the yaw difference wrapped
EkfMatrix NumericalJacobian(const EkfState& x, double T_s) {
  EkfMatrix J;
  for (int j = 0; j < kEkfStateDim; ++j) {
    EkfState plus = x, minus = x;
    plus[j] += kStepH;
    minus[j] -= kStepH;
    EkfState diff = CoordinatedTurnStep(plus, T_s) - CoordinatedTurnStep(minus, T_s);
    diff[kEkfYaw] = WrapAngle(diff[kEkfYaw]);
    J.col(j) = diff / (2.0 * kStepH);
  }
  return J;
}

TEST(CoordinatedTurn, JacobianMatchesNumericalDifferentiationAtRandomStates) {
  Rng rng(2010);
  for (int i = 0; i < 300; ++i) {
    const double omega = rng.Uniform(-2.0, 2.0);
    const EkfState x = RandomState(&rng, omega);
    const double T_s = rng.Uniform(0.001, 1.0);
    const EkfMatrix analytic = CoordinatedTurnJacobian(x, T_s);
    const EkfMatrix numeric = NumericalJacobian(x, T_s);
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), kJacobianTol)
        << "state " << x.transpose() << " T " << T_s << "\nanalytic\n"
        << analytic << "\nnumeric\n"
        << numeric;
  }
}

TEST(CoordinatedTurn, JacobianMatchesNumericalDifferentiationNearZeroTurnRate) {
  // exactly 0, 1e-9, and either side of the series' switch at |omega T / 2| = 1e-2
  Rng rng(7);
  const std::vector<double> omegas = {0.0, 1e-9, -1e-9, 1e-6, 0.0199, 0.0201, -0.0201};
  for (const double omega : omegas) {
    for (int i = 0; i < 20; ++i) {
      const EkfState x = RandomState(&rng, omega);
      const double T_s = 1.0;
      const EkfMatrix analytic = CoordinatedTurnJacobian(x, T_s);
      ASSERT_TRUE(analytic.allFinite()) << "omega " << omega;
      EXPECT_LT((analytic - NumericalJacobian(x, T_s)).cwiseAbs().maxCoeff(), kJacobianTol)
          << "omega " << omega;
    }
  }
}

TEST(CoordinatedTurn, JacobianAtZeroTurnRateIsTheStraightLineLimit) {
  // d X+ / d omega at omega = 0: -v T^2 / 2 sin(yaw); d Y+ / d omega: v T^2 / 2 cos(yaw)
  EkfState x = EkfState::Zero();
  x[kEkfYaw] = 0.3;
  x[kEkfV] = 0.8;
  const double T_s = 0.5;
  const EkfMatrix F = CoordinatedTurnJacobian(x, T_s);
  EXPECT_NEAR(F(kEkfX, kEkfOmega), -0.8 * T_s * T_s / 2 * std::sin(0.3), 1e-15);
  EXPECT_NEAR(F(kEkfY, kEkfOmega), 0.8 * T_s * T_s / 2 * std::cos(0.3), 1e-15);
  EXPECT_DOUBLE_EQ(F(kEkfX, kEkfV), T_s * std::cos(0.3));
  EXPECT_DOUBLE_EQ(F(kEkfYaw, kEkfOmega), T_s);
}

TEST(CoordinatedTurn, SincSeriesJoinsTheClosedForm) {
  for (const double a : {0.00999999, -0.00999999}) {
    const double b = a * (1.0 + 2e-6);  // just past the switch
    EXPECT_NEAR(Sinc(a), std::sin(a) / a, 1e-16);
    EXPECT_NEAR(SincDerivative(a), (b * std::cos(b) - std::sin(b)) / (b * b), 1e-8);
  }
  EXPECT_EQ(Sinc(0.0), 1.0);
  EXPECT_EQ(SincDerivative(0.0), 0.0);
}

TEST(CoordinatedTurn, StraightLineAtZeroTurnRate) {
  EkfState x = EkfState::Zero();
  x[kEkfYaw] = kPi / 6;
  x[kEkfV] = 0.5;
  const EkfState next = CoordinatedTurnStep(x, 2.0);
  EXPECT_NEAR(next[kEkfX], std::cos(kPi / 6), 1e-15);
  EXPECT_NEAR(next[kEkfY], std::sin(kPi / 6), 1e-15);
  EXPECT_EQ(next[kEkfYaw], x[kEkfYaw]);
}

TEST(CoordinatedTurn, NonUniformStepsStayOnTheCircleAndCloseIt) {
  // v = 0.4 m/s, omega = 0.5 rad/s: a circle of radius 0.8 m around (0, 0.8), one lap in 4 pi s
  EkfState x = EkfState::Zero();
  x[kEkfV] = 0.4;
  x[kEkfOmega] = 0.5;
  const double lap_s = 2.0 * kPi / 0.5;
  Rng rng(3);
  double t = 0.0;
  while (t < lap_s) {
    const double T_s = std::min(rng.Uniform(0.01, 0.2), lap_s - t);
    x = CoordinatedTurnStep(x, T_s);
    t += T_s;
    EXPECT_NEAR(std::hypot(x[kEkfX], x[kEkfY] - 0.8), 0.8, 1e-12);
    EXPECT_NEAR(WrapAngle(x[kEkfYaw] - 0.5 * t), 0.0, 1e-12);
  }
  EXPECT_NEAR(x[kEkfX], 0.0, 1e-12);
  EXPECT_NEAR(x[kEkfY], 0.0, 1e-12);
}

TEST(WrapAngle, MapsToMinusPiToPi) {
  EXPECT_NEAR(WrapAngle(3.0 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-3.0 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(kPi), -kPi, 1e-15);
  EXPECT_EQ(WrapAngle(0.25), 0.25);
}

}  // namespace
}  // namespace rgbdlab::slam
