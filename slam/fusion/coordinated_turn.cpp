#include "slam/fusion/coordinated_turn.hpp"

#include <cmath>
#include <numbers>

namespace rgbdlab::slam {

namespace {

// below this |a| the Taylor series replace the closed forms, whose numerators cancel
// (a cos a - sin a ~ -a^3 / 3); the truncation error there is below 1e-18
constexpr double kSeriesBelow = 1e-2;

}  // namespace

double Sinc(double a) {
  if (std::abs(a) < kSeriesBelow) {
    const double a2 = a * a;
    return 1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0));
  }
  return std::sin(a) / a;
}

double SincDerivative(double a) {
  if (std::abs(a) < kSeriesBelow) {
    const double a2 = a * a;
    return -a / 3.0 * (1.0 - a2 / 10.0 * (1.0 - a2 / 28.0 * (1.0 - a2 / 54.0)));
  }
  return (a * std::cos(a) - std::sin(a)) / (a * a);
}

double WrapAngle(double angle_rad) {
  // angles in range come back unchanged, to the bit
  if (angle_rad >= -std::numbers::pi && angle_rad < std::numbers::pi) return angle_rad;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle_rad + std::numbers::pi, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped - std::numbers::pi;
}

EkfState CoordinatedTurnStep(const EkfState& x, double T_s) {
  const double v = x[kEkfV];
  const double omega = x[kEkfOmega];
  const double half_turn = 0.5 * omega * T_s;
  // the chord of the arc: length v T sinc(omega T / 2), direction the mean heading
  const double chord = v * T_s * Sinc(half_turn);
  const double heading = x[kEkfYaw] + half_turn;

  EkfState next = x;
  next[kEkfX] += chord * std::cos(heading);
  next[kEkfY] += chord * std::sin(heading);
  next[kEkfYaw] = WrapAngle(x[kEkfYaw] + omega * T_s);
  return next;
}

EkfMatrix CoordinatedTurnJacobian(const EkfState& x, double T_s) {
  const double v = x[kEkfV];
  const double omega = x[kEkfOmega];
  const double half_turn = 0.5 * omega * T_s;
  const double heading = x[kEkfYaw] + half_turn;
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  // D = T sinc(omega T / 2) is the chord per unit speed; dD/domega = T^2 / 2 sinc'(omega T / 2)
  const double D = T_s * Sinc(half_turn);
  const double dD_domega = 0.5 * T_s * T_s * SincDerivative(half_turn);

  EkfMatrix F = EkfMatrix::Identity();
  F(kEkfX, kEkfYaw) = -v * D * s;
  F(kEkfX, kEkfV) = D * c;
  F(kEkfX, kEkfOmega) = v * (dD_domega * c - D * s * 0.5 * T_s);
  F(kEkfY, kEkfYaw) = v * D * c;
  F(kEkfY, kEkfV) = D * s;
  F(kEkfY, kEkfOmega) = v * (dD_domega * s + D * c * 0.5 * T_s);
  F(kEkfYaw, kEkfOmega) = T_s;
  return F;
}

}  // namespace rgbdlab::slam
