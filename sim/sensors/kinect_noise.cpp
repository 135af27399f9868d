#include "sim/sensors/kinect_noise.hpp"

#include <cmath>
#include <numbers>

namespace rgbdlab::sim {

double AxialSigmaM(const KinectNoiseConfig& noise, double z_m, double theta_rad) {
  const double dz = z_m - noise.axial_z0_m;
  double sigma = noise.axial_a_m + noise.axial_b_per_m * dz * dz;
  // the angle term of eq. (2) beyond theta_0 (60 deg)
  if (theta_rad > noise.axial_angle_from_deg * std::numbers::pi / 180.0) {
    const double r = theta_rad / (std::numbers::pi / 2.0 - theta_rad);
    sigma += noise.axial_c_m / std::sqrt(z_m) * r * r;
  }
  return sigma;
}

double LateralSigmaPx(const KinectNoiseConfig& noise, double theta_rad) {
  return noise.lateral_a_px + noise.lateral_b_px * theta_rad / (std::numbers::pi / 2.0 - theta_rad);
}

long RawDisparity(const KinectQuantisationConfig& q, double inv_depth_per_m) {
  return std::lround((q.offset_inv_m - inv_depth_per_m) / q.step_inv_m);
}

double QuantiseInverseDepth(const KinectQuantisationConfig& q, double inv_depth_per_m) {
  const long raw = RawDisparity(q, inv_depth_per_m);
  if (raw < 0 || raw >= q.raw_invalid) return 0.0;
  const double inv = q.offset_inv_m - static_cast<double>(raw) * q.step_inv_m;
  if (!(inv > 0.0)) return 0.0;
  const double z_m = 1.0 / inv;
  return q.round_to_mm ? std::round(z_m * 1000.0) / 1000.0 : z_m;
}

}  // namespace rgbdlab::sim
