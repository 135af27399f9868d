#include "slam/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "core/check.hpp"
#include "slam/mapping/occupancy_map.hpp"

namespace rgbdlab::slam {

std::optional<std::string> PipelineConfig::Validate() const {
  if (type != "rgbd_icp" && type != "3dlm") {
    return "PipelineConfig::type must be \"rgbd_icp\" or \"3dlm\", got \"" + type + "\"";
  }
  if (auto e = rgbd_icp.Validate()) return "PipelineConfig::rgbd_icp: " + *e;
  if (auto e = mapper_3dlm.Validate()) return "PipelineConfig::mapper_3dlm: " + *e;
  if (auto e = backend.Validate()) return "PipelineConfig::backend: " + *e;
  if (auto e = fusion.Validate()) return "PipelineConfig::fusion: " + *e;
  if (auto e = dynamic.Validate()) return "PipelineConfig::dynamic: " + *e;
  // with a back end, the front end's motion is already the graph's odometry edges, and the
  // wheels the EKF's edges: neither may enter twice
  if (fusion.enabled && backend.enabled && fusion.visual) {
    return "PipelineConfig::fusion: visual must be false with the back end (the front end's "
           "motion is the graph's own odometry edge; the EKF's edge would count it twice)";
  }
  if (fusion.enabled && backend.enabled && backend.wheel_odometry) {
    return "PipelineConfig::backend: wheel_odometry must be false with fusion (the EKF's edges "
           "carry the wheels)";
  }
  return std::nullopt;
}

Pipeline::Pipeline(const PipelineConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (config_.type == "3dlm") {
    // with a back end, 3DLM keeps its clouds as keyframes, with the loop detector's features
    std::optional<FeatureAlignmentConfig> keyframe_features;
    if (config_.backend.enabled) keyframe_features = config_.backend.loops.features;
    mapper_3dlm_ = std::make_unique<Mapper3dlm>(config_.mapper_3dlm, keyframe_features);
  } else {
    rgbd_icp_ = std::make_unique<RgbdIcpOdometry>(config_.rgbd_icp);
  }
  if (config_.backend.enabled) backend_ = std::make_unique<GraphBackend>(config_.backend);
  if (config_.fusion.enabled) {
    fusion_ = std::make_unique<EkfFusion>(config_.fusion);
    fused_.parent_frame = "map";
  }
  if (config_.dynamic.enabled) dynamic_ = std::make_unique<DynamicStage>(config_.dynamic);
}

const Trajectory& Pipeline::front_end_trajectory() const {
  return mapper_3dlm_ ? mapper_3dlm_->trajectory() : rgbd_icp_->trajectory();
}

const std::vector<Keyframe>& Pipeline::keyframes() const {
  return mapper_3dlm_ ? mapper_3dlm_->keyframes() : rgbd_icp_->keyframes();
}

const std::vector<FramePose>& Pipeline::frames() const {
  return mapper_3dlm_ ? mapper_3dlm_->frames() : rgbd_icp_->frames();
}

Pipeline::~Pipeline() = default;

FrameStats Pipeline::Process(const SensorFrame& input) {
  const auto start = std::chrono::steady_clock::now();
  // dynamic objects: the frame dropped, or their pixels masked, before the front end sees it
  SensorFrame masked;
  bool is_masked = false;
  if (dynamic_) {
    DynamicRecord& record = dynamic_records_.emplace_back();
    if (!dynamic_->Apply(input, &record, &masked)) {
      FrameStats dropped;
      dropped.index = input.index;
      dropped.stamp_ns = input.stamp_ns;
      dropped.time_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      return dropped;
    }
    is_masked = !record.mask.empty();
  }
  const SensorFrame& frame = is_masked ? masked : input;
  const size_t placed = front_end_trajectory().size();
  FrameStats stats;
  if (mapper_3dlm_) {
    stats = Process3dlm(frame);
  } else {
    stats = rgbd_icp_->Process(frame);
    // the EKF with the front end's pose where it made one with its features
    if (fusion_) {
      std::optional<Pose> T_vomap_camera;
      if (stats.decision == FrameDecision::kAccepted &&
          stats.feature_inliers >= config_.fusion.visual_min_feature_inliers) {
        T_vomap_camera = rgbd_icp_->trajectory().T_parent_body.back();
      }
      fused_.Append(frame.stamp_ns, fusion_->Process(frame, T_vomap_camera));
    }
  }
  if (dynamic_ && front_end_trajectory().size() > placed) {
    dynamic_->Observe(input, front_end_trajectory().T_parent_body.back());
  }
  // a new keyframe goes to the back end, with the EKF's motion since the keyframe before
  if (backend_ && keyframes().size() > backend_->poses().size()) {
    const size_t tried = backend_->loops().size();
    backend_->AddKeyframe(keyframes(), FusionMotion(frame));
    stats.work.loop_candidates += static_cast<std::int64_t>(backend_->loops().size() - tried);
    for (size_t i = tried; i < backend_->loops().size(); ++i) {
      stats.loop_closures += backend_->loops()[i].accepted ? 1 : 0;
    }
  }
  stats.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

FrameStats Pipeline::Process3dlm(const SensorFrame& frame) {
  if (!fusion_) return mapper_3dlm_->Process(frame);
  // the EKF's prediction is the prior that 3DLM's ICP starts from; the fusion map's origin is
  // the first frame's prior in 3DLM's map
  if (!T_map3dlm_fusion_) T_map3dlm_fusion_ = mapper_3dlm_->SourceBodyPose(frame);
  const Pose T_fusion_body = fusion_->Predict(frame);
  const FrameStats stats = mapper_3dlm_->Process(frame, *T_map3dlm_fusion_ * T_fusion_body);
  // an accepted cloud's registered pose is the filter's visual pose (the first cloud's, its prior,
  // only starts the chain of EkfFusion)
  std::optional<Pose> T_vomap_camera;
  if (stats.decision == FrameDecision::kAccepted) {
    T_vomap_camera = mapper_3dlm_->trajectory().T_parent_body.back() *
                     TiltOffset(config_.mapper_3dlm.tilt_offset_deg).inverse();
  }
  fusion_->Update(frame, T_vomap_camera);
  return stats;
}

std::optional<KeyframeMotion> Pipeline::FusionMotion(const SensorFrame& frame) {
  if (!fusion_) return std::nullopt;
  RGBDLAB_CHECK(keyframes().back().stamp_ns == frame.stamp_ns,
                "Pipeline: a new keyframe is the frame just processed");
  std::optional<KeyframeMotion> motion;
  if (fusion_->ekf().clone()) {
    const EkfCameraMotion since = CameraMotionSinceClone(fusion_->ekf(), frame.T_body_camera);
    motion = KeyframeMotion{since.T_from_to, since.covariance};
  }
  fusion_->ClonePose();
  return motion;
}

Estimate Pipeline::Finish() {
  Estimate estimate;
  estimate.dynamic = dynamic_records_;
  // the EKF's pose is the estimate of the ekf_* pipelines; it is a prior of 3DLM and the back end
  if (fusion_ && rgbd_icp_ && !backend_) {
    estimate = FusedEstimate();
    estimate.dynamic = dynamic_records_;
    return estimate;
  }
  if (fusion_) estimate.fusion = fusion_->records();
  if (!backend_) {
    estimate.trajectory = front_end_trajectory();
    estimate.map = mapper_3dlm_ ? mapper_3dlm_->map().Export() : rgbd_icp_->map().Export();
    return estimate;
  }

  // every frame at its keyframe's optimised pose, the map rebuilt from the keyframes there
  backend_->Finish();
  const std::vector<Pose>& T_map_keyframes = backend_->poses();
  const std::vector<Keyframe>& keyframes = this->keyframes();
  estimate.has_backend = true;
  estimate.trajectory.parent_frame = "map";
  for (const FramePose& frame : frames()) {
    estimate.trajectory.Append(
        frame.stamp_ns,
        T_map_keyframes[static_cast<size_t>(frame.keyframe)] * frame.T_keyframe_camera);
  }
  VoxelMap map(mapper_3dlm_ ? config_.mapper_3dlm.map : config_.rgbd_icp.map);
  for (size_t k = 0; k < keyframes.size(); ++k) {
    map.Insert(keyframes[k].map_points, keyframes[k].map_colors, T_map_keyframes[k]);
  }
  estimate.map = map.Export();

  // the occupancy map: each keyframe's map points cast from its optimised camera pose
  std::vector<OccupancyScan> scans;
  scans.reserve(keyframes.size());
  for (size_t k = 0; k < keyframes.size(); ++k) {
    scans.push_back({keyframes[k].map_points, T_map_keyframes[k]});
  }
  estimate.occupancy_bt = BuildOccupancyMapBt(scans, config_.backend.occupancy);

  // the closures tried, between the frames their keyframes were
  for (const LoopClosure& loop : backend_->loops()) {
    const Keyframe& from = keyframes[static_cast<size_t>(loop.from)];
    const Keyframe& to = keyframes[static_cast<size_t>(loop.to)];
    estimate.loops.push_back({from.frame_index, to.frame_index, from.stamp_ns, to.stamp_ns, loop});
  }
  return estimate;
}

Estimate Pipeline::FusedEstimate() const {
  // the EKF's poses, and the map of the keyframes at the EKF's pose of their frame
  Estimate estimate;
  estimate.trajectory = fused_;
  estimate.fusion = fusion_->records();
  VoxelMap map(config_.rgbd_icp.map);
  for (const Keyframe& keyframe : rgbd_icp_->keyframes()) {
    const auto at =
        std::lower_bound(fused_.stamps_ns.begin(), fused_.stamps_ns.end(), keyframe.stamp_ns);
    const size_t i = static_cast<size_t>(at - fused_.stamps_ns.begin());
    map.Insert(keyframe.map_points, keyframe.map_colors, fused_.T_parent_body[i]);
  }
  estimate.map = map.Export();
  return estimate;
}

}  // namespace rgbdlab::slam
