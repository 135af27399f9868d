#include "sim/simulator.hpp"

#include <cmath>
#include <stdexcept>

#include "core/io/trajectory_io.hpp"
#include "core/random.hpp"
#include "sim/robot/robot_rig.hpp"
#include "sim/sensors/accelerometer.hpp"
#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"

namespace rgbdlab::sim {

namespace {

constexpr double kMaxRobotRunS = 3600.0;  // a robot that never reaches its goal stops here

// the frame count of a motion of `duration_s`, one frame per period, both ends included
int FramesOver(double duration_s, double hz) {
  return static_cast<int>(std::floor(duration_s * hz + 1e-9)) + 1;
}

}  // namespace

Simulator::Simulator(ScenarioConfig config, int threads) : config_(std::move(config)) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  scene_ = scenes::LoadScene(config_.scene);
  if (!config_.dynamic_objects) {
    std::erase_if(scene_.objects, [](const scenes::SceneObject& o) { return o.dynamic; });
  }
  world_ = std::make_unique<WorldModel>(scene_);
  kinect_ = std::make_unique<KinectSensor>(config_.sensor.kinect, *world_, threads);
  stride_ = static_cast<int>(
      std::lround(config_.sensor.kinect.frame_rate_hz / config_.sensor.acquisition_hz));

  // how long the rig moves decides the frame count unless the scenario fixes it
  const RigConfig& rig = config_.rig;
  const double hz = config_.sensor.acquisition_hz;
  if (rig.type == "static") {
    expected_frames_ = static_cast<int>(rig.poses.size());
  } else if (rig.type == "turntable") {
    expected_frames_ = FramesOver(TurntableDurationS(rig.turntable), hz);
  } else if (rig.type == "trajectory") {
    if (!rig.file.empty()) {
      rig_path_ = io::ReadTumTrajectory(rig.file);
      const TimestampNs t0 = rig_path_.stamps_ns.front();
      for (auto& t : rig_path_.stamps_ns) t -= t0;
    } else {
      for (const auto& w : rig.waypoints) rig_path_.Append(SecondsToNs(w.t_s), w.T_world_body);
    }
    expected_frames_ = FramesOver(NsToSeconds(rig_path_.stamps_ns.back()), hz);
  } else {  // robot
    std::vector<std::uint16_t> ids;
    const scenes::TriangleMesh surface = scenes::StaticSurfaceWorld(scene_, &ids);
    robot_ = std::make_unique<RobotRig>(
        config_.robot, surface.vertices, surface.triangles, config_.seed);
    expected_frames_ = 0;
  }
  if (config_.frames > 0) {
    expected_frames_ =
        expected_frames_ > 0 ? std::min(expected_frames_, config_.frames) : config_.frames;
  }
}

Simulator::~Simulator() = default;

TimestampNs Simulator::FrameTimeNs(int j) const {
  const double k = static_cast<double>(j) * stride_;
  return std::llround(k * 1e9 / config_.sensor.kinect.frame_rate_hz);
}

Pose Simulator::BodyPoseAt(TimestampNs t_ns) const {
  const RigConfig& rig = config_.rig;
  if (rig.type == "static") return rig.poses[static_cast<size_t>(next_)];
  if (rig.type == "turntable") {
    const double yaw = TurntableYawRad(rig.turntable, NsToSeconds(t_ns));
    return rig.turntable.T_world_base * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  }
  return InterpolatePose(rig_path_, t_ns);
}

io::DatasetCalibration Simulator::calibration() const {
  const KinectConfig& k = config_.sensor.kinect;
  io::DatasetCalibration c;
  c.ir_intrinsics = k.ir_intrinsics;
  c.rgb_intrinsics = k.rgb_intrinsics;
  c.depth_registered = k.register_depth;
  c.T_rgb_ir = k.T_ir_rgb.inverse();
  c.baseline_m = k.projector_baseline_m;
  const Pose T_body_kinect = robot_ ? robot_->T_body_kinect() : config_.rig.T_body_kinect;
  c.T_base_camera = T_body_kinect * kinect_->T_ir_camera();
  return c;
}

std::optional<Frame> Simulator::Next() {
  if (expected_frames_ > 0 && next_ >= expected_frames_) return std::nullopt;
  const TimestampNs t_ns = FrameTimeNs(next_);

  // move the rig: kinematic rigs are evaluated in closed form, a robot is stepped to t
  Frame frame;
  Pose T_body_kinect = config_.rig.T_body_kinect;
  Eigen::Vector2d speed = Eigen::Vector2d::Zero();
  if (robot_) {
    if (robot_->finished() || NsToSeconds(t_ns) > kMaxRobotRunS) return std::nullopt;
    robot_->StepTo(t_ns);
    frame.truth.T_world_body = robot_->T_world_body();
    frame.sensors.T_odom_body = robot_->T_odom_body();
    frame.sensors.T_map_body_localizer = robot_->T_map_body_localizer();
    T_body_kinect = robot_->T_body_kinect();
    speed = robot_->body_speed();
  } else {
    frame.truth.T_world_body = BodyPoseAt(t_ns);
    if (next_ > 0) {
      // finite-difference speed over one sensor period, for the speed statistics
      const TimestampNs dt_ns = FrameTimeNs(next_) - FrameTimeNs(next_ - 1);
      const Pose before = BodyPoseAt(t_ns - dt_ns);
      const Pose delta = before.inverse() * frame.truth.T_world_body;
      speed = {delta.translation().norm() / NsToSeconds(dt_ns),
               Eigen::AngleAxisd(delta.linear()).angle() / NsToSeconds(dt_ns)};
    }
  }
  body_speeds_.push_back(speed);

  // capture: the Kinect sees the world at t from its IR camera
  const Pose T_world_ir = frame.truth.T_world_body * T_body_kinect;
  KinectCapture capture =
      kinect_->Capture(T_world_ir, t_ns, config_.seed, static_cast<std::uint64_t>(next_ * stride_));

  SensorFrame& s = frame.sensors;
  s.index = static_cast<std::uint64_t>(next_);
  s.stamp_ns = config_.dataset.start_ns() + t_ns;
  s.intrinsics = capture.intrinsics;
  s.depth = std::move(capture.depth);
  s.rgb = std::move(capture.rgb);
  s.T_body_camera = T_body_kinect * capture.T_ir_camera;
  frame.truth.T_world_camera = T_world_ir * capture.T_ir_camera;
  frame.truth.depth = std::move(capture.truth_depth);
  frame.truth.labels = std::move(capture.labels);

  // accelerometer: the Kinect's own, read at the same instant, in the depth camera's axes
  const AccelerometerConfig& accelerometer = config_.sensor.accelerometer;
  if (accelerometer.enabled) {
    const std::uint64_t seed = DeriveSeed(config_.seed,
                                          static_cast<std::uint64_t>(accelerometer.seed_stream),
                                          static_cast<std::uint64_t>(next_ * stride_));
    s.accel_camera_mps2 = AccelerometerReading(frame.truth.T_world_camera, accelerometer, seed);
  }
  ++next_;
  return frame;
}

}  // namespace rgbdlab::sim
