#pragma once

/// The simulator: a scene, a rig that carries the Kinect (kinematic or a Bullet robot), and the
/// Kinect emulator, stepped on an integer clock. Emits one `Frame` per kept acquisition.

#include <cstdint>
#include <memory>
#include <optional>

#include "core/io/dataset.hpp"
#include "core/types.hpp"
#include "scenes/scene.hpp"
#include "sim/scenario.hpp"

namespace rgbdlab::sim {

class WorldModel;
class KinectSensor;
class RobotRig;

/// Runs one scenario. Deterministic: the same config gives the same frames, at any thread count.
class Simulator {
 public:
  /// Loads the scene and builds the world. `threads` = 0 uses every core.
  /// @throws std::exception naming the file and key when the scene or scenario is invalid.
  explicit Simulator(ScenarioConfig config, int threads = 0);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// The next kept frame, or std::nullopt once the rig's motion (or `frames`) is done.
  std::optional<Frame> Next();

  /// Frames the run will emit, or 0 when only the rig knows (a robot on its path).
  int expected_frames() const { return expected_frames_; }
  /// Sensor time of kept frame j since the start [ns] (its stamp less dataset.start_time).
  TimestampNs FrameTimeNs(int j) const;

  const ScenarioConfig& config() const { return config_; }
  const scenes::Scene& scene() const { return scene_; }
  /// The dataset's calibration.yaml for this rig and sensor.
  io::DatasetCalibration calibration() const;
  /// True instantaneous body speeds (linear m/s, angular rad/s) at each emitted frame.
  const std::vector<Eigen::Vector2d>& body_speeds() const { return body_speeds_; }

 private:
  Pose BodyPoseAt(TimestampNs t_ns) const;  // kinematic rigs

  ScenarioConfig config_;
  scenes::Scene scene_;
  std::unique_ptr<WorldModel> world_;
  std::unique_ptr<KinectSensor> kinect_;
  std::unique_ptr<RobotRig> robot_;
  Trajectory rig_path_;  // trajectory rig: the body poses to interpolate
  int stride_ = 1;       // sensor frames per kept frame
  int expected_frames_ = 0;
  int next_ = 0;
  std::vector<Eigen::Vector2d> body_speeds_;
};

}  // namespace rgbdlab::sim
