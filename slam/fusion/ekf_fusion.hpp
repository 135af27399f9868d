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
  /// The front end measures a frame's pose only when its features held: at least this many
  /// RANSAC inliers against the keyframe (paper 003's RGBDSLAM needs matched landmarks; without
  /// them the dense alignment alone slides where the geometry is degenerate) [1] (ours).
  /// @pre >= 0.
  int visual_min_feature_inliers = 20;
  EkfConfig ekf;  ///< Q, R and the initial covariance.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(wheel_odometry));
    a->Visit(RGBDLAB_NVP(visual));
    a->Visit(RGBDLAB_NVP(accelerometer));
    a->Visit(RGBDLAB_NVP(visual_min_feature_inliers));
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
///
/// The visual measurement is the front end's pose chained over the frames it measured: the
/// motion it reports between two consecutive measured frames is added to the measurement of the
/// first. After a frame it could not measure (lost track) the chain starts again at the filter's
/// pose, as a visual odometry that re-initialises after losing track, so that the motion it
/// reported while lost does not enter; that first frame is not applied. While the front end
/// never loses track this is its pose itself (paper 003's y = C x + e). Its noise grows with the
/// chain's path and turning (EkfConfig::visual_drift_*).
class EkfFusion {
 public:
  /// @throws std::exception if the config is invalid.
  explicit EkfFusion(const FusionConfig& config);

  /// Steps the filter to the frame's time. T_vomap_camera is the front end's camera pose for
  /// this frame, in its map (the first camera), or std::nullopt when it could not make one.
  /// Returns the camera pose of the filter in the fusion map.
  Pose Process(const SensorFrame& frame, const std::optional<Pose>& T_vomap_camera);

  /// The first half of Process() for a front end that registers from a guess (3DLM): steps the
  /// filter to the frame's time with what the frame carries besides vision (the wheels, then the
  /// accelerometer) and returns the body pose the filter predicts there, in the fusion map. The
  /// first frame starts the filter at rest at the origin. @pre every Predict() is followed by
  /// Update() for the same frame before the next one (aborts otherwise).
  Pose Predict(const SensorFrame& frame);
  /// The second half: applies the front end's pose for the frame that Predict() stepped to (as
  /// Process() does; std::nullopt when it made none), records the filter and returns its camera
  /// pose in the fusion map.
  Pose Update(const SensorFrame& frame, const std::optional<Pose>& T_vomap_camera);

  /// Clones the filter's pose now (Ekf::ClonePose): a back end's keyframe at this frame.
  void ClonePose() { ekf_.ClonePose(); }
  /// The filter's Ekf (its state, covariance and clone).
  const Ekf& ekf() const { return ekf_; }

  /// One record per processed frame.
  const std::vector<FusionRecord>& records() const { return records_; }
  const FusionConfig& config() const { return config_; }

 private:
  FusionConfig config_;
  Ekf ekf_;
  std::optional<Pose> T_odom_body_last_;  // the wheel odometry of the frame before
  // the front end's camera pose at the frame before, when it measured that frame, and the visual
  // measurement chain's camera pose there (fusion map)
  std::optional<Pose> T_vomap_camera_last_;
  Pose T_map_camera_chain_ = Pose::Identity();
  double chain_path_m_ = 0.0;      // the path of the chain since it started [m] ...
  double chain_turned_deg_ = 0.0;  // ... and its turning [deg]
  TimestampNs stamp_last_ns_ = 0;
  std::vector<FusionRecord> records_;
  std::optional<EkfStepSummary> predicted_;  // Predict()'s step, until Update() records it

  // the wheels' (v, omega) since the frame before, where both frames have odometry
  std::optional<Eigen::Vector2d> OdometryOf(const SensorFrame& frame, double T_s) const;
  // the accelerometer in body axes, when the frame has a reading
  std::optional<Eigen::Vector3d> AccelerometerOf(const SensorFrame& frame) const;
  // the front end's motion since the frame before, chained on the visual measurement there
  void ChainVisual(const SensorFrame& frame,
                   const std::optional<Pose>& T_vomap_camera,
                   EkfMeasurements* measurements);
  // restarts the chain where needed, keeps what the next frame needs, records the filter
  Pose Finish(const SensorFrame& frame,
              const std::optional<Pose>& T_vomap_camera,
              const EkfStepSummary& step);
};

}  // namespace rgbdlab::slam
