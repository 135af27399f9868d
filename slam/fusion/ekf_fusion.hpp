#pragma once

/// Paper 003's system around a visual front end: each frame steps the EKF with what the frame
/// carries (wheel odometry, the front end's pose, the accelerometer), and the filter's pose is the
/// pipeline's estimate.

#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/fusion/ekf.hpp"

namespace rgbdlab::slam {

/// Which measurements EkfFusion applies, and the filter's noises.
struct FusionConfig {
  /// Run the EKF (the ekf_* pipelines) or not (the front end's pose is the estimate).
  bool enabled = false;
  /// Wheel odometry: (v, omega) from consecutive odometry.txt poses (paper 003's encoders).
  bool wheel_odometry = true;
  /// The visual front end's pose (paper 003's RGBDSLAM visual odometry).
  bool visual = true;
  /// Roll and pitch from the Kinect's accelerometer (beyond the paper).
  bool accelerometer = true;
  EkfConfig ekf;  ///< Q, R and the initial covariance.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(wheel_odometry));
    a->Visit(RGBDLAB_NVP(visual));
    a->Visit(RGBDLAB_NVP(accelerometer));
    a->Visit(RGBDLAB_NVP(ekf));
  }
};

/// The filter after one frame (a row of RESULT/covariance.csv).
struct FusionRecord {
  TimestampNs stamp_ns = 0;
  EkfState state = EkfState::Zero();
  EkfMatrix covariance = EkfMatrix::Zero();
  EkfStepSummary step;  ///< Which measurements were applied, and their NIS.
};

/// The EKF over a stream of frames. Its map frame is the body frame of the first frame (z up, x
/// forward), where the filter starts at rest; the front end's map is the first frame's camera, so
/// its poses are moved there with the frame's T_body_camera.
class EkfFusion {
 public:
  /// @throws std::exception if the config is invalid.
  explicit EkfFusion(const FusionConfig& config);

  /// Steps the filter to the frame's time. T_vomap_camera is the front end's camera pose for
  /// this frame, in its map (the first camera), or std::nullopt when it could not make one.
  /// Returns the camera pose of the filter in the fusion map.
  Pose Process(const SensorFrame& frame, const std::optional<Pose>& T_vomap_camera);

  /// One record per processed frame.
  const std::vector<FusionRecord>& records() const { return records_; }
  const FusionConfig& config() const { return config_; }

 private:
  FusionConfig config_;
  Ekf ekf_;
  std::optional<Pose> T_odom_body_last_;  // the wheel odometry of the frame before
  TimestampNs stamp_last_ns_ = 0;
  std::vector<FusionRecord> records_;
};

}  // namespace rgbdlab::slam
