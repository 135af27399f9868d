#include "evaluation/metrics/rpe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "evaluation/metrics/ate.hpp"
#include "evaluation/metrics/script_stamps.hpp"

namespace rgbdlab::eval {

std::optional<std::string> RpeConfig::Validate() const {
  if (!(delta > 0.0) || !std::isfinite(delta)) return "RpeConfig::delta must be > 0 and finite";
  if (delta_unit != "s" && delta_unit != "f" && delta_unit != "m") {
    return "RpeConfig::delta_unit must be s, f or m, got '" + delta_unit + "'";
  }
  if (delta_unit == "f" && delta != std::floor(delta)) {
    return "RpeConfig::delta must be a whole number of frames when delta_unit is f";
  }
  if (!std::isfinite(offset_s)) return "RpeConfig::offset_s must be finite";
  if (pairing != "tum" && pairing != "evo") {
    return "RpeConfig::pairing must be tum or evo, got '" + pairing + "'";
  }
  if (pairing == "evo" && delta_unit == "s") {
    return "RpeConfig::delta_unit s is not one of evo's units (f or m)";
  }
  if (!(max_difference_s > 0.0) || !std::isfinite(max_difference_s)) {
    return "RpeConfig::max_difference_s must be > 0 and finite";
  }
  return std::nullopt;
}

RpeConfig RpePreset(const std::string& name) {
  if (name == "tum") return {};
  if (name == "evo") return {.delta = 1.0, .delta_unit = "f", .pairing = "evo"};
  throw std::invalid_argument("preset '" + name + "': expected tum or evo");
}

namespace {

// evaluate_rpe.py's find_closest_index: a bisection that remembers the closest value it visited
size_t FindClosestIndex(const std::vector<double>& values, double t) {
  size_t beginning = 0;
  double difference = std::abs(values[0] - t);
  size_t best = 0;
  size_t end = values.size();
  while (beginning < end) {
    const size_t middle = (end + beginning) / 2;
    if (std::abs(values[middle] - t) < difference) {
      difference = std::abs(values[middle] - t);
      best = middle;
    }
    if (t == values[middle]) return middle;
    if (values[middle] > t) {
      end = middle;
    } else {
      beginning = middle + 1;
    }
  }
  return best;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  return values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

RpeResult Failed(RpeResult result, std::string message) {
  result.trans_m = ComputeErrorStats({});
  result.rot_deg = ComputeErrorStats({});
  result.trans_m.n = result.rot_deg.n = result.pairs();
  result.message = std::move(message);
  return result;
}

// path length travelled from the first pose to each pose [m]
std::vector<double> PathLengths(const std::vector<const Pose*>& poses) {
  std::vector<double> lengths(poses.size(), 0.0);
  for (size_t i = 1; i < poses.size(); ++i) {
    lengths[i] = lengths[i - 1] + (poses[i]->translation() - poses[i - 1]->translation()).norm();
  }
  return lengths;
}

// appends the error of the pair (P_i, P_j) of the estimate and (Q_i, Q_j) of the truth: with
// ominus(a, b) = a^-1 b, the script's ominus(ominus(P_j, P_i), ominus(Q_j, Q_i)) =
// (P_i^-1 P_j) (Q_i^-1 Q_j)^-1, or evo's relative_se3(Q_rel, P_rel) = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j),
// the same rotation angle but a translation of another length
void AddPairError(const Pose& P_i,
                  const Pose& P_j,
                  const Pose& Q_i,
                  const Pose& Q_j,
                  bool evo,
                  RpeResult* result) {
  const Pose E = evo ? (Q_i.inverse() * Q_j).inverse() * (P_i.inverse() * P_j)
                     : (P_j.inverse() * P_i).inverse() * (Q_j.inverse() * Q_i);
  const double cos_angle = std::clamp((E.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
  result->trans_errors_m.push_back(E.translation().norm());
  result->rot_errors_deg.push_back(std::acos(cos_angle));  // radians until the stats are taken
}

// the statistics, or the failure when fewer than 2 pairs were found
RpeResult Finish(RpeResult result, const RpeConfig& config) {
  if (result.pairs() < 2) {
    return Failed(std::move(result),
                  "fewer than 2 pose pairs " + std::to_string(config.delta) + config.delta_unit +
                      " apart have matching truth poses");
  }
  // the script converts the rotation statistics to degrees at the end
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  result.trans_m = ComputeErrorStats(result.trans_errors_m);
  result.rot_deg = ScaleErrorStats(ComputeErrorStats(result.rot_errors_deg), kDegPerRad);
  for (double& e : result.rot_errors_deg) e *= kDegPerRad;
  return result;
}

// evo_rpe: the poses associated evo's way, then consecutive pairs of them delta frames or metres
// of path apart (filter_pairs_by_index / filter_pairs_by_path without all_pairs)
RpeResult ComputeRpeEvo(const Trajectory& gt, const Trajectory& est, const RpeConfig& config) {
  const AteConfig association{.max_difference_s = config.max_difference_s,
                              .offset_s = config.offset_s,
                              .association = "evo"};
  const std::vector<PosePair> matched = AssociateEvo(gt, est, association);
  std::vector<const Pose*> P;
  for (const PosePair& p : matched) P.push_back(&est.T_parent_body[p.est]);

  std::vector<size_t> ids;
  if (config.delta_unit == "f") {
    for (size_t i = 0; i < matched.size(); i += static_cast<size_t>(config.delta)) ids.push_back(i);
  } else {
    double path_m = 0.0;
    for (size_t i = 0; i < P.size(); ++i) {
      if (i > 0) path_m += (P[i]->translation() - P[i - 1]->translation()).norm();
      if (path_m >= config.delta) {
        ids.push_back(i);
        path_m = 0.0;
      }
    }
  }
  RpeResult result;
  for (size_t k = 0; k + 1 < ids.size(); ++k) {
    const PosePair& a = matched[ids[k]];
    const PosePair& b = matched[ids[k + 1]];
    const Pose& Q_i = gt.T_parent_body[a.gt];
    AddPairError(*P[ids[k]], *P[ids[k + 1]], Q_i, gt.T_parent_body[b.gt], /*evo=*/true, &result);
    result.est_stamps_ns_0.push_back(est.stamps_ns[a.est]);
    result.est_stamps_ns_1.push_back(est.stamps_ns[b.est]);
  }
  return Finish(std::move(result), config);
}

}  // namespace

RpeResult ComputeRpe(const Trajectory& gt, const Trajectory& est, const RpeConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (config.pairing == "evo") return ComputeRpeEvo(gt, est, config);
  const ScriptStamps gt_stamps = MakeScriptStamps(gt, "ground truth");
  const ScriptStamps est_stamps = MakeScriptStamps(est, "estimate");
  const std::vector<double>& stamps_gt = gt_stamps.seconds;
  const std::vector<double>& stamps_est = est_stamps.seconds;
  const double offset = config.offset_s;
  RpeResult result;
  if (stamps_gt.size() < 2 || stamps_est.size() < 2) {
    return Failed(result, "both trajectories need at least 2 poses");
  }

  // the script's overlap check: estimate stamps that are the round trip of some truth stamp
  std::vector<size_t> returned;
  for (const double t_est : stamps_est) {
    const double t_gt = stamps_gt[FindClosestIndex(stamps_gt, t_est + offset)];
    const size_t back = FindClosestIndex(stamps_est, t_gt - offset);
    if (std::find(returned.begin(), returned.end(), back) == returned.end()) {
      returned.push_back(back);
      if (returned.size() >= 2) break;
    }
  }
  if (returned.size() < 2) {
    return Failed(result, "the timestamps of truth and estimate overlap in fewer than 2 poses");
  }

  // pairs (i, j) a fixed delta apart in estimate time, frames or path length
  const size_t n = stamps_est.size();
  std::vector<const Pose*> P(n);
  for (size_t i = 0; i < n; ++i) P[i] = &est.T_parent_body[est_stamps.index[i]];
  std::vector<double> index_est(n);
  if (config.delta_unit == "m") index_est = PathLengths(P);
  for (size_t i = 0; i < n && config.delta_unit != "m"; ++i) {
    index_est[i] = config.delta_unit == "s" ? stamps_est[i] : static_cast<double>(i);
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = FindClosestIndex(index_est, index_est[i] + config.delta);
    if (j != n - 1) pairs.emplace_back(i, j);  // the script drops pairs that end at the last pose
  }

  // truth stamps farther than twice the median truth interval do not count as matches
  std::vector<double> intervals(stamps_gt.size() - 1);
  for (size_t k = 0; k + 1 < stamps_gt.size(); ++k) {
    intervals[k] = stamps_gt[k + 1] - stamps_gt[k];
  }
  const double gt_max_time_difference = 2.0 * Median(intervals);

  // relative pose error of each pair
  for (const auto& [i, j] : pairs) {
    const size_t k0 = FindClosestIndex(stamps_gt, stamps_est[i] + offset);
    const size_t k1 = FindClosestIndex(stamps_gt, stamps_est[j] + offset);
    if (std::abs(stamps_gt[k0] - (stamps_est[i] + offset)) > gt_max_time_difference ||
        std::abs(stamps_gt[k1] - (stamps_est[j] + offset)) > gt_max_time_difference) {
      continue;
    }
    AddPairError(*P[i],
                 *P[j],
                 gt.T_parent_body[gt_stamps.index[k0]],
                 gt.T_parent_body[gt_stamps.index[k1]],
                 /*evo=*/false,
                 &result);
    result.est_stamps_ns_0.push_back(est.stamps_ns[est_stamps.index[i]]);
    result.est_stamps_ns_1.push_back(est.stamps_ns[est_stamps.index[j]]);
  }
  return Finish(std::move(result), config);
}

}  // namespace rgbdlab::eval
