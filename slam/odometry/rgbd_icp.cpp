#include "slam/odometry/rgbd_icp.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <tbb/parallel_invoke.h>

#include "core/random.hpp"
#include "slam/mapping/colorize.hpp"

namespace rgbdlab::slam {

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
  if (!(feature_weight >= 0.0 && feature_weight < 1.0)) {
    return "RgbdIcpConfig::feature_weight must be in [0, 1)";
  }
  if (!(keyframe_translation_m >= 0.0)) return "RgbdIcpConfig::keyframe_translation_m must be >= 0";
  if (!(keyframe_rotation_deg >= 0.0)) return "RgbdIcpConfig::keyframe_rotation_deg must be >= 0";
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

PointCloud RgbdIcpOdometry::FilterInput(const PointCloud& points, std::uint64_t frame_index) const {
  const PointCloud in_range = config_.stadia_enabled ? PassThrough(points, config_.stadia) : points;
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

void RgbdIcpOdometry::MaybeAddKeyframe(const SensorFrame& frame,
                                       const PointCloud& points,
                                       const Pose& T_map_camera) {
  if (T_map_keyframe_) {
    const Pose T_keyframe_camera = T_map_keyframe_->inverse() * T_map_camera;
    const double angle_deg =
        Eigen::AngleAxisd(T_keyframe_camera.linear()).angle() * 180.0 / std::numbers::pi;
    if (T_keyframe_camera.translation().norm() < config_.keyframe_translation_m &&
        angle_deg < config_.keyframe_rotation_deg) {
      return;
    }
  }
  // every map_pixel_stride-th pixel: the 2 cm voxels still get several points each
  PointCloud map_points;
  if (config_.map_pixel_stride == 1) {
    map_points = points;
  } else {
    DepthToCloudConfig sparse = config_.depth_to_cloud;
    sparse.pixel_stride = config_.depth_to_cloud.pixel_stride * config_.map_pixel_stride;
    map_points = DepthToCloud(frame, sparse);
  }
  map_.Insert(map_points, ColorsFromImage(map_points, frame), T_map_camera);
  T_map_keyframe_ = T_map_camera;
}

FrameStats RgbdIcpOdometry::Process(const SensorFrame& frame) {
  FrameStats stats;
  stats.index = frame.index;
  stats.stamp_ns = frame.stamp_ns;

  // preprocess, beside the features and their match to the reference's (paper 000 II.A steps
  // 1-2): depth image -> camera-frame points; the ICP input is the stadia range, thinned (paper
  // 000 Fig. 6-8); the organised target this frame will be when it is the reference
  PointCloud points;
  PointCloud cloud;
  Reference next;
  std::optional<FeatureAlignmentResult> features;
  const bool use_features = config_.features_enabled && !frame.rgb.empty();
  tbb::parallel_invoke(
      [&] {
        if (!use_features) return;
        next.features = DetectFeatures(frame, config_.features);
        if (reference_ && reference_->features) {
          features = AlignFeatures(*next.features, *reference_->features, config_.features);
        }
      },
      [&] {
        points = DepthToCloud(frame, config_.depth_to_cloud);
        cloud = FilterInput(points, frame.index);
        if (projective() && !cloud.empty()) {
          DepthToOrganizedCloud(frame, config_.depth_to_cloud, config_.target_normals, &organized_);
          next.target.emplace(organized_, frame.intrinsics, config_.icp.fast());
        }
      });
  stats.points_in = static_cast<int>(points.size());
  stats.points_used = static_cast<int>(cloud.size());
  if (cloud.empty()) return stats;  // skipped: nothing to align

  // the first frame is the map origin
  if (!reference_) {
    stats.decision = FrameDecision::kAccepted;
    trajectory_.Append(frame.stamp_ns, Pose::Identity());
    MaybeAddKeyframe(frame, points, Pose::Identity());
    next.cloud = std::move(cloud);
    reference_ = std::move(next);
    return stats;
  }

  // initial guess: ORB features + RANSAC, else the last motion (paper 000 II.A steps 1-2)
  Pose guess = T_last_delta_;
  FixedPairs feature_pairs;
  if (features && features->success) {
    guess = features->T_target_source;
    feature_pairs = {std::move(features->inlier_source),
                     std::move(features->inlier_target),
                     config_.feature_weight};
  }

  // frame-to-frame ICP from the guess (paper 000 II.A step 3), with the feature inliers in its
  // objective (RGBD-ICP) where the ICP is ours and point-to-plane
  const bool with_features = config_.feature_weight > 0.0 && config_.icp.backend == "fast" &&
                             config_.icp.metric == "point_to_plane";
  const IcpResult icp = projective() ? AlignIcpFast(cloud,
                                                    *reference_->target,
                                                    guess,
                                                    config_.icp.fast(),
                                                    with_features ? &feature_pairs : nullptr)
                                     : AlignIcp(cloud, reference_->cloud, guess, config_.icp);
  stats.fitness = icp.fitness;
  stats.iterations = icp.iterations;
  const bool aligned = icp.termination != IcpTermination::kNotRun &&
                       icp.termination != IcpTermination::kTooFewCorrespondences;
  stats.decision = aligned ? FrameDecision::kAccepted : FrameDecision::kRejected;

  // chain the pose; a rejected frame keeps its guess and the reference stays
  const Pose T_reference_camera = aligned ? icp.T_target_source : guess;
  const Pose T_map_camera = reference_->T_map_camera * T_reference_camera;
  trajectory_.Append(frame.stamp_ns, T_map_camera);
  if (!aligned) return stats;

  // keyframes into the voxel map (paper 000 II.A step 5); this frame is the next reference
  MaybeAddKeyframe(frame, points, T_map_camera);
  T_last_delta_ = T_reference_camera;
  next.cloud = std::move(cloud);
  next.T_map_camera = T_map_camera;
  reference_ = std::move(next);
  return stats;
}

}  // namespace rgbdlab::slam
