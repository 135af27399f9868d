#pragma once

/// Relative pose error exactly as the TUM RGB-D benchmark's `evaluate_rpe.py --fixed_delta`
/// computes it, without the script's random subsampling above --max_pairs (all pairs are used),
/// or as evo's `evo_rpe` pairs poses (consecutive pairs of the associated poses).

#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "evaluation/metrics/error_stats.hpp"

namespace rgbdlab::eval {

/// Parameters of ComputeRpe().
struct RpeConfig {
  /// Distance between the two poses of a pair, in `delta_unit` (--delta). @pre > 0 and finite.
  double delta = 1.0;
  /// Unit of `delta`: "s" (seconds of estimate time; "tum" pairing only), "f" (estimate frames)
  /// or "m" (metres of the estimate's path). @pre one of these.
  std::string delta_unit = "s";
  /// Time offset added to the estimate's stamps [s] (--offset). @pre finite.
  double offset_s = 0.0;
  /// How poses are paired: "tum" (evaluate_rpe.py, see ComputeRpe) or "evo" (evo_rpe: the
  /// stamps associated as AssociateEvo does, then consecutive pairs of the associated poses,
  /// `delta` frames apart or each the first to have travelled `delta` metres of path since the
  /// one before). @pre one of these.
  std::string pairing = "tum";
  /// Largest stamp difference of an associated pose pair with the "evo" pairing, inclusive [s]
  /// (evo's t_max_diff). @pre > 0 and finite.
  double max_difference_s = 0.01;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(delta));
    a->Visit(RGBDLAB_NVP(delta_unit));
    a->Visit(RGBDLAB_NVP(offset_s));
    a->Visit(RGBDLAB_NVP(pairing));
    a->Visit(RGBDLAB_NVP(max_difference_s));
  }
};

/// The conventions of a named tool: "tum" (evaluate_rpe.py --fixed_delta: RpeConfig's defaults)
/// or "evo" (evo_rpe's defaults: 1 frame, evo's pairing, max_difference_s 0.01).
/// @throws std::invalid_argument for another name.
RpeConfig RpePreset(const std::string& name);

/// What ComputeRpe() found. When fewer than two pairs remain, `message` says so and the
/// statistics hold NaNs (with n the number of pairs).
struct RpeResult {
  ErrorStats trans_m;                        ///< Statistics of the translational errors [m].
  ErrorStats rot_deg;                        ///< Statistics of the rotational errors [deg].
  std::vector<TimestampNs> est_stamps_ns_0;  ///< First estimate stamp of each pair.
  std::vector<TimestampNs> est_stamps_ns_1;  ///< Second estimate stamp of each pair.
  std::vector<double> trans_errors_m;        ///< |t(E)| of each pair [m].
  std::vector<double> rot_errors_deg;        ///< Rotation angle of E of each pair [deg].
  std::string message;  ///< Empty on success, otherwise why nothing could be computed.

  int pairs() const { return static_cast<int>(trans_errors_m.size()); }
  bool ok() const { return message.empty(); }
};

/// Computes the RPE of `est` against `gt`. With the "tum" pairing: for each estimate pose i, j is
/// the estimate pose whose stamp (frame index, or path length from the first pose) is closest to
/// i's plus delta; the pair is dropped when j is the last
/// pose (the script's quirk). Both estimate stamps are matched to the nearest truth stamps; the
/// pair is dropped when either is more than twice the median truth interval away. With P the
/// estimate and Q the truth poses the error is E = (P_i^-1 P_j) (Q_i^-1 Q_j)^-1, as the script's
/// ominus(ominus(P_j, P_i), ominus(Q_j, Q_i)). With the "evo" pairing it is evo's
/// (Q_i^-1 Q_j)^-1 (P_i^-1 P_j): the same rotation angle, a translation of another length.
/// @throws std::exception for an invalid config or malformed trajectories (decreasing stamps).
RpeResult ComputeRpe(const Trajectory& gt, const Trajectory& est, const RpeConfig& config = {});

}  // namespace rgbdlab::eval
