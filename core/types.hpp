#pragma once

/// Vocabulary types that flow between the modules of rgbdlab.
///
/// Frames: `world` (the simulator's inertial frame, ground truth), `body` (robot base), `camera`
/// (optical frame: z forward, x right, y down) and `map` (the SLAM origin, the estimate).
/// `T_a_b` maps points from frame b to frame a: p_a = T_a_b * p_b, so products chain
/// (T_world_camera = T_world_body * T_body_camera).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/nvp.hpp"

namespace rgbdlab {

/// Rigid transform. `T_a_b` maps coordinates in frame b to frame a.
using Pose = Eigen::Isometry3d;
/// Nanoseconds since simulation start (or the recording's epoch). Integer for reproducibility.
using TimestampNs = std::int64_t;
/// Points in some frame that the holder names.
using PointCloud = std::vector<Eigen::Vector3d>;

/// Converts seconds to nanoseconds, rounding to the nearest nanosecond.
TimestampNs SecondsToNs(double seconds);
/// Converts nanoseconds to seconds.
inline double NsToSeconds(TimestampNs ns) {
  return static_cast<double>(ns) * 1e-9;
}

/// Pinhole intrinsics of a camera without distortion [px].
struct CameraIntrinsics {
  int width = 640;     ///< Image width [px].
  int height = 480;    ///< Image height [px].
  double fx = 594.21;  ///< Focal length along x [px].
  double fy = 591.04;  ///< Focal length along y [px].
  double cx = 339.31;  ///< Principal point x [px].
  double cy = 242.74;  ///< Principal point y [px].

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(width));
    a->Visit(RGBDLAB_NVP(height));
    a->Visit(RGBDLAB_NVP(fx));
    a->Visit(RGBDLAB_NVP(fy));
    a->Visit(RGBDLAB_NVP(cx));
    a->Visit(RGBDLAB_NVP(cy));
  }
};

/// Row-major depth image in metres; 0 means no measurement.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;  ///< (height x width), row-major.

  float at(int u, int v) const { return depth_m[static_cast<size_t>(v) * width + u]; }
  bool empty() const { return depth_m.empty(); }
};

/// Row-major 8-bit RGB image (3 bytes per pixel, in R, G, B order).
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< (height x width x 3), row-major.

  bool empty() const { return rgb.empty(); }
};

/// Row-major 16-bit object ids; 0 means nothing was hit.
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> ids;  ///< (height x width), row-major.
};

/// What the robot's sensors deliver: everything SLAM may see, nothing else.
struct SensorFrame {
  std::uint64_t index = 0;                   ///< Monotonic, starts at 0.
  TimestampNs stamp_ns = 0;                  ///< Capture time.
  CameraIntrinsics intrinsics;               ///< Of the camera that `depth` is expressed in.
  DepthImage depth;                          ///< Registered to `rgb` when the dataset says so.
  RgbImage rgb;                              ///< Empty when the rig has no colour camera.
  Pose T_body_camera = Pose::Identity();     ///< Known extrinsic calibration.
  std::optional<Pose> T_odom_body;           ///< Wheel odometry, when a robot drives.
  std::optional<Pose> T_map_body_localizer;  ///< Localizer pose prior, when enabled.
  /// What the Kinect's accelerometer read at `stamp_ns` [m/s^2]: the specific force (a resting
  /// sensor reads +1 g upwards), in the optical frame of the camera that `depth` is expressed in
  /// (x right, y down, z forward), so a level Kinect at rest reads about (0, -9.81, 0). Empty
  /// when the dataset has no accelerometer.txt or no sample near this frame.
  std::optional<Eigen::Vector3d> accel_camera_mps2;
};

/// What only the evaluator may see.
struct GroundTruth {
  Pose T_world_body = Pose::Identity();
  Pose T_world_camera = Pose::Identity();  ///< Of the camera that `SensorFrame::depth` is in.
  DepthImage depth;                        ///< Noise-free depth, same camera as the sensor's.
  LabelImage labels;                       ///< Object id per pixel, same camera.
};

/// One simulator output sample.
struct Frame {
  SensorFrame sensors;
  GroundTruth truth;
};

/// Timestamped poses; estimates live in the SLAM "map" frame, ground truth in "world".
struct Trajectory {
  std::string parent_frame = "world";  ///< "world" (truth) or "map" (estimate).
  std::vector<TimestampNs> stamps_ns;
  std::vector<Pose> T_parent_body;  ///< Same length as stamps_ns.

  size_t size() const { return stamps_ns.size(); }
  bool empty() const { return stamps_ns.empty(); }
  void Append(TimestampNs stamp_ns, const Pose& T_parent_body_i) {
    stamps_ns.push_back(stamp_ns);
    T_parent_body.push_back(T_parent_body_i);
  }
};

}  // namespace rgbdlab
