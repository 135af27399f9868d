#include "slam/fusion/ekf_fusion.hpp"

#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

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

Pose EkfFusion::Process(const SensorFrame& frame, const std::optional<Pose>& T_vomap_camera) {
  const Pose& T_body_camera = frame.T_body_camera;
  EkfStepSummary step;
  if (!ekf_.initialized()) {
    // the first frame: at rest at the origin of the fusion map
    ekf_.Initialize(frame.stamp_ns, Pose::Identity());
  } else {
    EkfMeasurements measurements;
    const double T_s = NsToSeconds(frame.stamp_ns - stamp_last_ns_);
    // wheel odometry over the interval, where both ends have it
    if (config_.wheel_odometry && frame.T_odom_body && T_odom_body_last_ && T_s > 0.0) {
      measurements.odometry_v_omega =
          VelocityFromOdometry(*T_odom_body_last_, *frame.T_odom_body, T_s);
    }
    // the front end's motion since the frame before, chained on the visual measurement there
    if (config_.visual && T_vomap_camera && T_vomap_camera_last_) {
      const Pose step = T_vomap_camera_last_->inverse() * *T_vomap_camera;
      T_map_camera_chain_ = T_map_camera_chain_ * step;
      chain_path_m_ += step.translation().norm();
      chain_turned_deg_ += Eigen::AngleAxisd(step.linear()).angle() * 180.0 / std::numbers::pi;
      measurements.T_map_body_visual = T_map_camera_chain_ * T_body_camera.inverse();
      measurements.visual_path_m = chain_path_m_;
      measurements.visual_turned_deg = chain_turned_deg_;
    }
    // the accelerometer in body axes
    if (config_.accelerometer && frame.accel_camera_mps2) {
      measurements.accel_body_mps2 = T_body_camera.linear() * *frame.accel_camera_mps2;
    }
    step = ekf_.Step(frame.stamp_ns, measurements);
  }
  const Pose T_map_camera = ekf_.T_map_body() * T_body_camera;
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
