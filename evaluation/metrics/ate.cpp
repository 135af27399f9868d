#include "evaluation/metrics/ate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include <Eigen/SVD>

#include "core/time.hpp"
#include "evaluation/metrics/script_stamps.hpp"

namespace rgbdlab::eval {

std::optional<std::string> AteConfig::Validate() const {
  if (!(max_difference_s > 0.0) || !std::isfinite(max_difference_s)) {
    return "AteConfig::max_difference_s must be > 0 and finite";
  }
  if (!std::isfinite(offset_s)) return "AteConfig::offset_s must be finite";
  if (alignment != "se3" && alignment != "sim3" && alignment != "none") {
    return "AteConfig::alignment must be se3, sim3 or none, got '" + alignment + "'";
  }
  if (association != "tum" && association != "evo") {
    return "AteConfig::association must be tum or evo, got '" + association + "'";
  }
  return std::nullopt;
}

AteConfig AtePreset(const std::string& name) {
  if (name == "tum") return {};
  if (name == "evo") return {.max_difference_s = 0.01, .association = "evo"};
  throw std::invalid_argument("preset '" + name + "': expected tum or evo");
}

namespace {

struct Candidate {
  double diff;
  size_t gt;   // index into ScriptStamps of the truth
  size_t est;  // index into ScriptStamps of the estimate
};

struct Alignment {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

// Horn's closed form as evaluate_ate.py's align(model = estimate, data = truth), with the scale of
// evaluate_ate_scale.py when asked
Alignment AlignHorn(const std::vector<Eigen::Vector3d>& model,
                    const std::vector<Eigen::Vector3d>& data,
                    bool with_scale) {
  const double n = static_cast<double>(model.size());
  Eigen::Vector3d model_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d data_mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < model.size(); ++i) {
    model_mean += model[i];
    data_mean += data[i];
  }
  model_mean /= n;
  data_mean /= n;

  // cross-covariance W = sum (m - m_mean)(d - d_mean)^T; the script takes the SVD of W^T
  Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < model.size(); ++i) {
    W += (model[i] - model_mean) * (data[i] - data_mean).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(W.transpose(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d Vh = svd.matrixV().transpose();
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  // a reflection is turned into the nearest rotation
  if (U.determinant() * Vh.determinant() < 0) S(2, 2) = -1.0;

  Alignment out;
  out.R = U * S * Vh;
  if (with_scale) {
    // s = sum d_c . R m_c / sum |m_c|^2 over the zero-centred points (evaluate_ate_scale.py)
    double dots = 0.0;
    double norms = 0.0;
    for (size_t i = 0; i < model.size(); ++i) {
      const Eigen::Vector3d m = model[i] - model_mean;
      dots += (data[i] - data_mean).dot(out.R * m);
      norms += m.squaredNorm();
    }
    out.scale = norms > 0.0 ? dots / norms : 1.0;
  }
  out.t = data_mean - out.scale * (out.R * model_mean);
  return out;
}

}  // namespace

std::vector<PosePair> AssociateTum(const Trajectory& gt,
                                   const Trajectory& est,
                                   const AteConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const ScriptStamps a = MakeScriptStamps(gt, "ground truth");
  const ScriptStamps b = MakeScriptStamps(est, "estimate");

  // every pair closer than max_difference, with the script's float64 difference
  std::vector<Candidate> candidates;
  for (size_t j = 0; j < b.seconds.size(); ++j) {
    const double target = b.seconds[j] + config.offset_s;
    // a window a little wider than max_difference; the exact test below decides
    const double margin = 1e-3 + 1e-12 * std::abs(target);
    auto it = std::lower_bound(
        a.seconds.begin(), a.seconds.end(), target - config.max_difference_s - margin);
    for (; it != a.seconds.end() && *it <= target + config.max_difference_s + margin; ++it) {
      const double diff = std::abs(*it - target);
      if (diff < config.max_difference_s) {
        candidates.push_back({diff, static_cast<size_t>(it - a.seconds.begin()), j});
      }
    }
  }

  // greedy by (difference, truth stamp, estimate stamp), the order of the script's tuple sort
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    if (x.diff != y.diff) return x.diff < y.diff;
    if (x.gt != y.gt) return x.gt < y.gt;
    return x.est < y.est;
  });
  std::vector<bool> gt_used(a.seconds.size(), false);
  std::vector<bool> est_used(b.seconds.size(), false);
  std::vector<std::pair<size_t, size_t>> matches;
  for (const Candidate& c : candidates) {
    if (gt_used[c.gt] || est_used[c.est]) continue;
    gt_used[c.gt] = true;
    est_used[c.est] = true;
    matches.emplace_back(c.gt, c.est);
  }
  std::sort(matches.begin(), matches.end());

