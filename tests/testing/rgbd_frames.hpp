#pragma once

/// Simulated RGB-D frames and keyframes for the registration and back-end tests: a camera placed
/// by where it looks, one Kinect capture as the SLAM side sees it, a keyframe built from it the
/// way RgbdIcpOdometry builds one, and a corridor with two identical stations (a poster on the
/// wall, a cabinet and a crate in front of it) 4 m apart, the repeated structure that a loop
/// closure must not take for the same place.

#include <cstdint>
#include <optional>

#include <Eigen/Geometry>

#include "core/types.hpp"
#include "scenes/scene.hpp"
#include "sim/sensors/kinect.hpp"
#include "slam/odometry/rgbd_icp.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/feature_alignment.hpp"

namespace rgbdlab::testing {

/// The optical frame (x right, y down, z forward) of a camera at `eye` looking at `target`, in a
/// world whose z is up. @pre the view is not vertical.
inline Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Pose T_world_camera = Pose::Identity();
  T_world_camera.linear() << x, z.cross(x), z;
  T_world_camera.translation() = eye;
  return T_world_camera;
}

/// One capture of `kinect` from T_world_ir, as SLAM sees it: depth (in the camera that the
/// config registers it to), RGB and that camera's intrinsics. *T_world_camera, when given,
/// receives the pose of that camera (the truth that the tests compare with).
inline SensorFrame CaptureSensorFrame(const sim::KinectSensor& kinect,
                                      const Pose& T_world_ir,
                                      std::uint64_t index,
                                      Pose* T_world_camera = nullptr) {
  const sim::KinectCapture capture = kinect.Capture(T_world_ir, 0, 1, index);
  SensorFrame frame;
  frame.index = index;
  frame.stamp_ns = static_cast<TimestampNs>(index) * 33'333'333;
  frame.intrinsics = capture.intrinsics;
  frame.depth = capture.depth;
  frame.rgb = capture.rgb;
  if (T_world_camera != nullptr) *T_world_camera = T_world_ir * capture.T_ir_camera;
  return frame;
}

/// A keyframe of `frame` at T_map_camera, with what a back end reads of one: its ORB features
/// (DetectFeatures) and its cloud (DepthToCloud of every second pixel: the odometry's filtered
/// cloud is of that size).
inline slam::Keyframe MakeKeyframe(const SensorFrame& frame,
                                   const Pose& T_map_camera = Pose::Identity()) {
  slam::Keyframe keyframe;
  keyframe.frame_index = frame.index;
  keyframe.stamp_ns = frame.stamp_ns;
  keyframe.T_map_camera = T_map_camera;
  keyframe.features = slam::DetectFeatures(frame);
  keyframe.cloud = slam::DepthToCloud(frame, {.pixel_stride = 2});
  return keyframe;
}

/// x of the two stations of TwinStations() [m].
constexpr double kStationAX = 3.0;
constexpr double kStationBX = 7.0;

/// A corridor in the scene convention (x along it, y left, z up), 12 m long (x = -1 .. 11),
/// walls at y = +-1.1, untextured floor and walls, with two identical stations on the right wall
/// at x = kStationAX and kStationBX: a poster (the same seed), a cabinet and a crate (the same
/// textures). Translated by 4 m along x, everything a station camera sees is the same.
inline scenes::Scene TwinStations() {
  return scenes::ParseScene(R"(
name: twin_stations
light_dir: [0.3, -0.4, -1.0]
ambient: 0.35
objects:
  - {id: 1, name: floor, type: box, size_m: [12, 2.4, 0.1], pose: {xyz: [5, 0, -0.05]},
     material: {color: [0.6, 0.6, 0.58]}}
  - {id: 2, name: wall_right, type: box, size_m: [12, 0.1, 2.8], pose: {xyz: [5, -1.15, 1.4]},
     material: {color: [0.85, 0.84, 0.8]}}
  - {id: 3, name: wall_left, type: box, size_m: [12, 0.1, 2.8], pose: {xyz: [5, 1.15, 1.4]},
     material: {color: [0.85, 0.84, 0.8]}}
  - {id: 11, name: poster_a, type: plane, size_m: [0.8, 1.0],
     pose: {xyz: [2.6, -1.095, 1.45], rpy_deg: [-90, 0, 0]},
     material: {texture: {generator: poster, seed: 7}, texture_fit: true}}
  - {id: 12, name: cabinet_a, type: box, size_m: [0.6, 0.4, 1.0], pose: {xyz: [3.55, -0.9, 0.5]},
     material: {color: [0.5, 0.4, 0.3], texture: {generator: noise, seed: 8, cells: 6},
                texture_scale_m: 0.5}}
  - {id: 13, name: crate_a, type: box, size_m: [0.3, 0.3, 0.3], pose: {xyz: [2.75, -0.45, 0.15]},
     material: {texture: {generator: wood, seed: 9}, texture_scale_m: 0.3}}
  - {id: 21, name: poster_b, type: plane, size_m: [0.8, 1.0],
     pose: {xyz: [6.6, -1.095, 1.45], rpy_deg: [-90, 0, 0]},
     material: {texture: {generator: poster, seed: 7}, texture_fit: true}}
  - {id: 22, name: cabinet_b, type: box, size_m: [0.6, 0.4, 1.0], pose: {xyz: [7.55, -0.9, 0.5]},
     material: {color: [0.5, 0.4, 0.3], texture: {generator: noise, seed: 8, cells: 6},
                texture_scale_m: 0.5}}
  - {id: 23, name: crate_b, type: box, size_m: [0.3, 0.3, 0.3], pose: {xyz: [6.75, -0.45, 0.15]},
     material: {texture: {generator: wood, seed: 9}, texture_scale_m: 0.3}}
)",
                            "twin_stations.yaml");
}

/// The IR camera of a station at x = station_x: 0.9 m left of the corridor's axis, 1.3 m up,
/// looking at the right wall 2 m away, a little down.
inline Pose StationCamera(double station_x) {
  return LookAt({station_x, 0.9, 1.3}, {station_x, -1.1, 0.8});
}

}  // namespace rgbdlab::testing
