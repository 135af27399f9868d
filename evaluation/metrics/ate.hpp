#pragma once

/// Absolute trajectory error exactly as the TUM RGB-D benchmark's evaluate_ate.py computes it
/// (and evaluate_ate_scale.py for the Sim(3) variant): greedy association of stamps, Horn's
/// closed-form alignment of the matched positions, translational errors. Optionally with evo's
/// association (evo_ape --align), and the rotational errors that evo's APE reports as angle_deg.

#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "evaluation/metrics/error_stats.hpp"

namespace rgbdlab::eval {

/// Parameters of ComputeAte().
struct AteConfig {
  /// Largest stamp difference |t_gt - (t_est + offset_s)| of a pair, exclusive [s]
  /// (evaluate_ate.py --max_difference). @pre > 0.
  double max_difference_s = 0.02;
  /// Time offset added to the estimate's stamps [s] (evaluate_ate.py --offset). @pre finite.
  double offset_s = 0.0;
  /// How the estimate is aligned to the truth before errors are taken: "se3" (Horn, rotation and
  /// translation), "sim3" (also a scale, evaluate_ate_scale.py) or "none". @pre one of these.
  std::string alignment = "se3";
  /// How stamps are paired: "tum" (AssociateTum, associate.py's greedy one-to-one pairing) or
  /// "evo" (AssociateEvo, evo's associate_trajectories). @pre one of these.
  std::string association = "tum";

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(max_difference_s));
    a->Visit(RGBDLAB_NVP(offset_s));
    a->Visit(RGBDLAB_NVP(alignment));
    a->Visit(RGBDLAB_NVP(association));
  }
};

/// The conventions of a named tool: "tum" (evaluate_ate.py: AteConfig's defaults) or "evo"
/// (evo_ape --align: evo's association with max_difference_s 0.01, SE(3) alignment).
/// @throws std::invalid_argument for another name.
AteConfig AtePreset(const std::string& name);

/// What ComputeAte() found. When fewer than two pose pairs match, `message` says so, `error_m`
/// holds NaNs and `error_m.n` the number of pairs.
struct AteResult {
  ErrorStats error_m;                   ///< Statistics of the translational errors [m].
  std::string alignment;                ///< The AteConfig::alignment used.
  Pose T_world_map = Pose::Identity();  ///< Rotation and translation of the alignment.
  double scale = 1.0;  ///< Scale of the alignment (1 unless "sim3"): p_world = s R p_map + t.
  std::vector<TimestampNs> gt_stamps_ns;   ///< Matched truth stamps, non-decreasing.
  std::vector<TimestampNs> est_stamps_ns;  ///< The estimate stamp paired with each.
  std::vector<double> errors_m;            ///< Translational error of each pair [m].
  /// Statistics of the rotation angle between each aligned estimate orientation and the truth's
  /// [deg] (evo's APE angle_deg; evaluate_ate.py reports none).
  ErrorStats rot_error_deg;
  std::vector<double> rot_errors_deg;  ///< Rotational error of each pair [deg].
  std::string message;  ///< Empty on success, otherwise why nothing could be computed.

  int pairs() const { return static_cast<int>(errors_m.size()); }
  bool ok() const { return message.empty(); }
};

/// One associated pose pair: indices into the truth and the estimate.
struct PosePair {
  size_t gt = 0;   ///< Index into the truth trajectory.
  size_t est = 0;  ///< Index into the estimate trajectory.
};

/// Associates stamps as associate.py does: all pairs with |t_gt - (t_est + offset_s)| <
/// max_difference_s, taken greedily in order of increasing difference when neither stamp is used
/// yet, returned in increasing truth stamp. Differences are computed in float64 seconds, as the
/// script computes them. @throws std::exception for an invalid config or decreasing stamps.
std::vector<PosePair> AssociateTum(const Trajectory& gt,
                                   const Trajectory& est,
                                   const AteConfig& config = {});

/// Associates stamps as evo's associate_trajectories does: each pose of the trajectory with fewer
/// poses (the estimate when both have as many) takes the pose of the other whose float64 stamp is
/// nearest (the first of equals, as np.argmin), kept when the difference is at most
/// max_difference_s; a pose of the longer trajectory may be taken more than once, and poses with
/// repeated stamps are all kept. The offset moves the estimate's stamps. Returned in the order of
/// the shorter trajectory. @throws std::exception for an invalid config or decreasing stamps.
std::vector<PosePair> AssociateEvo(const Trajectory& gt,
                                   const Trajectory& est,
                                   const AteConfig& config);

/// The pose of `trajectory` nearest in time to `stamp_ns` + offset_s: the exact stamp, else
/// the nearest within max_difference_s (exclusive, as AssociateTum pairs poses); nullptr when
/// there is none. @pre trajectory's stamps are sorted.
const Pose* PoseNearestInTime(const Trajectory& trajectory,
                              TimestampNs stamp_ns,
                              const AteConfig& config = {});

/// Computes the ATE of `est` (any parent frame) against `gt`, with the config's association.
/// @throws std::exception for an invalid config or malformed trajectories (decreasing stamps).
AteResult ComputeAte(const Trajectory& gt, const Trajectory& est, const AteConfig& config = {});

}  // namespace rgbdlab::eval
