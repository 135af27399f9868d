#pragma once

/// The Kinect v1 depth error model as plain functions, each tested against its source's numbers.

#include "sim/sensors/kinect_config.hpp"

namespace rgbdlab::sim {

/// Axial noise [m], the standard deviation of depth along z ([Nguyen] eq. (1)-(2)):
/// sigma_z = a + b (z - z0)^2, plus c / sqrt(z) * theta^2 / (pi/2 - theta)^2 beyond theta_0.
/// `z_m` > 0 [m]; `theta_rad` in [0, pi/2) is the incidence angle.
double AxialSigmaM(const KinectNoiseConfig& noise, double z_m, double theta_rad);

/// Lateral noise [px] ([Nguyen] eq. (3)): sigma_L = a + b theta / (pi/2 - theta).
double LateralSigmaPx(const KinectNoiseConfig& noise, double theta_rad);

/// The standard deviation in 1/Z [1/m] that gives `sigma_z_m` at depth `z_m`:
/// sigma_d = sigma_z / z^2 (first order of 1/Z).
inline double InverseDepthSigma(double sigma_z_m, double z_m) {
  return sigma_z_m / (z_m * z_m);
}

/// Snaps an inverse depth [1/m] to the raw 11-bit disparity grid and returns the depth [m] the
/// device reports (whole millimetres when `round_to_mm`), or 0 when the raw value is off the grid.
double QuantiseInverseDepth(const KinectQuantisationConfig& q, double inv_depth_per_m);

/// The raw disparity of an inverse depth [1/m], rounded; may be outside [0, raw_invalid).
long RawDisparity(const KinectQuantisationConfig& q, double inv_depth_per_m);

}  // namespace rgbdlab::sim
