#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of AlignFeatures(): ORB matching on RGB, lifted to 3D, with a RANSAC rigid fit
/// (the RGBDSLAM front end that papers 000 and 003 build on).
struct FeatureAlignmentConfig {
  /// ORB keypoints per image [1] (ours; OpenCV's default is 500: on the papers' rooms, whose
  /// textures are posters, bricks and wood, 3000 keep 50-200 inliers per frame pair). @pre >= 10.
  int num_features = 3000;
  /// Lowe's ratio test: keep a match when best < ratio * second best [1] (ours). @pre in (0, 1].
  /// Ignored when cross_check is set.
  double ratio = 0.8;
  bool cross_check = false;  ///< Use mutual best matches instead of the ratio test.
  /// Keypoints with depth outside [min, max] are dropped [m] (ours: the Kinect's range, as the
  /// back-projection's; far keypoints still fix the rotation). @pre >= 0.
  double min_depth_m = 0.3;
  double max_depth_m = 8.0;      ///< Upper depth limit [m]. @pre > min_depth_m.
  int ransac_iterations = 1000;  ///< Hypotheses of 3 matches each [1] (ours). @pre >= 1.
  /// A match is an inlier when |T p_source - p_target| < this [m] (ours, as RGBDSLAM's 3 cm).
  /// @pre > 0.
  double inlier_threshold_m = 0.03;
  /// Beyond this depth the inlier distance grows with the square of the match's farther depth,
  /// as the Kinect's depth error does (ours: 2 m; the 3 cm then become 12 cm at 4 m, where one
  /// disparity step is 4.6 cm); 0 keeps the distance fixed [m]. @pre >= 0.
  double inlier_reference_depth_m = 2.0;
  int min_inliers = 12;    ///< Fewer inliers than this is a failure [1] (ours). @pre >= 3.
  std::uint64_t seed = 0;  ///< Seed of the RANSAC sampling (DESIGN.md determinism rule).

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(num_features));
    a->Visit(RGBDLAB_NVP(ratio));
    a->Visit(RGBDLAB_NVP(cross_check));
    a->Visit(RGBDLAB_NVP(min_depth_m));
    a->Visit(RGBDLAB_NVP(max_depth_m));
    a->Visit(RGBDLAB_NVP(ransac_iterations));
    a->Visit(RGBDLAB_NVP(inlier_threshold_m));
    a->Visit(RGBDLAB_NVP(inlier_reference_depth_m));
    a->Visit(RGBDLAB_NVP(min_inliers));
    a->Visit(RGBDLAB_NVP(seed));
  }
};

/// Outcome of AlignFeatures(). A failed alignment is data, not an exception.
struct FeatureAlignmentResult {
  Pose T_target_source = Pose::Identity();  ///< Maps source-camera points into the target camera.
  bool success = false;                     ///< At least min_inliers inliers were found.
  int keypoints_source = -1;                ///< ORB keypoints with valid depth, source image.
  int keypoints_target = -1;                ///< ... target image.
  int matches = -1;                         ///< Matches that passed the ratio (or cross) check.
  int inliers = -1;                         ///< Inliers of the refined transform.
  double inlier_rmse_m = -1.0;  ///< RMS 3D distance of the inliers after refinement [m].
  PointCloud inlier_source;     ///< The inlier matches: source-camera points ...
  PointCloud inlier_target;     ///< ... and their target-camera points.
  std::string message;          ///< Why it failed; empty on success.
};

/// ORB keypoints of one RGB-D frame that have depth, lifted to 3D: what AlignFeatures() matches.
/// Compute it once per frame and keep it while the frame is a reference.
struct FeatureSet {
  static constexpr int kDescriptorBytes = 32;  ///< ORB's 256-bit descriptor.
  std::vector<Eigen::Vector3d> points;         ///< Camera frame [m], one per keypoint.
  std::vector<std::uint8_t> descriptors;       ///< kDescriptorBytes per keypoint, in order.
};

/// ORB keypoints on the frame's RGB image (OpenCV), kept where the depth at their pixel is in
/// [min_depth_m, max_depth_m] (depth registered to RGB: one set of intrinsics).
/// @throws std::exception if the config is invalid or the frame lacks RGB or matching depth.
FeatureSet DetectFeatures(const SensorFrame& frame, const FeatureAlignmentConfig& config = {});

/// AlignFeatures() on feature sets already detected.
/// @throws std::exception if the config is invalid.
FeatureAlignmentResult AlignFeatures(const FeatureSet& source,
                                     const FeatureSet& target,
                                     const FeatureAlignmentConfig& config = {});

/// Feature-based initial alignment of two RGB-D frames: ORB keypoints on each RGB image
/// (OpenCV), brute-force Hamming matching with a ratio test or cross check, keypoints lifted to
/// 3D with the depth at their pixel (depth registered to RGB: one set of intrinsics), RANSAC over
/// 3-point rigid fits (seeded), then a least-squares refit on the inliers (twice).
/// @throws std::exception if the config is invalid or a frame lacks RGB or matching depth.
FeatureAlignmentResult AlignFeatures(const SensorFrame& source,
                                     const SensorFrame& target,
                                     const FeatureAlignmentConfig& config = {});

}  // namespace rgbdlab::slam
