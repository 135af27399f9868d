#pragma once

/// Loop-closure candidates between keyframes and their geometric verification: ORB descriptors
/// matched against the keyframes near the current estimate and a seeded random sample of older
/// ones (RGBDSLAM v2's scheme), RANSAC on the 3D feature pairs, then point-to-plane ICP, and
/// consistency checks, so that a wrong closure (repeated structure) is rejected rather than
/// optimised.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/odometry/rgbd_icp.hpp"
#include "slam/registration/feature_alignment.hpp"
#include "slam/registration/rgbd_alignment.hpp"

namespace rgbdlab::slam {

/// Parameters of FindLoopCandidates() and VerifyLoop().
struct LoopClosureConfig {
  /// Keyframes this close in the keyframe sequence are the odometry's neighbours, not loops [1]
  /// (ours). @pre >= 1.
  int min_keyframe_gap = 30;
  /// Older keyframes whose estimated camera lies within this distance are candidates [m]
  /// (ours: the Kinect sees 3-4 m, so views from this close overlap) ...
  double search_radius_m = 1.5;
  /// ... and whose viewing directions differ by less than this [deg] (ours: half the field of
  /// view each side). @pre in (0, 180].
  double max_view_angle_deg = 45.0;
  int max_near_candidates = 3;  ///< The nearest of those, at most [1] (ours). @pre >= 0.
  /// A seeded random sample of the other older keyframes (RGBDSLAM v2's random candidates)
  /// [1] (ours). @pre >= 0.
  int random_candidates = 2;
  std::uint64_t seed = 0;  ///< Seed of that sample, mixed with the keyframe's index.
  /// The feature match of a candidate: ORB + RANSAC, stricter than the odometry's (a loop needs
  /// more evidence than a frame 33 ms later).
  FeatureAlignmentConfig features = DefaultFeatures();
  /// The ICP after it: point-to-plane with exact nearest neighbours of every
  /// icp_point_stride-th point of the two filtered clouds [1]. @pre >= 1.
  int icp_point_stride = 4;
  double icp_gate_m = 0.05;     ///< Pairs farther apart are no correspondences [m]. @pre > 0.
  int icp_max_iterations = 30;  ///< [1]. @pre >= 1.
  /// Accepted only when at least this share of the ICP's points found a pair ... [1] (ours).
  /// @pre in [0, 1].
  double min_overlap = 0.3;
  /// ... their RMS distance is below this [m] (ours: about the depth noise at 2 m) ...
  double max_rmse_m = 0.015;
  /// ... and the ICP moved the feature estimate by less than this [m] ...
  double max_icp_correction_m = 0.10;
  double max_icp_correction_deg = 5.0;  ///< ... and this [deg] (ours). @pre > 0.
  /// The closure may correct the current estimate of the two keyframes' relative pose by at
  /// most this [m] plus drift_per_m times the path between them (ours: generous for rgbdlab's
  /// odometry, whose drift is a few centimetres in tens of metres, and tight enough to refuse a
  /// door that looks like another one down the corridor) ...
  double max_correction_m = 0.3;
  double drift_per_m = 0.05;  ///< [1]. @pre >= 0.
  /// ... and its rotation by at most this plus drift_deg_per_m per metre [deg] (ours).
  double max_correction_deg = 10.0;
  double drift_deg_per_m = 1.0;  ///< [deg/m]. @pre >= 0.
  DepthNoiseModel noise{};       ///< The sigmas of the ICP's information.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(min_keyframe_gap));
    a->Visit(RGBDLAB_NVP(search_radius_m));
    a->Visit(RGBDLAB_NVP(max_view_angle_deg));
    a->Visit(RGBDLAB_NVP(max_near_candidates));
    a->Visit(RGBDLAB_NVP(random_candidates));
    a->Visit(RGBDLAB_NVP(seed));
    a->Visit(RGBDLAB_NVP(features));
    a->Visit(RGBDLAB_NVP(icp_point_stride));
    a->Visit(RGBDLAB_NVP(icp_gate_m));
    a->Visit(RGBDLAB_NVP(icp_max_iterations));
    a->Visit(RGBDLAB_NVP(min_overlap));
    a->Visit(RGBDLAB_NVP(max_rmse_m));
    a->Visit(RGBDLAB_NVP(max_icp_correction_m));
    a->Visit(RGBDLAB_NVP(max_icp_correction_deg));
    a->Visit(RGBDLAB_NVP(max_correction_m));
    a->Visit(RGBDLAB_NVP(drift_per_m));
    a->Visit(RGBDLAB_NVP(max_correction_deg));
    a->Visit(RGBDLAB_NVP(drift_deg_per_m));
    a->Visit(RGBDLAB_NVP(noise));
  }
  /// The candidates' feature match: 40 inliers at least.
  static FeatureAlignmentConfig DefaultFeatures();
};

/// One verified (or refused) loop closure between an older keyframe and a newer one.
struct LoopClosure {
  int from = -1;                      ///< The older keyframe (index into the keyframes).
  int to = -1;                        ///< The newer keyframe.
  Pose T_from_to = Pose::Identity();  ///< The newer keyframe's camera in the older's.
  /// Information of T_from_to from the ICP fit, for a left perturbation (rotation x y z [rad],
  /// then translation x y z [m]).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  int feature_inliers = -1;  ///< RANSAC inliers of the feature match.
  double overlap = -1;       ///< Share of the ICP's points with a pair [1].
  double rmse_m = -1;        ///< RMS distance of those pairs [m].
  bool accepted = false;
  std::string verdict;  ///< "accepted", or why it was refused.
};

/// The older keyframes worth trying against keyframe `current`, given the keyframes' current
/// pose estimates (T_map_camera, one per keyframe) and their features: the nearest in pose
/// (within the radius and view angle), then a seeded random sample of the rest, older than
/// min_keyframe_gap; in a fixed order.
/// @throws std::exception if the config is invalid or current is out of range.
std::vector<int> FindLoopCandidates(int current,
                                    const std::vector<Pose>& T_map_keyframes,
                                    const LoopClosureConfig& config);

/// Verifies a candidate: feature RANSAC between the two keyframes, ICP from its estimate, the
/// overlap, residual and agreement checks, and the correction's bound against the path length
/// between them (path_length_m, along the estimate). T_from_to_estimate is the current estimate
/// of the relative pose. Always returns a LoopClosure; `accepted` says whether it passed.
/// @throws std::exception if the config is invalid.
LoopClosure VerifyLoop(const Keyframe& from,
                       const Keyframe& to,
                       int from_id,
                       int to_id,
                       const Pose& T_from_to_estimate,
                       double path_length_m,
                       const LoopClosureConfig& config);

}  // namespace rgbdlab::slam
