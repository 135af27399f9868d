#include "sim/sensors/accelerometer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/random.hpp"

namespace rgbdlab::sim {

std::optional<std::string> AccelerometerConfig::Validate() const {
  if (!(counts_per_g > 0.0)) return "AccelerometerConfig::counts_per_g must be > 0";
  if (!(range_g > 0.0)) return "AccelerometerConfig::range_g must be > 0";
  if (!(noise_sigma_counts >= 0.0)) return "AccelerometerConfig::noise_sigma_counts must be >= 0";
  if (!(gravity_mps2 > 0.0)) return "AccelerometerConfig::gravity_mps2 must be > 0";
  if (seed_stream < 0) return "AccelerometerConfig::seed_stream must be >= 0";
  return std::nullopt;
}

Eigen::Vector3d SpecificForceAtRest(const Pose& T_world_sensor, double gravity_mps2) {
  // a resting accelerometer feels the floor push it up: +g along world z
  return T_world_sensor.linear().transpose() * Eigen::Vector3d(0.0, 0.0, gravity_mps2);
}

Eigen::Vector3d AccelerometerReading(const Pose& T_world_sensor,
                                     const AccelerometerConfig& config,
                                     std::uint64_t seed) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const Eigen::Vector3d f_mps2 = SpecificForceAtRest(T_world_sensor, config.gravity_mps2);

  // to counts with noise, round to the ADC's integer output, saturate at full scale
  Rng rng(seed);
  const double counts_per_mps2 = config.counts_per_g / config.gravity_mps2;
  const double max_counts = std::floor(config.range_g * config.counts_per_g);
  Eigen::Vector3d reading;
  for (int i = 0; i < 3; ++i) {
    const double noisy = f_mps2[i] * counts_per_mps2 + config.noise_sigma_counts * rng.Gaussian();
    const double counts = std::clamp(std::round(noisy), -max_counts, max_counts);
    reading[i] = counts / counts_per_mps2;
  }
  return reading;
}

}  // namespace rgbdlab::sim
