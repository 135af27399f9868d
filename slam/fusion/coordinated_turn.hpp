#pragma once

/// The motion model of paper 003 (sec. IV): a constant-velocity, upright 2D model for the
/// translation joined with the discretised coordinated-turn model in polar velocity
/// (Gustafsson 2010, Statistical Sensor Fusion) for the heading, on the state of eq. (2).

#include <Eigen/Core>

namespace rgbdlab::slam {

/// Indices into the state of paper 003 eq. (2), x = (X, Y, Z, roll, pitch, yaw, v, omega):
/// X, Y, Z [m] the body origin in the map frame (z up, against gravity); roll, pitch, yaw [rad]
/// rotations about the map's fixed X, Y and Z axes, applied in that order
/// (R_map_body = Rz(yaw) Ry(pitch) Rx(roll)); v [m/s] the planar speed along the heading (negative
/// when reversing); omega [rad/s] the yaw rate.
enum EkfIndex : int {
  kEkfX = 0,
  kEkfY = 1,
  kEkfZ = 2,
  kEkfRoll = 3,
  kEkfPitch = 4,
  kEkfYaw = 5,
  kEkfV = 6,
  kEkfOmega = 7,
};
inline constexpr int kEkfStateDim = 8;

using EkfState = Eigen::Matrix<double, kEkfStateDim, 1>;
using EkfMatrix = Eigen::Matrix<double, kEkfStateDim, kEkfStateDim>;

/// x_{k+1} = f(x_k) over a sample time `T_s` (paper 003 eq. (3) with the complete model of
/// sec. IV-H; Gustafsson 2010, coordinated turn in polar velocity):
///   X+ = X + (2 v / omega) sin(omega T / 2) cos(yaw + omega T / 2)
///   Y+ = Y + (2 v / omega) sin(omega T / 2) sin(yaw + omega T / 2)
///   yaw+ = yaw + omega T;  Z, roll, pitch, v, omega unchanged (upright, constant velocity).
/// (2 v / omega) sin(omega T / 2) is written v T sinc(omega T / 2), which is finite at omega = 0
/// (a straight line). The returned yaw is wrapped to [-pi, pi). @pre T_s >= 0.
EkfState CoordinatedTurnStep(const EkfState& x, double T_s);

/// F = df/dx at `x` over `T_s`, written out (no division by omega; a series near omega = 0).
EkfMatrix CoordinatedTurnJacobian(const EkfState& x, double T_s);

/// sin(a) / a, 1 at a = 0.
double Sinc(double a);
/// d/da (sin(a) / a) = (a cos a - sin a) / a^2, 0 at a = 0.
double SincDerivative(double a);
/// `angle_rad` wrapped to [-pi, pi).
double WrapAngle(double angle_rad);

}  // namespace rgbdlab::slam
