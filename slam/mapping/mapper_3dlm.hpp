#pragma once

/// The 3DLM mapper (paper 001, chapter 4): localizer-posed clouds, registered to the last cloud
/// that entered the map, accepted, rejected or forced in.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/mapping/decision_rule.hpp"
#include "slam/mapping/filter_chain.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/mapping/icp_stage.hpp"
#include "slam/mapping/keyframe.hpp"
#include "slam/mapping/sac_ia_stage.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"

namespace rgbdlab::slam {

/// Parameters of Mapper3dlm.
struct Mapper3dlmConfig {
  DepthToCloudConfig depth_to_cloud;  ///< Back-projection (0.2..8 m; the pass-through gates z).
  FilterChainConfig filters;          ///< 3DLM 4.1, Table B.1.
  /// omega_k of T_offset: a rotation about the camera x axis that corrects a tilted Kinect
  /// [deg] (3DLM Figure 4.11). 0 when T_body_camera is already right. @pre finite.
  double tilt_offset_deg = 0.0;
  /// "icp": ICP alone (3DLM 4.2.3); "sac_ia_icp": ICP, then SAC-IA + ICP when ICP alone is not
  /// acceptable (3DLM 4.2.4).
  std::string registration = "icp";
  /// 3DLM Table B.4's gates and stopping rules, on rgbdlab's fast backend with PCL's
  /// point-to-point metric (the same correspondences, stopping rules and fitness as "pcl").
  IcpStageConfig icp{.backend = "fast", .icp = {}, .metric = "point_to_point"};
  SacIaConfig sac_ia;  ///< 3DLM Tables B.2 to B.4.
  /// "fast": AlignSacIaIcpFast() (PCL's features and SAC-IA algorithm, rgbdlab's search, the
  /// refining ICP on the `icp` backend with sac_ia.icp's gates); "pcl": AlignSacIaIcp() (all PCL).
  std::string sac_ia_backend = "fast";
  DecisionRuleConfig decision;  ///< fitness < 0.01, forced after 3 rejections (3DLM 4.2.5).
  VoxelMapConfig map;           ///< The map's 2 cm voxels (3DLM 4.2.5, "Final Process").

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(depth_to_cloud));
    a->Visit(RGBDLAB_NVP(filters));
    a->Visit(RGBDLAB_NVP(tilt_offset_deg));
    a->Visit(RGBDLAB_NVP(registration));
    a->Visit(RGBDLAB_NVP(icp));
    a->Visit(RGBDLAB_NVP(sac_ia));
    a->Visit(RGBDLAB_NVP(sac_ia_backend));
    a->Visit(RGBDLAB_NVP(decision));
    a->Visit(RGBDLAB_NVP(map));
  }
};

/// T_offset of 3DLM Figure 4.11: a rotation of `tilt_offset_deg` about the camera's x axis.
Pose TiltOffset(double tilt_offset_deg);

/// 3DLM's offline map reconstruction, one cloud at a time (3DLM Figure 4.3).
///
/// Each frame's cloud is filtered in the camera frame, moved to the map frame with its pose prior
/// T_map_camera = T_map_body * T_body_camera * T_offset (3DLM's T_K^G = T_R^G T_K^R), registered
/// with ICP to the last cloud that entered the map, and decided on by DecisionRule: accepted
/// clouds enter as registered, forced ones at their prior pose, rejected ones not at all. The
/// map is then re-voxelized (VoxelMap keeps it so). The first cloud starts the map at its prior
/// pose and counts as accepted (fitness and iterations -1).
///
/// The prior is the localizer pose (T_map_body_localizer). A run whose first frame has none uses
/// wheel odometry (T_odom_body, so map = odom) for all its frames instead. A caller may give its
/// own body pose instead (the pipeline's EKF). The trajectory holds
/// the registered pose of accepted frames and the prior of forced and rejected ones.
///
/// For a back end, every cloud that enters the map can also be kept as a Keyframe (its pose
/// relative to the cloud before it, no fit information: 3DLM's point-to-point ICP gives none)
/// and every processed frame placed relative to the last of them.
class Mapper3dlm {
 public:
  /// With keyframe_features, keyframes() and frames() are kept, each keyframe with its ORB
  /// features detected with those settings (none where the frame has no RGB).
  /// @throws std::exception if the config is invalid.
  explicit Mapper3dlm(const Mapper3dlmConfig& config,
                      std::optional<FeatureAlignmentConfig> keyframe_features = std::nullopt);

  /// Processes one frame (time_ms is left to the caller). T_map_body_prior, when given, replaces
  /// the localizer or odometry pose as the body pose that the prior starts from (an EKF's
  /// prediction, in this map's frame).
  /// @throws std::exception if it is not given and the frame has no pose of the prior's source.
  FrameStats Process(const SensorFrame& frame,
                     const std::optional<Pose>& T_map_body_prior = std::nullopt);

  /// The body pose of the prior's source for this frame (the localizer's, else the odometry's;
  /// the run's first frame chooses): where a filter that replaces it starts in this map.
  /// @throws std::exception if the frame has no pose of that source.
  Pose SourceBodyPose(const SensorFrame& frame);

  /// Camera poses in the map frame, one per processed (not skipped) frame.
  const Trajectory& trajectory() const { return trajectory_; }
  const VoxelMap& map() const { return map_; }
  /// The clouds that entered the map, in order (with keyframe_features only, else empty) ...
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  /// ... and the processed frames relative to them; same length as trajectory() then.
  const std::vector<FramePose>& frames() const { return frames_; }
  const Mapper3dlmConfig& config() const { return config_; }

 private:
  enum class PriorSource { kUnknown, kLocalizer, kOdometry };

  // T_map_camera before registration of a body at T_map_body (3DLM 4.2.2)
  Pose PriorPose(const SensorFrame& frame, const Pose& T_map_body) const;
  // ICP, then SAC-IA + ICP when configured and ICP alone is not acceptable (3DLM 4.2.3-4.2.4)
  IcpResult Register(const PointCloud& cloud_map, WorkCounts* work);
  // keeps the frame's cloud, which entered the map at T_map_camera, as the next keyframe
  void AddKeyframe(const SensorFrame& frame,
                   const PointCloud& filtered,
                   std::vector<Rgb8> colors,
                   const Pose& T_map_camera);

  Mapper3dlmConfig config_;
  DecisionRule decision_rule_;
  VoxelMap map_;
  PointCloud last_included_map_;              // target of the next registration, map frame
  std::optional<FpfhCloud> target_features_;  // its SAC-IA features, once computed
  std::optional<IcpTarget> target_icp_;       // its search structures (fast ICP), once built
  PriorSource prior_source_ = PriorSource::kUnknown;
  Trajectory trajectory_;
  std::optional<FeatureAlignmentConfig> keyframe_features_;
  std::vector<Keyframe> keyframes_;
  std::vector<FramePose> frames_;
};

}  // namespace rgbdlab::slam