  std::vector<PosePair> pairs;
  pairs.reserve(matches.size());
  for (const auto& [i, j] : matches) pairs.push_back({a.index[i], b.index[j]});
  return pairs;
}

std::vector<PosePair> AssociateEvo(const Trajectory& gt,
                                   const Trajectory& est,
                                   const AteConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  // the stamps as float64 seconds, every pose kept (evo holds them in arrays, not dicts)
  const auto seconds = [](const Trajectory& t, const std::string& what) {
    MakeScriptStamps(t, what);  // checks the stamps' order
    std::vector<double> out(t.size());
    for (size_t i = 0; i < t.size(); ++i) out[i] = ScriptSeconds(t.stamps_ns[i]);
    return out;
  };
  const std::vector<double> gt_s = seconds(gt, "ground truth");
  const std::vector<double> est_s = seconds(est, "estimate");

  // the shorter one searches the longer one, whose stamps carry the estimate's offset
  const bool est_longer = est_s.size() > gt_s.size();
  const std::vector<double>& shorter = est_longer ? gt_s : est_s;
  std::vector<double> longer = est_longer ? est_s : gt_s;
  const double shift = est_longer ? config.offset_s : -config.offset_s;
  for (double& t : longer) t += shift;

  std::vector<PosePair> pairs;
  for (size_t i = 0; i < shorter.size() && !longer.empty(); ++i) {
    const double t = shorter[i];
    // the nearest stamp is the first at or after t or the one before it; of equal differences
    // (or equal stamps) the first index wins
    const auto at_or_after = std::lower_bound(longer.begin(), longer.end(), t);
    auto best = at_or_after == longer.end() ? at_or_after - 1 : at_or_after;
    if (at_or_after != longer.begin() && std::abs(*(at_or_after - 1) - t) <= std::abs(*best - t)) {
      best = at_or_after - 1;
    }
    best = std::lower_bound(longer.begin(), best, *best);
    if (!(std::abs(*best - t) <= config.max_difference_s)) continue;
    const size_t j = static_cast<size_t>(best - longer.begin());
    pairs.push_back(est_longer ? PosePair{i, j} : PosePair{j, i});
  }
  return pairs;
}

AteResult ComputeAte(const Trajectory& gt, const Trajectory& est, const AteConfig& config) {
  // associate stamps
  const std::vector<PosePair> pairs =
      config.association == "evo" ? AssociateEvo(gt, est, config) : AssociateTum(gt, est, config);

  AteResult result;
  result.alignment = config.alignment;
  if (pairs.size() < 2) {
    result.error_m = result.rot_error_deg = ComputeErrorStats({});
    result.error_m.n = result.rot_error_deg.n = static_cast<int>(pairs.size());
    result.message = "only " + std::to_string(pairs.size()) +
                     " pose pairs have stamps closer than max_difference " +
                     std::to_string(config.max_difference_s) + " s (need at least 2)";
    return result;
  }

  // gather the matched positions
  std::vector<Eigen::Vector3d> model;  // estimate
  std::vector<Eigen::Vector3d> data;   // truth
  model.reserve(pairs.size());
  data.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    model.push_back(est.T_parent_body[p.est].translation());
    data.push_back(gt.T_parent_body[p.gt].translation());
    result.gt_stamps_ns.push_back(gt.stamps_ns[p.gt]);
    result.est_stamps_ns.push_back(est.stamps_ns[p.est]);
  }

  // align the estimate to the truth
  Alignment alignment;
  if (config.alignment != "none") alignment = AlignHorn(model, data, config.alignment == "sim3");
  result.T_world_map.linear() = alignment.R;
  result.T_world_map.translation() = alignment.t;
  result.scale = alignment.scale;

  // translational errors of the aligned positions
  result.errors_m.reserve(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector3d aligned = alignment.scale * (alignment.R * model[i]) + alignment.t;
    result.errors_m.push_back((aligned - data[i]).norm());
  }
  result.error_m = ComputeErrorStats(result.errors_m);

  // rotational errors: the angle of R_gt^T R_align R_est
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  result.rot_errors_deg.reserve(pairs.size());
  for (const PosePair& p : pairs) {
    const Eigen::Matrix3d R_error = gt.T_parent_body[p.gt].linear().transpose() * alignment.R *
                                    est.T_parent_body[p.est].linear();
    result.rot_errors_deg.push_back(Eigen::AngleAxisd(R_error).angle() * kDegPerRad);
  }
  result.rot_error_deg = ComputeErrorStats(result.rot_errors_deg);
  return result;
}

const Pose* PoseNearestInTime(const Trajectory& truth,
                              TimestampNs stamp_ns,
                              const AteConfig& config) {
  const TimestampNs target_ns = stamp_ns + std::llround(config.offset_s * 1e9);
  const std::optional<NearestStamp> nearest = NearestInTime(truth.stamps_ns, target_ns);
  if (!nearest) return nullptr;
  // the exact stamp, else within max_difference_s (exclusive, as AssociateTum pairs poses)
  const TimestampNs diff_ns = nearest->difference_ns;
  if (diff_ns != 0 && !(static_cast<double>(diff_ns) * 1e-9 < config.max_difference_s)) {
    return nullptr;
  }
  return &truth.T_parent_body[nearest->index];
}

}  // namespace rgbdlab::eval
