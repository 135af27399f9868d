#pragma once

/// RGB-D odometry (paper 000, section II.A and Figure 1): a feature-based initial guess, ICP of
/// the thinned cloud against the current keyframe, keyframes chained from the first camera and
/// fused into a voxel map.

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/filters/bionic_filter.hpp"
#include "slam/filters/pass_through.hpp"
#include "slam/filters/random_sampling.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/mapping/icp_stage.hpp"
#include "slam/mapping/keyframe.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/feature_alignment.hpp"
#include "slam/registration/rgbd_alignment.hpp"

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
  /// ICP against the keyframe (paper 000 II.A step 3) with association "kdtree": the fast or
  /// PCL backend between the two thinned clouds (features as the initial guess only). With
  /// association "projective" (the default) AlignRgbd() runs instead, with `alignment`.
  IcpStageConfig icp = DefaultIcp();
  /// Normals of the keyframe's organised cloud (projective association only).
  ImageNormalsConfig target_normals;
  /// The dense alignment of projective association: point-to-plane against the keyframe's
  /// organised cloud with the feature inliers in the objective (RGBD-ICP, Henry et al. 2012,
  /// which paper 000 builds on), each weighted by its depth noise, coarse to fine.
  RgbdAlignmentConfig alignment;
  /// The constant-velocity prediction as a prior of the alignment: its standard deviation in
  /// translation [m] (ours: a weak prior that holds only what the data leave free). @pre > 0.
  double motion_prior_translation_m = 0.02;
  double motion_prior_rotation_deg = 1.0;  ///< ... and in rotation [deg] (ours). @pre > 0.
  /// A frame becomes the next keyframe, the reference of the frames after it and a part of the
  /// map, when it has moved this far from the current keyframe [m] (ours). @pre >= 0.
  double keyframe_translation_m = 0.15;
  /// ... or turned this far [deg] (ours). @pre >= 0.
  double keyframe_rotation_deg = 7.0;
  /// ... or when fewer than this share of its ICP points found a pair in the keyframe [1]
  /// (ours; projective association only). @pre in [0, 1].
  double keyframe_min_inlier_ratio = 0.5;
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
    a->Visit(RGBDLAB_NVP(alignment));
    a->Visit(RGBDLAB_NVP(motion_prior_translation_m));
    a->Visit(RGBDLAB_NVP(motion_prior_rotation_deg));
    a->Visit(RGBDLAB_NVP(keyframe_translation_m));
    a->Visit(RGBDLAB_NVP(keyframe_rotation_deg));
    a->Visit(RGBDLAB_NVP(keyframe_min_inlier_ratio));
    a->Visit(RGBDLAB_NVP(map));
    a->Visit(RGBDLAB_NVP(map_pixel_stride));
  }

  /// The default ICP stage: the fast backend, point-to-plane with projective association (the
  /// pixel itself), 5 cm gate, 3DLM's iteration cap and epsilon.
  static IcpStageConfig DefaultIcp();
};

/// RGB-D odometry in the shape of paper 000's RGBD-ICP, tracking frame to keyframe. The map
/// frame is the camera frame of the first processed frame, its first keyframe. Each frame is
/// aligned to the current keyframe: the ORB features matched to the keyframe's and RANSAC give
/// the initial guess (else the last motion, as constant velocity), then the filtered cloud is
/// aligned to the keyframe (AlignRgbd with projective association, else AlignIcp between the two
/// thinned clouds). The frame is accepted when the alignment found correspondences, else
/// rejected (its pose is the guess, and the keyframe stays). An accepted frame that has moved
/// far enough from the keyframe, or overlaps it too little, becomes the next keyframe and puts
/// its cloud, with colours, into the voxel map. Frames with no points after the filter are
/// skipped. A frame's features and its clouds are computed in parallel.
class RgbdIcpOdometry {
 public:
  /// @throws std::exception if the config is invalid.
  explicit RgbdIcpOdometry(const RgbdIcpConfig& config);

  /// Processes one frame (time_ms is left to the caller).
  FrameStats Process(const SensorFrame& frame);

  /// Camera poses in the map frame, one per processed (not skipped) frame, each its keyframe's
  /// chained pose times its pose in that keyframe.
  const Trajectory& trajectory() const { return trajectory_; }
  /// The processed frames, relative to their keyframes; same length as trajectory().
  const std::vector<FramePose>& frames() const { return frames_; }
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  const VoxelMap& map() const { return map_; }
  const RgbdIcpConfig& config() const { return config_; }

 private:
  // the ICP input of paper 000: stadia cut, then the input filter (section II.B step 2)
  PointCloud FilterInput(const PointCloud& points,
                         std::uint64_t frame_index,
                         WorkCounts* work) const;
  // true when a frame at T_keyframe_camera, whose alignment paired inlier_ratio of its points,
  // should become the next keyframe
  bool NeedsKeyframe(const Pose& T_keyframe_camera, double inlier_ratio) const;
  // makes the frame the current keyframe and puts its full cloud into the map
  void AddKeyframe(const SensorFrame& frame,
                   const PointCloud& points,
                   PointCloud cloud,
                   std::optional<FeatureSet> features,
                   const Pose& T_previous_keyframe,
                   const Eigen::Matrix<double, 6, 6>& information,
                   WorkCounts* work);
  bool projective() const { return config_.icp.association == "projective"; }
  // the constant-velocity prediction of the pose in the keyframe at stamp_ns
  Pose Predict(TimestampNs stamp_ns) const;
  // what aligning a frame to the keyframe gave
  struct Alignment {
    bool aligned = false;
    Pose T_keyframe_camera = Pose::Identity();
    Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
    double inlier_ratio = 1.0;
    double fitness = -1.0;
    int iterations = -1;
    WorkCounts work;  // the pairs its registrations tried
  };
  // the filtered cloud aligned to the keyframe from the feature guess (or the prediction)
  Alignment AlignToKeyframe(const PointCloud& cloud,
                            const std::optional<FeatureAlignmentResult>& features,
                            const Pose& predicted) const;
  // the motion model after an accepted (or feature-tracked) frame at T_keyframe_camera
  void UpdateMotion(const Pose& T_keyframe_camera, TimestampNs stamp_ns);

  RgbdIcpConfig config_;
  VoxelMap map_;
  Trajectory trajectory_;
  std::vector<FramePose> frames_;
  std::vector<Keyframe> keyframes_;
  // the current keyframe's organised target (projective association)
  std::optional<IcpTarget> target_;
  Pose T_keyframe_last_ = Pose::Identity();  // the last accepted frame in the keyframe
  Pose T_last_delta_ = Pose::Identity();     // last accepted T_previous_current: fallback guess
  TimestampNs last_stamp_ns_ = 0;            // of the last accepted frame
  TimestampNs last_delta_ns_ = 0;            // the time T_last_delta_ took
  // scratch of the keyframes' organised clouds (the target is built from it), kept so that its
  // 7 MB arrays are allocated once
  OrganizedCloud organized_;
};

}  // namespace rgbdlab::slam
