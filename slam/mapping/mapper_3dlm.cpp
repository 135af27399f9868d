#include "slam/mapping/mapper_3dlm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "core/io/trajectory_io.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/mapping/colorize.hpp"

namespace rgbdlab::slam {

namespace {

PointCloud TransformCloud(const PointCloud& cloud, const Pose& T_to_from) {
  PointCloud out;
  out.reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) out.push_back(T_to_from * p);
  return out;
}

std::string FrameName(const SensorFrame& frame) {
  return "frame " + std::to_string(frame.index) + " (t = " + io::FormatNsAsSeconds(frame.stamp_ns) +
         " s)";
}

}  // namespace

std::optional<std::string> Mapper3dlmConfig::Validate() const {
  if (auto e = depth_to_cloud.Validate()) return "Mapper3dlmConfig::depth_to_cloud: " + *e;
  if (auto e = filters.Validate()) return "Mapper3dlmConfig::filters: " + *e;
  if (!std::isfinite(tilt_offset_deg)) return "Mapper3dlmConfig::tilt_offset_deg must be finite";
  if (registration != "icp" && registration != "sac_ia_icp") {
    return "Mapper3dlmConfig::registration must be \"icp\" or \"sac_ia_icp\", got \"" +
           registration + "\"";
  }
  if (auto e = icp.Validate()) return "Mapper3dlmConfig::icp: " + *e;
  if (auto e = sac_ia.Validate()) return "Mapper3dlmConfig::sac_ia: " + *e;
  if (sac_ia_backend != "fast" && sac_ia_backend != "pcl") {
    return "Mapper3dlmConfig::sac_ia_backend must be \"fast\" or \"pcl\", got \"" + sac_ia_backend +
           "\"";
  }
  if (auto e = decision.Validate()) return "Mapper3dlmConfig::decision: " + *e;
  if (auto e = map.Validate()) return "Mapper3dlmConfig::map: " + *e;
  return std::nullopt;
}

Mapper3dlm::Mapper3dlm(const Mapper3dlmConfig& config,
                       std::optional<FeatureAlignmentConfig> keyframe_features)
    : config_(config),
      decision_rule_(config.decision),
      map_(config.map),
      keyframe_features_(std::move(keyframe_features)) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (keyframe_features_) {
    if (const auto error = keyframe_features_->Validate()) {
      throw std::invalid_argument("Mapper3dlm keyframe features: " + *error);
    }
  }
  trajectory_.parent_frame = "map";
}

Pose TiltOffset(double tilt_offset_deg) {
  const double omega_rad = tilt_offset_deg * std::numbers::pi / 180.0;
  return Pose(Eigen::AngleAxisd(omega_rad, Eigen::Vector3d::UnitX()));
}

Pose Mapper3dlm::SourceBodyPose(const SensorFrame& frame) {
  // the source is fixed by the first frame: localizer, else odometry
  if (prior_source_ == PriorSource::kUnknown) {
    if (frame.T_map_body_localizer) {
      prior_source_ = PriorSource::kLocalizer;
    } else if (frame.T_odom_body) {
      prior_source_ = PriorSource::kOdometry;
    } else {
      throw std::runtime_error(FrameName(frame) +
                               " has neither a localizer nor an odometry pose; the 3dlm pipeline "
                               "needs a pose prior (localizer.txt or odometry.txt in the dataset)");
    }
  }
  const std::optional<Pose>& T_map_body =
      prior_source_ == PriorSource::kLocalizer ? frame.T_map_body_localizer : frame.T_odom_body;
  if (!T_map_body) {
    throw std::runtime_error(
        FrameName(frame) + " has no " +
        (prior_source_ == PriorSource::kLocalizer ? "localizer" : "odometry") +
        " pose, which the run's first frame had; the 3dlm pipeline needs one for every frame");
  }
  return *T_map_body;
}

Pose Mapper3dlm::PriorPose(const SensorFrame& frame, const Pose& T_map_body) const {
  // T_K^G = T_R^G T_K^R T_offset (3DLM Figures 4.10 and 4.11)
  return T_map_body * frame.T_body_camera * TiltOffset(config_.tilt_offset_deg);
}

IcpResult Mapper3dlm::Register(const PointCloud& cloud_map, WorkCounts* work) {
  const auto searched = [&](const IcpResult& icp) {
    work->searched_pairs +=
        static_cast<std::int64_t>(cloud_map.size()) * std::max(icp.iterations, 0);
  };
  // the target's search structures and features serve every registration until the next cloud
  // enters the map
  const IcpTarget* fast_target = nullptr;
  if (config_.icp.backend == "fast") {
    if (!target_icp_) target_icp_.emplace(last_included_map_, config_.icp.fast());
    fast_target = &*target_icp_;
  }
  // ICP from the prior (3DLM 4.2.3)
  const IcpResult icp =
      fast_target != nullptr
          ? AlignIcpFast(cloud_map, *fast_target, Pose::Identity(), config_.icp.fast())
          : AlignIcp(cloud_map, last_included_map_, Pose::Identity(), config_.icp);
  searched(icp);
  if (config_.registration != "sac_ia_icp" || decision_rule_.IsAcceptable(icp.fitness)) return icp;
  // a second guess from SAC-IA on FPFH features, refined by ICP (3DLM 4.2.4); the work: normals
  // and FPFH of each feature point (the target's too where they are made again), each SAC-IA
  // hypothesis scored on the source features, the refinement's pairs
  const bool target_features_made = config_.sac_ia_backend == "pcl" || !target_features_;
  SacIaResult sac_ia;
  if (config_.sac_ia_backend == "pcl") {
    sac_ia = AlignSacIaIcp(cloud_map, last_included_map_, Pose::Identity(), config_.sac_ia);
  } else {
    if (!target_features_) {
      target_features_ = ComputeFpfhCloud(last_included_map_, FpfhConfigOf(config_.sac_ia));
    }
    sac_ia = AlignSacIaIcpFast(
        cloud_map, last_included_map_, *target_features_, config_.sac_ia, config_.icp, fast_target);
  }
  const std::int64_t source_features = std::max(sac_ia.source_features, 0);
  const std::int64_t target_features =
      target_features_made ? std::max(sac_ia.target_features, 0) : 0;
  work->neighbour_searches += 2 * (source_features + target_features);
  work->searched_pairs += source_features * config_.sac_ia.max_iterations;
  searched(sac_ia.icp);
  return sac_ia.icp;
}

