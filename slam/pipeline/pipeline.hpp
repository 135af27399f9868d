#pragma once

/// A runnable SLAM pipeline composed from one config (KISS-ICP's pipeline shape): frames in,
/// per-frame stats out, and at the end the trajectory and the map.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/backend/graph_backend.hpp"
#include "slam/dynamic/dynamic_stage.hpp"
#include "slam/fusion/ekf_fusion.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/mapping/mapper_3dlm.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/odometry/rgbd_icp.hpp"

namespace rgbdlab::slam {

/// The whole pipeline in one YAML file (slam/configs/*.yaml). Only the section that `type` names
/// is used; both are validated, and both are written to RESULT/pipeline.yaml.
struct PipelineConfig {
  /// "rgbd_icp" (paper 000: feature guess + frame-to-frame ICP) or "3dlm" (paper 001: the
  /// localised mapper with its accept / reject / forced decision).
  std::string type = "rgbd_icp";
  RgbdIcpConfig rgbd_icp;        ///< Used when type is "rgbd_icp".
  Mapper3dlmConfig mapper_3dlm;  ///< Used when type is "3dlm".
  /// The pose graph with loop closure, when enabled: over rgbd_icp's keyframes (the rgbd_slam
  /// pipelines), or over the clouds that 3DLM puts into its map.
  BackendConfig backend;
  /// Paper 003's EKF, when enabled. Around rgbd_icp (the ekf_* pipelines) its pose is the
  /// estimate. Under 3DLM its prediction (wheels, accelerometer) is the prior that ICP starts
  /// from (3dlm_icp_ekf), and with `fusion.visual` the accepted registrations update it. With the
  /// back end its motion between keyframes is a graph edge beside the front end's (rgbd_slam_ekf;
  /// `fusion.visual` and `backend.wheel_odometry` must then be false, so that nothing counts
  /// twice).
  FusionConfig fusion;
  /// Paper 002's dynamic-object elimination before the front end, when enabled (the dyn_*
  /// pipelines): a person detector, then the frame dropped or the detected pixels masked.
  DynamicConfig dynamic;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(type));
    a->Visit(RGBDLAB_NVP(rgbd_icp));
    a->Visit(RGBDLAB_NVP(mapper_3dlm));
    a->Visit(RGBDLAB_NVP(backend));
    a->Visit(RGBDLAB_NVP(fusion));
    a->Visit(RGBDLAB_NVP(dynamic));
  }
};

/// A loop closure the back end tried, between the frames its two keyframes were.
struct LoopRecord {
  std::uint64_t from_index = 0;  ///< SensorFrame::index of the older keyframe.
  std::uint64_t to_index = 0;    ///< ... of the newer one.
  TimestampNs from_stamp_ns = 0;
  TimestampNs to_stamp_ns = 0;
  LoopClosure loop;  ///< The estimate (T_from_to: the newer camera in the older), fit, verdict.
};

/// What a finished run has estimated.
struct Estimate {
  /// Poses of the camera that SensorFrame::depth is expressed in (the camera of the dataset's
  /// groundtruth.txt), in the "map" frame; one per processed (not skipped) frame.
  Trajectory trajectory;
  MapCloud map;  ///< Voxel centroids in the map frame, with colours where the frames had RGB.
  /// The closures tried, with a back end (RESULT/loops.csv); empty without one.
  std::vector<LoopRecord> loops;
  bool has_backend = false;  ///< The pipeline ran a back end (loops.csv is written).
  /// With a back end: the occupancy map of the keyframes at their optimised poses, in OctoMap's
  /// binary .bt format (BuildOccupancyMapBt with BackendConfig::occupancy; RESULT/map.bt);
  /// empty without one.
  std::string occupancy_bt;
  /// With the EKF (as the estimate or as a prior): the filter after each frame
  /// (RESULT/covariance.csv); empty without it.
  std::vector<FusionRecord> fusion;
  /// With dynamic-object elimination: what it did to each input frame (RESULT/dynamic.csv);
  /// empty without it.
  std::vector<DynamicRecord> dynamic;
};

/// Runs the pipeline that a PipelineConfig names, one frame at a time.
class Pipeline {
 public:
  /// Validates every nested config. @throws std::exception if one is invalid.
  explicit Pipeline(const PipelineConfig& config);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Processes one frame; FrameStats::time_ms is the wall time of this call (steady clock).
  /// @throws std::exception on input the pipeline cannot use (3dlm: a frame without pose prior).
  FrameStats Process(const SensorFrame& frame);

  /// The trajectory and map so far. With the EKF, its poses, and the map from the keyframes at
  /// them. With a back end it first waits for a running optimisation
  /// and runs the last one (so the pipeline can go on afterwards, its graph optimised), then
  /// places every frame at its keyframe's optimised pose and rebuilds the map, and builds the
  /// occupancy map, from the keyframes there.
  Estimate Finish();

  const PipelineConfig& config() const { return config_; }

 private:
  PipelineConfig config_;
  // the EKF's trajectory and the map at its poses
  Estimate FusedEstimate() const;
  // 3DLM's step, from the EKF's predicted pose when there is an EKF
  FrameStats Process3dlm(const SensorFrame& frame);
  // with the EKF, at a new keyframe: the EKF's camera motion since the keyframe before (none for
  // the first), and the clone of its pose for the next
  std::optional<KeyframeMotion> FusionMotion(const SensorFrame& frame);
  // the front end's keyframes and frames (a back end's input)
  const std::vector<Keyframe>& keyframes() const;
  const std::vector<FramePose>& frames() const;

  std::unique_ptr<RgbdIcpOdometry> rgbd_icp_;  // set when type is "rgbd_icp"
  std::unique_ptr<Mapper3dlm> mapper_3dlm_;    // set when type is "3dlm"
  std::unique_ptr<GraphBackend> backend_;      // set when backend.enabled
  std::unique_ptr<EkfFusion> fusion_;          // set when fusion.enabled
  Trajectory fused_;                           // the EKF's camera poses, one per frame
  std::optional<Pose> T_map3dlm_fusion_;       // 3DLM: the fusion map's origin in 3DLM's map
  std::unique_ptr<DynamicStage> dynamic_;      // set when dynamic.enabled
  std::vector<DynamicRecord> dynamic_records_;
  // the front end's camera poses so far
  const Trajectory& front_end_trajectory() const;
};

}  // namespace rgbdlab::slam
