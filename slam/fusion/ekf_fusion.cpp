#include "slam/fusion/ekf_fusion.hpp"

#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/check.hpp"

namespace rgbdlab::slam {

std::optional<std::string> FusionConfig::Validate() const {
  if (visual_min_feature_inliers < 0) {
    return "FusionConfig::visual_min_feature_inliers must be >= 0";
  }
  if (auto e = ekf.Validate()) return "FusionConfig::ekf: " + *e;
  return std::nullopt;
}

EkfFusion::EkfFusion(const FusionConfig& config) : config_(config), ekf_(config.ekf) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
}

std::optional<Eigen::Vector2d> EkfFusion::OdometryOf(const SensorFrame& frame, double T_s) const {
  if (!config_.wheel_odometry || !frame.T_odom_body || !T_odom_body_last_ || !(T_s > 0.0)) {
    return std::nullopt;
  }
  return VelocityFromOdometry(*T_odom_body_last_, *frame.T_odom_body, T_s);
}

std::optional<Eigen::Vector3d> EkfFusion::AccelerometerOf(const SensorFrame& frame) const {
  if (!config_.accelerometer || !frame.accel_camera_mps2) return std::nullopt;
  return frame.T_body_camera.linear() * *frame.accel_camera_mps2;
}

void EkfFusion::ChainVisual(const SensorFrame& frame,
                            const std::optional<Pose>& T_vomap_camera,
                            EkfMeasurements* measurements) {
  if (!config_.visual || !T_vomap_camera || !T_vomap_camera_last_) return;
  const Pose step = T_vomap_camera_last_->inverse() * *T_vomap_camera;
  T_map_camera_chain_ = T_map_camera_chain_ * step;
  chain_path_m_ += step.translation().norm();
  chain_turned_deg_ += Eigen::AngleAxisd(step.linear()).angle() * 180.0 / std::numbers::pi;
  measurements->T_map_body_visual = T_map_camera_chain_ * frame.T_body_camera.inverse();
  measurements->visual_path_m = chain_path_m_;
  measurements->visual_turned_deg = chain_turned_deg_;
}

Pose EkfFusion::Process(const SensorFrame& frame, const std::optional<Pose>& T_vomap_camera) {
  RGBDLAB_CHECK(!predicted_, "EkfFusion::Process after a Predict() without its Update()");
  EkfStepSummary step;
  if (!ekf_.initialized()) {
    // the first frame: at rest at the origin of the fusion map
    ekf_.Initialize(frame.stamp_ns, Pose::Identity());
  } else {
    // the wheels over the interval, the front end's pose, the accelerometer
    EkfMeasurements measurements;
    measurements.odometry_v_omega = OdometryOf(frame, NsToSeconds(frame.stamp_ns - stamp_last_ns_));
    ChainVisual(frame, T_vomap_camera, &measurements);
    measurements.accel_body_mps2 = AccelerometerOf(frame);
    step = ekf_.Step(frame.stamp_ns, measurements);
  }
  return Finish(frame, T_vomap_camera, step);
}

Pose EkfFusion::Predict(const SensorFrame& frame) {
  RGBDLAB_CHECK(!predicted_, "EkfFusion::Predict twice without Update()");
  EkfStepSummary step;
  if (!ekf_.initialized()) {
    ekf_.Initialize(frame.stamp_ns, Pose::Identity());
  } else {
    // the wheels and the prediction, then the accelerometer: all but vision
    step = ekf_.Propagate(frame.stamp_ns,
                          OdometryOf(frame, NsToSeconds(frame.stamp_ns - stamp_last_ns_)));
    if (const auto accel = AccelerometerOf(frame)) {
      step.accelerometer = ekf_.UpdateAccelerometer(*accel);
    }
  }
  predicted_ = step;
  return ekf_.T_map_body();
}

Pose EkfFusion::Update(const SensorFrame& frame, const std::optional<Pose>& T_vomap_camera) {
  RGBDLAB_CHECK(predicted_ && ekf_.stamp_ns() == frame.stamp_ns,
                "EkfFusion::Update needs Predict() of the same frame");
  EkfStepSummary step = *predicted_;
  predicted_.reset();
  if (records_.empty()) return Finish(frame, T_vomap_camera, step);  // the first frame
  EkfMeasurements measurements;
  ChainVisual(frame, T_vomap_camera, &measurements);
  if (measurements.T_map_body_visual) {
    step.visual = ekf_.UpdateVisualPose(*measurements.T_map_body_visual,
                                        measurements.visual_path_m,
                                        measurements.visual_turned_deg);
  }
  return Finish(frame, T_vomap_camera, step);
}

Pose EkfFusion::Finish(const SensorFrame& frame,
                       const std::optional<Pose>& T_vomap_camera,
                       const EkfStepSummary& step) {
  const Pose T_map_camera = ekf_.T_map_body() * frame.T_body_camera;
  // a measured frame after one that was not starts the chain at the filter's pose
  if (T_vomap_camera && !T_vomap_camera_last_) {
    T_map_camera_chain_ = T_map_camera;
    chain_path_m_ = 0.0;
    chain_turned_deg_ = 0.0;
  }
  T_vomap_camera_last_ = T_vomap_camera;
  T_odom_body_last_ = frame.T_odom_body;
  stamp_last_ns_ = frame.stamp_ns;
  records_.push_back({frame.stamp_ns, ekf_.state(), ekf_.covariance(), step});
  return T_map_camera;
}

}  // namespace rgbdlab::slam
