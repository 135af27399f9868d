#pragma once

/// The Kinect v1's three-axis accelerometer, which the device exposes beside its tilt motor and
/// TUM RGB-D records as accelerometer.txt.
///
/// What it reads: the specific force of the sensor at rest, R_sensor_world * (0, 0, +g) in a world
/// frame with z up (gravity only; the robot's own accelerations, at most 0.3 m/s^2, are left
/// out), in the optical frame of the camera the reading is attached to (x right, y down,
/// z forward), so a level Kinect reads (0, -g, 0). The device's figures, and where they come from:
///  * 819 counts per g at the +-2 g range: the Kionix KXSD9 data sheet (KXSD9-2050, +-2 g range,
///    12-bit output), the figure libfreenect converts the Kinect's raw values with
///    (src/accel.c: FREENECT_COUNTS_PER_G = 819, GRAVITY = 9.80665 m/s^2). One count is
///    9.80665 / 819 = 0.01197 m/s^2, 0.07 degrees of tilt.
///  * +-2 g full scale: the Kinect for Windows SDK ("a 3-axis accelerometer configured for a 2g
///    range"); readings saturate there.
///  * one sample per depth frame (30 Hz): TUM RGB-D's accelerometer.txt has one line per frame.
///  * noise: 1.5 counts per axis and sample (assumed: the data sheet's noise figure is not at
///    hand; a 12-bit MEMS part at +-2 g behind its 50 Hz low-pass is a count or two).
///  * not modelled: the SDK's "1 degree accuracy" (a fixed offset per device, up to 3 degrees of
///    temperature drift), which a calibrated robot removes.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::sim {

/// The `sensor.accelerometer:` block of a scenario.
struct AccelerometerConfig {
  bool enabled = true;          ///< Emit a reading with every frame (accelerometer.txt).
  double counts_per_g = 819.0;  ///< Resolution [counts/g] (KXSD9 at +-2 g). @pre > 0.
  double range_g = 2.0;         ///< Full scale [g]; readings saturate there. @pre > 0.
  double noise_sigma_counts =
      1.5;  ///< White noise per axis and sample [counts] (assumed). @pre >= 0.
  double gravity_mps2 = 9.80665;  ///< Gravity, and the counts-to-m/s^2 factor [m/s^2]. @pre > 0.
  int seed_stream = 13;           ///< Stream id mixed with the run seed (DeriveSeed). @pre >= 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(counts_per_g));
    a->Visit(RGBDLAB_NVP(range_g));
    a->Visit(RGBDLAB_NVP(noise_sigma_counts));
    a->Visit(RGBDLAB_NVP(gravity_mps2));
    a->Visit(RGBDLAB_NVP(seed_stream));
  }
};

/// The specific force that a resting sensor at `T_world_sensor` feels, R_sensor_world (0, 0, g),
/// without noise or quantisation [m/s^2], in the sensor's axes.
Eigen::Vector3d SpecificForceAtRest(const Pose& T_world_sensor, double gravity_mps2);

/// One accelerometer sample of a sensor at rest at `T_world_sensor` (world z up) [m/s^2]: the
/// specific force plus Gaussian noise, rounded to whole counts and saturated at the range.
/// `seed` seeds the noise (the simulator gives DeriveSeed(run seed, seed_stream, frame index)).
/// @throws std::exception if the config is invalid.
Eigen::Vector3d AccelerometerReading(const Pose& T_world_sensor,
                                     const AccelerometerConfig& config,
                                     std::uint64_t seed);

}  // namespace rgbdlab::sim
