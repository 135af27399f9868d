#include "slam/odometry/rgbd_icp.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <tbb/parallel_invoke.h>

#include "core/random.hpp"
#include "slam/mapping/colorize.hpp"

namespace rgbdlab::slam {
namespace {

// the depth pixels DepthToCloud reads at `stride`
std::int64_t PixelsRead(const SensorFrame& frame, int stride) {
  const std::int64_t columns = (frame.intrinsics.width + stride - 1) / stride;
  const std::int64_t rows = (frame.intrinsics.height + stride - 1) / stride;
  return columns * rows;
}

}  // namespace

std::optional<std::string> RgbdIcpConfig::Validate() const {
  if (auto e = depth_to_cloud.Validate()) return "RgbdIcpConfig::depth_to_cloud: " + *e;
  if (input_filter != "none" && input_filter != "random" && input_filter != "bionic") {
    return "RgbdIcpConfig::input_filter must be \"none\", \"random\" or \"bionic\", got \"" +
           input_filter + "\"";
  }
  if (auto e = stadia.Validate()) return "RgbdIcpConfig::stadia: " + *e;
  if (auto e = random.Validate()) return "RgbdIcpConfig::random: " + *e;
  if (auto e = bionic.Validate()) return "RgbdIcpConfig::bionic: " + *e;
  if (auto e = features.Validate()) return "RgbdIcpConfig::features: " + *e;
  if (auto e = icp.Validate()) return "RgbdIcpConfig::icp: " + *e;
  if (icp.association == "projective" && icp.backend != "fast") {
    return "RgbdIcpConfig::icp: projective association needs backend \"fast\"";
  }
  if (icp.association == "projective" && depth_to_cloud.pixel_stride != 1) {
    return "RgbdIcpConfig::depth_to_cloud: projective association needs pixel_stride 1 (the "
           "target is the whole organised frame)";
  }
  if (auto e = target_normals.Validate()) return "RgbdIcpConfig::target_normals: " + *e;
  if (auto e = alignment.Validate()) return "RgbdIcpConfig::alignment: " + *e;
  if (!(motion_prior_translation_m > 0.0)) {
    return "RgbdIcpConfig::motion_prior_translation_m must be > 0";
  }
  if (!(motion_prior_rotation_deg > 0.0)) {
    return "RgbdIcpConfig::motion_prior_rotation_deg must be > 0";
  }
  if (!(keyframe_translation_m >= 0.0)) return "RgbdIcpConfig::keyframe_translation_m must be >= 0";
  if (!(keyframe_rotation_deg >= 0.0)) return "RgbdIcpConfig::keyframe_rotation_deg must be >= 0";
  if (!(keyframe_min_inlier_ratio >= 0.0 && keyframe_min_inlier_ratio <= 1.0)) {
    return "RgbdIcpConfig::keyframe_min_inlier_ratio must be in [0, 1]";
  }
  if (map_pixel_stride < 1) return "RgbdIcpConfig::map_pixel_stride must be >= 1";
  if (auto e = map.Validate()) return "RgbdIcpConfig::map: " + *e;
  return std::nullopt;
}

IcpStageConfig RgbdIcpConfig::DefaultIcp() {
  IcpStageConfig icp;
  icp.backend = "fast";
  icp.metric = "point_to_plane";
  icp.association = "projective";
  icp.projective_window_px = 0;
  icp.icp.max_correspondence_m = 0.05;
  return icp;
}

RgbdIcpOdometry::RgbdIcpOdometry(const RgbdIcpConfig& config) : config_(config), map_(config.map) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  trajectory_.parent_frame = "map";
}

