#pragma once

/// Keyframes and the frames placed relative to them: what a front end hands a back end, so that
/// moving a keyframe moves its frames and its part of the map.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/registration/feature_alignment.hpp"

namespace rgbdlab::slam {

/// A keyframe of a front end (RgbdIcpOdometry, or Mapper3dlm for a back end): what the frames
/// after it are aligned to, what the map and a back end need of it.
struct Keyframe {
  std::uint64_t frame_index = 0;         ///< SensorFrame::index of the frame it was.
  TimestampNs stamp_ns = 0;              ///< Its capture time.
  Pose T_map_camera = Pose::Identity();  ///< Its pose as the odometry chained it.
  /// Its pose relative to the keyframe before it (identity for the first) ...
  Pose T_previous_keyframe = Pose::Identity();
  /// ... and the information of that relative pose from its alignment, for a left perturbation
  /// (rotation x y z [rad], then translation x y z [m]; zero for the first, or where the ICP
  /// gives none).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  std::optional<FeatureSet> features;  ///< Its ORB features (none without RGB or features).
  std::optional<Pose> T_odom_camera;   ///< Wheel odometry of its camera, when a robot drives.
  PointCloud cloud;                    ///< Its ICP input: the filtered cloud, camera frame.
  PointCloud map_points;               ///< What it gives the map, camera frame ...
  std::vector<Rgb8> map_colors;        ///< ... and their colours (or empty).
};

/// Where a processed frame sits: relative to a keyframe, so that a back end that moves the
/// keyframes moves it with them.
struct FramePose {
  TimestampNs stamp_ns = 0;
  int keyframe = 0;                           ///< Index into keyframes().
  Pose T_keyframe_camera = Pose::Identity();  ///< The frame's pose in its keyframe's camera.
};

}  // namespace rgbdlab::slam