void Mapper3dlm::AddKeyframe(const SensorFrame& frame,
                             const PointCloud& filtered,
                             std::vector<Rgb8> colors,
                             const Pose& T_map_camera) {
  Keyframe keyframe;
  keyframe.frame_index = frame.index;
  keyframe.stamp_ns = frame.stamp_ns;
  keyframe.T_map_camera = T_map_camera;
  if (!keyframes_.empty()) {
    keyframe.T_previous_keyframe = keyframes_.back().T_map_camera.inverse() * T_map_camera;
  }
  if (!frame.rgb.empty()) keyframe.features = DetectFeatures(frame, *keyframe_features_);
  if (frame.T_odom_body) keyframe.T_odom_camera = *frame.T_odom_body * frame.T_body_camera;
  keyframe.cloud = filtered;
  keyframe.map_points = filtered;
  keyframe.map_colors = std::move(colors);
  keyframes_.push_back(std::move(keyframe));
}

FrameStats Mapper3dlm::Process(const SensorFrame& frame,
                               const std::optional<Pose>& T_map_body_prior) {
  FrameStats stats;
  stats.index = frame.index;
  stats.stamp_ns = frame.stamp_ns;

  // pose prior from the localizer (3DLM 4.2.2), or the caller's
  const Pose T_map_camera_prior =
      PriorPose(frame, T_map_body_prior ? *T_map_body_prior : SourceBodyPose(frame));

  // filter the camera-frame cloud (3DLM 4.1)
  const PointCloud points = DepthToCloud(frame, config_.depth_to_cloud);
  const PointCloud filtered = ApplyFilterChain(points, config_.filters, frame.index, &stats.work);
  const std::int64_t stride = config_.depth_to_cloud.pixel_stride;
  stats.work.pixels += ((frame.intrinsics.width + stride - 1) / stride) *
                       ((frame.intrinsics.height + stride - 1) / stride);
  stats.points_in = static_cast<int>(points.size());
  stats.points_used = static_cast<int>(filtered.size());
  if (filtered.empty()) return stats;  // skipped: nothing to register or map

  // move it to the map frame with the prior
  const PointCloud cloud_map = TransformCloud(filtered, T_map_camera_prior);

  // the first cloud starts the map (3DLM 4.2.1); later ones are registered and decided on
  Pose T_corrected_prior = Pose::Identity();
  if (last_included_map_.empty()) {
    stats.decision = FrameDecision::kAccepted;
  } else {
    const IcpResult registration = Register(cloud_map, &stats.work);
    stats.fitness = registration.fitness;
    stats.iterations = registration.iterations;
    stats.decision = decision_rule_.Decide(registration.fitness);
    if (stats.decision == FrameDecision::kAccepted) {
      T_corrected_prior = registration.T_target_source;
    }
  }
  const Pose T_map_camera = T_corrected_prior * T_map_camera_prior;
  trajectory_.Append(frame.stamp_ns, T_map_camera);
  if (stats.decision != FrameDecision::kRejected) {
    // insert (forced clouds at their prior pose); the map stays voxelized (3DLM "Final Process")
    std::vector<Rgb8> colors = ColorsFromImage(filtered, frame);
    map_.Insert(filtered, colors, T_map_camera);
    stats.work.map_points += static_cast<std::int64_t>(filtered.size());
    if (keyframe_features_) {
      AddKeyframe(frame, filtered, std::move(colors), T_map_camera);
      if (keyframes_.back().features) {
        stats.work.keypoints +=
            static_cast<std::int64_t>(keyframes_.back().features->points.size());
      }
    }
    // the included cloud is the next target (3DLM "Prepare next iteration")
    last_included_map_ = TransformCloud(filtered, T_map_camera);
    target_features_.reset();
    target_icp_.reset();
  }
  // for a back end: the frame relative to the last cloud that entered the map
  if (keyframe_features_) {
    const Keyframe& keyframe = keyframes_.back();
    frames_.push_back({frame.stamp_ns,
                       static_cast<int>(keyframes_.size()) - 1,
                       keyframe.T_map_camera.inverse() * T_map_camera});
  }
  return stats;
}

}  // namespace rgbdlab::slam
