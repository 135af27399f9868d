#pragma once

/// A scenario: which scene, which rig carries the Kinect, how the sensor is set up, and the seed.
/// `rgbdlab simulate` reads one from YAML; every key has a default except `scene`.

#include <cstdint>
#include <optional>
#include <string>

#include "sim/rigs.hpp"
#include "sim/robot/robot_rig.hpp"
#include "sim/sensors/accelerometer.hpp"
#include "sim/sensors/kinect.hpp"

namespace rgbdlab::sim {

/// The `sensor:` block: the Kinect's own settings (KinectConfig's keys, flattened), its
/// accelerometer (`sensor.accelerometer`) and how many of its 30 Hz frames the dataset keeps.
struct SensorSetup {
  KinectConfig kinect;
  AccelerometerConfig accelerometer;
  /// Frames kept per second [Hz] (paper 001 saved 1 or 2 clouds/s). @pre divides the frame rate.
  double acquisition_hz = 30.0;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    kinect.Serialize(a);
    a->Visit(RGBDLAB_NVP(accelerometer));
    a->Visit(RGBDLAB_NVP(acquisition_hz));
  }
};

/// The `dataset:` block: how the written dataset is stamped.
struct DatasetSetup {
  /// Stamp of the first frame [s]: 0, or a Unix time such as 1311868164.363181 for tools that
  /// expect one (ROS, RTAB-Map); rounded to the microsecond. The simulation itself runs from 0.
  /// @pre finite, in [0, 1e10).
  double start_time = 0.0;

  std::optional<std::string> Validate() const;
  /// start_time in nanoseconds, rounded to the microsecond.
  TimestampNs start_ns() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(start_time));
  }
};

/// A whole scenario file.
struct ScenarioConfig {
  std::string scene;       ///< Scene YAML, relative to the scenario file (or absolute).
  std::uint64_t seed = 1;  ///< Seeds every random draw of the run.
  int frames = 0;          ///< Frames to keep; 0 = as many as the rig's motion lasts. @pre >= 0.
  SensorSetup sensor;
  RigConfig rig;
  RobotConfig robot;  ///< Used when rig.type is robot.
  /// False takes the scene's dynamic objects (the walking people) out: the same run with
  /// nobody in the room.
  bool dynamic_objects = true;
  DatasetSetup dataset;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(scene));
    a->Visit(RGBDLAB_NVP(seed));
    a->Visit(RGBDLAB_NVP(frames));
    a->Visit(RGBDLAB_NVP(sensor));
    a->Visit(RGBDLAB_NVP(rig));
    a->Visit(RGBDLAB_NVP(robot));
    a->Visit(RGBDLAB_NVP(dynamic_objects));
    a->Visit(RGBDLAB_NVP(dataset));
  }
};

/// Loads a scenario with `key=value` overrides applied first, and makes the relative paths in it
/// (scene, rig.file) absolute so the filled-in copy can be re-run from anywhere.
/// @throws std::exception naming the file and key for unknown keys, bad values or missing files.
ScenarioConfig LoadScenario(const std::string& path,
                            const std::vector<std::string>& overrides = {});

}  // namespace rgbdlab::sim
