#pragma once

/// Frame-to-frame RGB-D ICP (paper 000, section II.A and Figure 1): a feature-based initial guess,
/// ICP on a thinned cloud, poses chained from the first camera, keyframes fused into a voxel map.

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/filters/bionic_filter.hpp"
#include "slam/filters/pass_through.hpp"
#include "slam/filters/random_sampling.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/mapping/icp_stage.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/feature_alignment.hpp"

namespace rgbdlab::slam {

/// Parameters of RgbdIcpOdometry.
struct RgbdIcpConfig {
  DepthToCloudConfig depth_to_cloud;  ///< Back-projection of every depth pixel (0.2..8 m).
  /// The ICP input is first cut to the Kinect's best stadia range, depth z in [1.22, 3.81] m
  /// (paper 000 Fig. 6: every filter of Table I starts from it). The map keeps the whole cloud.
  bool stadia_enabled = true;
  PassThroughConfig stadia = {.axis = "z", .min_m = 1.22, .max_m = 3.81};  ///< Paper 000 eq. (4).
  /// ICP input filter (paper 000 Table I): "none" (the original cloud), "random"
  /// (RandomSample) or "bionic" (BionicDepthFilter). Applied to every frame's cloud after the
  /// stadia cut, so source and target of each ICP are both thinned.
  std::string input_filter = "bionic";
  RandomSamplingConfig random;   ///< Used when input_filter is "random"; seed mixed with the frame.
  BionicFilterConfig bionic;     ///< Used when input_filter is "bionic"; seed mixed with the frame.
  bool features_enabled = true;  ///< Initial guess from ORB + RANSAC (paper 000 II.A steps 1-2).
  FeatureAlignmentConfig features;  ///< Its parameters.
  /// Frame-to-frame ICP (paper 000 II.A step 3). Its correspondence gate is ours: 5 cm, as the
  /// feature guess is already within a few centimetres (3DLM's 15 cm serves clouds posed by a
  /// localizer). With the fast backend and projective association the target is the reference
  /// frame's whole organised cloud (KinectFusion's target: no search structure to build) and
  /// only the source is thinned; otherwise the target is the reference's thinned cloud.
  IcpStageConfig icp = DefaultIcp();
  /// Normals of the organised target (projective association only).
  ImageNormalsConfig target_normals;
  /// alpha of RGBD-ICP (Henry et al. 2012, which paper 000 builds on): the feature inliers' share
  /// of the ICP objective (FixedPairs), beside the dense point-to-plane term; 0 leaves the
  /// features as the initial guess only (ours: 0.05, chosen on lab_desk_pair, lab_turntable_45 and
  /// corridor_walk). Fast point_to_plane only. @pre in [0, 1).
  double feature_weight = 0.05;
  /// A frame becomes a keyframe, and enters the map, when it has moved this far from the last
  /// keyframe [m] (ours). @pre >= 0.
  double keyframe_translation_m = 0.10;
  /// ... or turned this far [deg] (ours). @pre >= 0.
  double keyframe_rotation_deg = 5.0;
  VoxelMapConfig map;  ///< Voxel map of the keyframes (paper 000 II.A step 5), 2 cm.
  /// A keyframe enters the map with every n-th pixel in u and v (ours: 2, which keeps 3 or more
  /// points per 2 cm voxel side out to 3.5 m at a quarter of the cost). @pre >= 1.
  int map_pixel_stride = 2;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(depth_to_cloud));
    a->Visit(RGBDLAB_NVP(stadia_enabled));
    a->Visit(RGBDLAB_NVP(stadia));
    a->Visit(RGBDLAB_NVP(input_filter));
    a->Visit(RGBDLAB_NVP(random));
    a->Visit(RGBDLAB_NVP(bionic));
    a->Visit(RGBDLAB_NVP(features_enabled));
    a->Visit(RGBDLAB_NVP(features));
    a->Visit(RGBDLAB_NVP(icp));
    a->Visit(RGBDLAB_NVP(target_normals));
    a->Visit(RGBDLAB_NVP(feature_weight));
    a->Visit(RGBDLAB_NVP(keyframe_translation_m));
    a->Visit(RGBDLAB_NVP(keyframe_rotation_deg));
    a->Visit(RGBDLAB_NVP(map));
    a->Visit(RGBDLAB_NVP(map_pixel_stride));
  }

  /// The default ICP stage: the fast backend, point-to-plane with projective association (the
  /// pixel itself), 5 cm gate, 3DLM's iteration cap and epsilon.
  static IcpStageConfig DefaultIcp();
};

/// RGB-D odometry in the shape of paper 000's RGBD-ICP. The map frame is the camera frame of the
/// first processed frame. Each frame is aligned to the previous accepted one: the feature guess
/// (when it succeeds; else the last motion) starts an ICP of the filtered cloud against the
/// reference; the frame is accepted when the ICP found correspondences, else rejected (its pose
/// is then the guess, and the next frame is aligned to the same reference). Frames with no
/// points after the filter are skipped. Keyframes put their full cloud, with colours, into the
/// voxel map. A frame's features and its clouds are computed in parallel.
class RgbdIcpOdometry {
 public:
  /// @throws std::exception if the config is invalid.
  explicit RgbdIcpOdometry(const RgbdIcpConfig& config);

  /// Processes one frame (time_ms is left to the caller).
  FrameStats Process(const SensorFrame& frame);

  /// Camera poses in the map frame, one per processed (not skipped) frame.
  const Trajectory& trajectory() const { return trajectory_; }
  const VoxelMap& map() const { return map_; }
  const RgbdIcpConfig& config() const { return config_; }

 private:
  // the ICP input of paper 000: stadia cut, then the input filter (section II.B step 2)
  PointCloud FilterInput(const PointCloud& points, std::uint64_t frame_index) const;
  // enters the frame's full cloud into the map when it is far enough from the last keyframe
  void MaybeAddKeyframe(const SensorFrame& frame,
                        const PointCloud& points,
                        const Pose& T_map_camera);

  RgbdIcpConfig config_;
  VoxelMap map_;
  Trajectory trajectory_;
  // what the next frame is aligned to: the last accepted frame's features, ICP target and pose
  struct Reference {
    std::optional<FeatureSet> features;  // none without RGB or with features off
    PointCloud cloud;                    // the filtered cloud (the target unless projective)
    std::optional<IcpTarget> target;     // the organised target (projective association)
    Pose T_map_camera = Pose::Identity();
  };
  bool projective() const { return config_.icp.association == "projective"; }

  std::optional<Reference> reference_;
  Pose T_last_delta_ = Pose::Identity();  // last accepted T_previous_current: fallback guess
  std::optional<Pose> T_map_keyframe_;
  // scratch of each frame's organised cloud (the target is built from it), kept so that its
  // 7 MB arrays are allocated once
  OrganizedCloud organized_;
};

}  // namespace rgbdlab::slam