PointCloud RgbdIcpOdometry::FilterInput(const PointCloud& points,
                                        std::uint64_t frame_index,
                                        WorkCounts* work) const {
  if (config_.stadia_enabled) work->filter_points += static_cast<std::int64_t>(points.size());
  const PointCloud in_range = config_.stadia_enabled ? PassThrough(points, config_.stadia) : points;
  if (config_.input_filter != "none") {
    work->filter_points += static_cast<std::int64_t>(in_range.size());
  }
  if (config_.input_filter == "random") {
    RandomSamplingConfig random = config_.random;
    random.seed = DeriveSeed(config_.random.seed, frame_index);
    return RandomSample(in_range, random);
  }
  if (config_.input_filter == "bionic") {
    BionicFilterConfig bionic = config_.bionic;
    bionic.seed = DeriveSeed(config_.bionic.seed, frame_index);
    return BionicDepthFilter(in_range, bionic);
  }
  return in_range;
}

bool RgbdIcpOdometry::NeedsKeyframe(const Pose& T_keyframe_camera, double inlier_ratio) const {
  const double angle_deg =
      Eigen::AngleAxisd(T_keyframe_camera.linear()).angle() * 180.0 / std::numbers::pi;
  return T_keyframe_camera.translation().norm() >= config_.keyframe_translation_m ||
         angle_deg >= config_.keyframe_rotation_deg ||
         (projective() && inlier_ratio < config_.keyframe_min_inlier_ratio);
}

void RgbdIcpOdometry::AddKeyframe(const SensorFrame& frame,
                                  const PointCloud& points,
                                  PointCloud cloud,
                                  std::optional<FeatureSet> features,
                                  const Pose& T_previous_keyframe,
                                  const Eigen::Matrix<double, 6, 6>& information,
                                  WorkCounts* work) {
  Keyframe keyframe;
  keyframe.frame_index = frame.index;
  keyframe.stamp_ns = frame.stamp_ns;
  keyframe.T_map_camera =
      keyframes_.empty() ? Pose::Identity() : keyframes_.back().T_map_camera * T_previous_keyframe;
  keyframe.T_previous_keyframe = T_previous_keyframe;
  keyframe.information = information;
  keyframe.features = std::move(features);
  if (frame.T_odom_body) keyframe.T_odom_camera = *frame.T_odom_body * frame.T_body_camera;

  // the frames after it are aligned to its organised cloud (projective association)
  if (projective()) {
    DepthToOrganizedCloud(frame, config_.depth_to_cloud, config_.target_normals, &organized_);
    work->pixels += static_cast<std::int64_t>(frame.intrinsics.width) * frame.intrinsics.height;
    target_.emplace(organized_, frame.intrinsics, config_.icp.fast());
  }

  // into the voxel map (paper 000 II.A step 5) with every map_pixel_stride-th pixel: the 2 cm
  // voxels still get several points each
  if (config_.map_pixel_stride == 1) {
    keyframe.map_points = points;
  } else {
    DepthToCloudConfig sparse = config_.depth_to_cloud;
    sparse.pixel_stride = config_.depth_to_cloud.pixel_stride * config_.map_pixel_stride;
    keyframe.map_points = DepthToCloud(frame, sparse);
    work->pixels += PixelsRead(frame, sparse.pixel_stride);
  }
  work->map_points += static_cast<std::int64_t>(keyframe.map_points.size());
  keyframe.map_colors = ColorsFromImage(keyframe.map_points, frame);
  map_.Insert(keyframe.map_points, keyframe.map_colors, keyframe.T_map_camera);
  keyframe.cloud = std::move(cloud);
  keyframes_.push_back(std::move(keyframe));
  T_keyframe_last_ = Pose::Identity();
}

namespace {

// the motion T continued at the same velocity for `factor` times as long (its rotation angle
// and translation scaled): the constant-velocity prediction across frames that were skipped or
// rejected
Pose ScaledMotion(const Pose& T, double factor) {
  const Eigen::AngleAxisd rotation(T.linear());
  Pose scaled = Pose::Identity();
  scaled.linear() = Eigen::AngleAxisd(rotation.angle() * factor, rotation.axis()).matrix();
  scaled.translation() = factor * T.translation();
  return scaled;
}

}  // namespace

