#pragma once

/// Dense RGB-D alignment of a frame to a reference frame: point-to-plane ICP against the
/// reference's organised cloud (projective association) with the ORB feature pairs in the same
/// objective, every residual weighted by the Kinect's depth noise (its information), coarse to
/// fine, Huber-robust, iterated to convergence in metres and degrees.

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/registration/fast_icp.hpp"

namespace rgbdlab::slam {

/// The depth noise the estimator assumes for a Kinect v1 return at depth z: Nguyen, Izadi and
/// Lovell's axial sigma (eq. 1, theta below 60 degrees) and the 11-bit disparity's quantisation
/// step in 1/Z, added in quadrature.
struct DepthNoiseModel {
  double axial_a_m = 0.0012;               ///< sigma_z = a + b (z - z0)^2: a [m] ([Nguyen] eq. 1).
  double axial_b_per_m = 0.0019;           ///< b [1/m] ([Nguyen] eq. 1).
  double axial_z0_m = 0.4;                 ///< z0 [m] ([Nguyen] eq. 1).
  double disparity_step_per_m = 2.894e-3;  ///< Quantisation step in 1/Z [1/m] (1/8 px). @pre >= 0.
  double pixel_sigma_px = 1.0;  ///< A keypoint's pixel error, lateral to its ray [px]. @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(axial_a_m));
    a->Visit(RGBDLAB_NVP(axial_b_per_m));
    a->Visit(RGBDLAB_NVP(axial_z0_m));
    a->Visit(RGBDLAB_NVP(disparity_step_per_m));
    a->Visit(RGBDLAB_NVP(pixel_sigma_px));
  }
  /// Standard deviation of a depth return at z [m], along its ray [m].
  double DepthSigmaM(double z_m) const;
};

/// Parameters of AlignRgbd().
struct RgbdAlignmentConfig {
  /// Coarse-to-fine levels [1]: level l (l = levels-1 .. 0) uses every 2^l-th source point, a
  /// projective search window of l pixels and a gate of (l + 1) * gate_m (ours). @pre >= 1.
  int levels = 3;
  int max_iterations = 15;  ///< Gauss-Newton iterations per level, at most [1]. @pre >= 1.
  /// Dense pairs farther apart than this are not correspondences, at the finest level [m]
  /// (ours: the feature guess is within a few centimetres). @pre > 0.
  double gate_m = 0.05;
  /// A level ends when one step moves less than this [m] ... (ours: a tenth of the depth noise
  /// at 1 m). @pre > 0.
  double stop_translation_m = 1e-4;
  double stop_rotation_deg = 0.01;  ///< ... and turns less than this [deg] (ours). @pre > 0.
  /// Huber threshold on a residual divided by its sigma [1]: larger residuals count linearly,
  /// so occlusion edges and wrong feature depths pull less (ours, 95 % efficiency). @pre > 0.
  double huber_k = 1.345;
  /// The feature pairs count with their information (weight 1) or not at all (weight 0); in
  /// between scales them [1]. @pre >= 0.
  double feature_weight = 1.0;
  DepthNoiseModel noise{};  ///< The sigmas that weight every residual.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(levels));
    a->Visit(RGBDLAB_NVP(max_iterations));
    a->Visit(RGBDLAB_NVP(gate_m));
    a->Visit(RGBDLAB_NVP(stop_translation_m));
    a->Visit(RGBDLAB_NVP(stop_rotation_deg));
    a->Visit(RGBDLAB_NVP(huber_k));
    a->Visit(RGBDLAB_NVP(feature_weight));
    a->Visit(RGBDLAB_NVP(noise));
  }
};

/// Outcome of AlignRgbd(). A failed alignment is data, not an exception.
struct RgbdAlignmentResult {
  Pose T_target_source = Pose::Identity();  ///< Maps source-camera points into the target camera.
  bool converged = false;    ///< The finest level stopped on the step rule, not the iteration cap.
  int iterations = -1;       ///< Gauss-Newton steps over all levels; -1 when not run.
  int correspondences = -1;  ///< Dense pairs of the last step.
  /// Source points projected into the target, summed over every linearisation (the work) [1].
  std::int64_t pairs_tried = 0;
  double inlier_ratio = -1;  ///< Source points with a dense pair at the last step [1].
  double rmse_m = -1;        ///< RMS point-to-plane distance of those pairs [m].
  /// Information of T_target_source from the data (the whitened normal equations of the dense
  /// and feature terms at the solution, without the prior), in the tangent order (rotation
  /// x y z [rad], translation x y z [m]) of a left perturbation.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  std::string message;  ///< Why it failed; empty otherwise.
};

/// A Gaussian prior on T_target_source, e.g. a constant-velocity prediction: it holds the
/// directions that neither the surfaces nor the features constrain (a floor and two walls
/// without an end, a frame with too few features).
struct PosePrior {
  Pose T_target_source = Pose::Identity();  ///< The prior's mean.
  /// Its information in the tangent order (rotation x y z [rad], translation x y z [m]) of a
  /// left perturbation.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

/// Aligns `source` (source-camera points: the frame's filtered cloud) to a projective target
/// (an IcpTarget built from the reference frame's OrganizedCloud) from `guess` (T_target_source).
/// Minimises, by Gauss-Newton over left perturbations,
///   sum_i rho((n_i . (T p_i - q_i)) / sigma(p_i)) + w sum_k rho(|T f_k - g_k| / sigma_k)
/// with q_i the target pixel that T p_i projects to, (f_k, g_k) the feature pairs, sigma from
/// the DepthNoiseModel and rho Huber's loss: features hold what the surfaces leave free (a
/// corridor's axis), in proportion to their precision; the optional prior adds
/// |log(T T_prior^-1)|^2 in its information.
/// @throws std::exception if the config is invalid, the target has no pixels or normals, or the
/// feature pairs differ in length.
RgbdAlignmentResult AlignRgbd(const PointCloud& source,
                              const IcpTarget& target,
                              const Pose& guess,
                              const RgbdAlignmentConfig& config = {},
                              const PointCloud* feature_source = nullptr,
                              const PointCloud* feature_target = nullptr,
                              const PosePrior* prior = nullptr);

}  // namespace rgbdlab::slam
