#pragma once

/// accelerometer.txt of a dataset folder: `timestamp ax ay az` per line [s, m/s^2], the layout of
/// TUM RGB-D's accelerometer.txt (one Kinect accelerometer sample per depth frame).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::io {

/// Timestamped three-axis accelerometer samples.
struct AccelerometerSamples {
  std::vector<TimestampNs> stamps_ns;
  std::vector<Eigen::Vector3d> accel_mps2;  ///< Same length as stamps_ns [m/s^2].

  size_t size() const { return stamps_ns.size(); }
  bool empty() const { return stamps_ns.empty(); }
  void Append(TimestampNs stamp_ns, const Eigen::Vector3d& accel) {
    stamps_ns.push_back(stamp_ns);
    accel_mps2.push_back(accel);
  }
};

/// Reads `timestamp ax ay az` lines; '#' lines and blank lines are ignored.
/// @throws std::exception naming the file and line for a missing file, a line without 4 numbers,
///         a non-finite value or timestamps that go backwards.
AccelerometerSamples ReadAccelerometer(const std::string& path);

/// Returns the text of accelerometer.txt: a TUM-style header, stamps as FormatNsAsSeconds prints
/// them, accelerations with 4 decimals (TUM's precision; 0.1 mm/s^2, far below the Kinect
/// accelerometer's 12 mm/s^2 count).
std::string FormatAccelerometer(const AccelerometerSamples& samples,
                                const std::string& header = "");

/// The sample as accelerometer.txt holds it: what ReadAccelerometer returns for the line that
/// FormatAccelerometer writes.
Eigen::Vector3d RecordedAccelerometer(const Eigen::Vector3d& accel_mps2);

}  // namespace rgbdlab::io