Pose RgbdIcpOdometry::Predict(TimestampNs stamp_ns) const {
  // the last motion, continued over the time since the last accepted frame
  const double factor = last_delta_ns_ > 0 ? static_cast<double>(stamp_ns - last_stamp_ns_) /
                                                 static_cast<double>(last_delta_ns_)
                                           : 1.0;
  return T_keyframe_last_ * ScaledMotion(T_last_delta_, factor);
}

void RgbdIcpOdometry::UpdateMotion(const Pose& T_keyframe_camera, TimestampNs stamp_ns) {
  T_last_delta_ = T_keyframe_last_.inverse() * T_keyframe_camera;
  T_keyframe_last_ = T_keyframe_camera;
  last_delta_ns_ = stamp_ns - last_stamp_ns_;
  last_stamp_ns_ = stamp_ns;
}

RgbdIcpOdometry::Alignment RgbdIcpOdometry::AlignToKeyframe(
    const PointCloud& cloud,
    const std::optional<FeatureAlignmentResult>& features,
    const Pose& predicted) const {
  const bool features_hold = features && features->success;
  const Pose guess = features_hold ? features->T_target_source : predicted;
  Alignment out;
  if (!projective()) {
    const IcpResult icp = AlignIcp(cloud, keyframes_.back().cloud, guess, config_.icp);
    out.aligned = icp.termination != IcpTermination::kNotRun &&
                  icp.termination != IcpTermination::kTooFewCorrespondences;
    out.fitness = icp.fitness;
    out.iterations = icp.iterations;
    out.T_keyframe_camera = out.aligned ? icp.T_target_source : predicted;
    out.work.searched_pairs = static_cast<std::int64_t>(cloud.size()) * std::max(icp.iterations, 0);
    return out;
  }

  // the feature inliers join the objective (RGBD-ICP), weighted by their noise, beside the
  // prediction as a weak prior
  PosePrior prior;
  prior.T_target_source = predicted;
  const double sigma_rotation_rad = config_.motion_prior_rotation_deg * std::numbers::pi / 180.0;
  prior.information.diagonal() << Eigen::Vector3d::Constant(
      1.0 / (sigma_rotation_rad * sigma_rotation_rad)),
      Eigen::Vector3d::Constant(
          1.0 / (config_.motion_prior_translation_m * config_.motion_prior_translation_m));
  RgbdAlignmentResult dense = AlignRgbd(cloud,
                                        *target_,
                                        guess,
                                        config_.alignment,
                                        features_hold ? &features->inlier_source : nullptr,
                                        features_hold ? &features->inlier_target : nullptr,
                                        &prior);
  out.work.projective_pairs += dense.pairs_tried;
  // a feature guess that leaves the cloud without pairs was a wrong consensus: the prediction
  // alone, then
  if (!dense.message.empty() && features_hold) {
    dense = AlignRgbd(cloud, *target_, predicted, config_.alignment, nullptr, nullptr, &prior);
    out.work.projective_pairs += dense.pairs_tried;
  }
  out.aligned = dense.iterations > 0 && dense.message.empty();
  out.fitness = dense.rmse_m >= 0.0 ? dense.rmse_m * dense.rmse_m : -1.0;
  out.iterations = dense.iterations;
  out.T_keyframe_camera = out.aligned ? dense.T_target_source : predicted;
  if (out.aligned) {
    out.information = dense.information;
    out.inlier_ratio = dense.inlier_ratio;
  }
  return out;
}

