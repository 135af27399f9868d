#pragma once

/// The simulated robot that carries the Kinect: RobotRig builds a fresh physics world from the
/// static scene triangles, drives the configured path on a fixed-step integer tick clock, and
/// reports the true pose, wheel odometry, the localizer's pose prior and the true speed.
///
/// Usage by the simulator (one rig per run; never reuse one for a second run):
///   RobotRig rig(config, vertices, triangles, seed);
///   for each capture time t: rig.StepTo(t); read rig.T_world_body(), rig.T_odom_body(), ...
///   stop when rig.finished() (frames = 0 in the scenario).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"
#include "sim/robot/robot_config.hpp"
#include "sim/robot/speed_stats.hpp"

namespace rgbdlab::sim {

/// How a run of the rig went (failures are data, not exceptions).
struct RobotSummary {
  bool path_completed = false;          ///< The goal was reached within the follower's tolerances.
  bool timed_out = false;               ///< follower.timeout_s passed after the reference ended.
  bool diverged = false;                ///< The physics produced a non-finite pose; the rig froze.
  std::int64_t ticks = 0;               ///< Physics ticks run.
  std::int64_t wall_contact_ticks = 0;  ///< Ticks in which the body touched a wall or object.
  double distance_m = 0.0;              ///< [m] true planar distance travelled by the body.
};

/// A P3-DX (Bullet rigid bodies: chassis, two wheels on hinge motors, a ball caster; slip comes
/// from the tyre-floor contacts) or a three-omni-wheel kinematic base, with encoders, odometry,
/// the 3DLM localizer and the path follower.
class RobotRig {
 public:
  /// Builds the world: the static scene as world-frame triangles (floor triangles at floor_z_m are
  /// replaced by a plane; the rest are walls and furniture the body collides with) and the robot
  /// on the first waypoint. `seed` is the run seed; odometry and localizer derive their streams.
  /// @throws std::invalid_argument if the config is invalid or a triangle index is out of range.
  RobotRig(const RobotConfig& config,
           const std::vector<Eigen::Vector3f>& world_vertices,
           const std::vector<Eigen::Vector3i>& world_triangles,
           std::uint64_t seed);
  ~RobotRig();
  RobotRig(const RobotRig&) = delete;
  RobotRig& operator=(const RobotRig&) = delete;

  /// Advances the physics in whole ticks (1e9 / physics_hz ns each, tick k at
  /// k * 1e9 / physics_hz ns rounded down) up to the last tick at or before t_ns.
  /// Times in the past are ignored.
  void StepTo(TimestampNs t_ns);

  /// Time of the last tick run [ns].
  TimestampNs now_ns() const;
  /// True once the path is completed (or the follower timed out, see summary()).
  bool finished() const;

  /// True pose of the body in the world (3D: includes the small pitch and roll of the chassis).
  Pose T_world_body() const;
  /// Wheel odometry of the body (planar, at floor height; the odom frame equals the world frame
  /// at t = 0).
  Pose T_odom_body() const;
  /// The localizer's pose prior in the map (= world) frame, planar at floor height; empty when
  /// disabled.
  std::optional<Pose> T_map_body_localizer() const;
  /// The Kinect (IR camera optical frame) in the body frame, tilt included.
  Pose T_body_kinect() const;
  /// True instantaneous speed of the body: (planar speed [m/s] >= 0, yaw rate [rad/s]).
  Eigen::Vector2d body_speed() const;

  /// Statistics of the run so far.
  RobotSummary summary() const;
  const RobotConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rgbdlab::sim