FrameStats RgbdIcpOdometry::Process(const SensorFrame& frame) {
  FrameStats stats;
  stats.index = frame.index;
  stats.stamp_ns = frame.stamp_ns;

  // preprocess, beside the features and their match to the keyframe's (paper 000 II.A steps
  // 1-2): depth image -> camera-frame points; the ICP input is the stadia range, thinned (paper
  // 000 Fig. 6-8)
  PointCloud points;
  PointCloud cloud;
  std::optional<FeatureSet> frame_features;
  std::optional<FeatureAlignmentResult> features;
  const bool use_features = config_.features_enabled && !frame.rgb.empty();
  const Keyframe* keyframe = keyframes_.empty() ? nullptr : &keyframes_.back();
  tbb::parallel_invoke(
      [&] {
        if (!use_features) return;
        frame_features = DetectFeatures(frame, config_.features);
        if (keyframe != nullptr && keyframe->features) {
          features = AlignFeatures(*frame_features, *keyframe->features, config_.features);
        }
      },
      [&] {
        points = DepthToCloud(frame, config_.depth_to_cloud);
        cloud = FilterInput(points, frame.index, &stats.work);
      });
  stats.work.pixels += PixelsRead(frame, config_.depth_to_cloud.pixel_stride);
  if (frame_features) {
    stats.work.keypoints += static_cast<std::int64_t>(frame_features->points.size());
  }
  if (features) {
    stats.work.descriptor_comparisons +=
        static_cast<std::int64_t>(std::max(features->keypoints_source, 0)) *
        std::max(features->keypoints_target, 0);
    if (features->matches >= 3) {
      stats.work.ransac_tests +=
          static_cast<std::int64_t>(features->matches) * config_.features.ransac_iterations;
    }
  }
  stats.points_in = static_cast<int>(points.size());
  stats.points_used = static_cast<int>(cloud.size());
  if (features) stats.feature_inliers = features->inliers;
  // skipped: nothing to align (the wall too near for the stadia range); the features still
  // carry the motion model across, so that the frame after the gap is predicted well
  if (cloud.empty()) {
    if (features && features->success) UpdateMotion(features->T_target_source, frame.stamp_ns);
    return stats;
  }

  // the first frame is the map origin and the first keyframe
  if (keyframe == nullptr) {
    stats.decision = FrameDecision::kAccepted;
    AddKeyframe(frame,
                points,
                std::move(cloud),
                std::move(frame_features),
                Pose::Identity(),
                Eigen::Matrix<double, 6, 6>::Zero(),
                &stats.work);
    frames_.push_back({frame.stamp_ns, 0, Pose::Identity()});
    trajectory_.Append(frame.stamp_ns, Pose::Identity());
    last_stamp_ns_ = frame.stamp_ns;
    return stats;
  }

  // ICP against the keyframe (paper 000 II.A step 3) from the ORB + RANSAC guess (steps 1-2),
  // else from the constant-velocity prediction
  const Alignment alignment = AlignToKeyframe(cloud, features, Predict(frame.stamp_ns));
  stats.fitness = alignment.fitness;
  stats.iterations = alignment.iterations;
  stats.work += alignment.work;
  stats.decision = alignment.aligned ? FrameDecision::kAccepted : FrameDecision::kRejected;

  // the pose in its keyframe; a rejected frame keeps the prediction and the keyframe stays
  const int keyframe_id = static_cast<int>(keyframes_.size()) - 1;
  frames_.push_back({frame.stamp_ns, keyframe_id, alignment.T_keyframe_camera});
  trajectory_.Append(frame.stamp_ns, keyframes_.back().T_map_camera * alignment.T_keyframe_camera);
  if (!alignment.aligned) return stats;
  UpdateMotion(alignment.T_keyframe_camera, frame.stamp_ns);

  // far enough, or overlapping too little: the next keyframe (paper 000 II.A step 5)
  if (NeedsKeyframe(alignment.T_keyframe_camera, alignment.inlier_ratio)) {
    AddKeyframe(frame,
                points,
                std::move(cloud),
                std::move(frame_features),
                alignment.T_keyframe_camera,
                alignment.information,
                &stats.work);
    frames_.back() = {frame.stamp_ns, keyframe_id + 1, Pose::Identity()};
  }
  return stats;
}

}  // namespace rgbdlab::slam
