#include "slam/backend/loop_closure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "core/random.hpp"
#include "slam/filters/random_sampling.hpp"
#include "slam/registration/fast_icp.hpp"

namespace rgbdlab::slam {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

double AngleDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi;
}

PointCloud EveryNth(const PointCloud& points, int stride) {
  PointCloud out;
  out.reserve(points.size() / static_cast<size_t>(stride) + 1);
  for (size_t i = 0; i < points.size(); i += static_cast<size_t>(stride)) out.push_back(points[i]);
  return out;
}

// what the ICP's pairs say at its solution: the share of source points with a target point
// within the gate, the RMS point-to-plane distance of those pairs, and the information of
// T_target_source (each pair's residual whitened by the source point's depth noise) for a left
// perturbation, rotation first
struct IcpFit {
  double overlap = 0.0;
  double rmse_m = 0.0;
  Matrix6d information = Matrix6d::Zero();
};

IcpFit FitOf(const PointCloud& source,
             const IcpTarget& target,
             const Pose& T_target_source,
             double gate_m,
             const DepthNoiseModel& noise) {
  IcpFit fit;
  Matrix6d H = Matrix6d::Zero();
  double sum_r2 = 0.0;
  int count = 0;
  for (const Eigen::Vector3d& p_source : source) {
    const Eigen::Vector3d p = T_target_source * p_source;
    double d2 = 0.0;
    const int j = target.Nearest(p, gate_m * gate_m, &d2);
    if (j < 0) continue;
    const Eigen::Vector3d& n = target.normals()[j];
    if (n.isZero()) continue;
    const double r = n.dot(p - target.points()[j]);
    const double sigma = noise.DepthSigmaM(p_source.z());
    Vector6d J;
    J << p.cross(n), n;
    H += J * J.transpose() / (sigma * sigma);
    sum_r2 += r * r;
    ++count;
  }
  if (count == 0) return fit;
  fit.overlap = static_cast<double>(count) / static_cast<double>(source.size());
  fit.rmse_m = std::sqrt(sum_r2 / count);
  fit.information = H;
  return fit;
}

}  // namespace

FeatureAlignmentConfig LoopClosureConfig::DefaultFeatures() {
  FeatureAlignmentConfig features;
  features.min_inliers = 40;
  return features;
}

std::optional<std::string> LoopClosureConfig::Validate() const {
  if (min_keyframe_gap < 1) return "LoopClosureConfig::min_keyframe_gap must be >= 1";
  if (!(search_radius_m >= 0.0)) return "LoopClosureConfig::search_radius_m must be >= 0";
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg <= 180.0)) {
    return "LoopClosureConfig::max_view_angle_deg must be in (0, 180]";
  }
  if (max_near_candidates < 0) return "LoopClosureConfig::max_near_candidates must be >= 0";
  if (random_candidates < 0) return "LoopClosureConfig::random_candidates must be >= 0";
  if (auto e = features.Validate()) return "LoopClosureConfig::features: " + *e;
  if (icp_point_stride < 1) return "LoopClosureConfig::icp_point_stride must be >= 1";
  if (!(icp_gate_m > 0.0)) return "LoopClosureConfig::icp_gate_m must be > 0";
  if (icp_max_iterations < 1) return "LoopClosureConfig::icp_max_iterations must be >= 1";
  if (!(min_overlap >= 0.0 && min_overlap <= 1.0)) {
    return "LoopClosureConfig::min_overlap must be in [0, 1]";
  }
  if (!(max_rmse_m > 0.0)) return "LoopClosureConfig::max_rmse_m must be > 0";
  if (!(max_icp_correction_m > 0.0)) return "LoopClosureConfig::max_icp_correction_m must be > 0";
  if (!(max_icp_correction_deg > 0.0)) {
    return "LoopClosureConfig::max_icp_correction_deg must be > 0";
  }
  if (!(max_correction_m > 0.0)) return "LoopClosureConfig::max_correction_m must be > 0";
  if (!(drift_per_m >= 0.0)) return "LoopClosureConfig::drift_per_m must be >= 0";
  if (!(max_correction_deg > 0.0)) return "LoopClosureConfig::max_correction_deg must be > 0";
  if (!(drift_deg_per_m >= 0.0)) return "LoopClosureConfig::drift_deg_per_m must be >= 0";
  if (auto e = noise.Validate()) return "LoopClosureConfig::noise: " + *e;
  return std::nullopt;
}

std::vector<int> FindLoopCandidates(int current,
                                    const std::vector<Pose>& T_map_keyframes,
                                    const LoopClosureConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (current < 0 || current >= static_cast<int>(T_map_keyframes.size())) {
    throw std::invalid_argument("FindLoopCandidates: keyframe " + std::to_string(current) + " of " +
                                std::to_string(T_map_keyframes.size()));
  }
  const int last_older = current - config.min_keyframe_gap;
  if (last_older < 0) return {};
  const Pose& T_map_current = T_map_keyframes[static_cast<size_t>(current)];

  // the nearest older keyframes that look the same way
  std::vector<std::pair<double, int>> near;
  for (int k = 0; k <= last_older; ++k) {
    const Pose& T_map_k = T_map_keyframes[static_cast<size_t>(k)];
    const double distance_m = (T_map_k.translation() - T_map_current.translation()).norm();
    const double cos_view = T_map_k.linear().col(2).dot(T_map_current.linear().col(2));
    const double view_deg = std::acos(std::clamp(cos_view, -1.0, 1.0)) * 180.0 / std::numbers::pi;
    if (distance_m <= config.search_radius_m && view_deg <= config.max_view_angle_deg) {
      near.emplace_back(distance_m, k);
    }
  }
  std::sort(near.begin(), near.end());
  std::vector<int> candidates;
  for (size_t i = 0; i < near.size() && i < static_cast<size_t>(config.max_near_candidates); ++i) {
    candidates.push_back(near[i].second);
  }

  // and a seeded random sample of the rest
  std::vector<int> rest;
  for (int k = 0; k <= last_older; ++k) {
    if (std::find(candidates.begin(), candidates.end(), k) == candidates.end()) rest.push_back(k);
  }
  Rng rng(DeriveSeed(config.seed, static_cast<std::uint64_t>(current)));
  const size_t m = std::min(rest.size(), static_cast<size_t>(config.random_candidates));
  for (const size_t i : SampleIndices(rest.size(), m, &rng)) candidates.push_back(rest[i]);
  return candidates;
}

LoopClosure VerifyLoop(const Keyframe& from,
                       const Keyframe& to,
                       int from_id,
                       int to_id,
                       const Pose& T_from_to_estimate,
                       double path_length_m,
                       const LoopClosureConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  LoopClosure loop;
  loop.from = from_id;
  loop.to = to_id;
  loop.T_from_to = T_from_to_estimate;
  if (!from.features || !to.features) {
    loop.verdict = "no features";
    return loop;
  }

  // appearance and its geometry: ORB matches and RANSAC on their 3D points
  const FeatureAlignmentResult features =
      AlignFeatures(*to.features, *from.features, config.features);
  loop.feature_inliers = features.inliers;
  if (!features.success) {
    loop.verdict = "features: " + features.message;
    return loop;
  }

  // the surfaces: point-to-plane ICP of the two filtered clouds from the feature estimate
  FastIcpConfig icp;
  icp.metric = "point_to_plane";
  icp.association = "kdtree";
  icp.icp.max_correspondence_m = config.icp_gate_m;
  icp.icp.max_iterations = config.icp_max_iterations;
  icp.icp.transformation_epsilon = 1e-9;
  const PointCloud source = EveryNth(to.cloud, config.icp_point_stride);
  const IcpTarget target(EveryNth(from.cloud, config.icp_point_stride), icp);
  const IcpResult aligned = AlignIcpFast(source, target, features.T_target_source, icp);
  if (aligned.termination == IcpTermination::kNotRun ||
      aligned.termination == IcpTermination::kTooFewCorrespondences) {
    loop.verdict = "icp: too few correspondences";
    return loop;
  }
  loop.T_from_to = aligned.T_target_source;
  const IcpFit fit =
      FitOf(source, target, aligned.T_target_source, config.icp_gate_m, config.noise);
  loop.overlap = fit.overlap;
  loop.rmse_m = fit.rmse_m;
  loop.information = fit.information;

  // consistency: enough overlap, a tight fit, an ICP that agrees with the features, and a
  // correction of the estimate that the odometry's drift can explain
  const Pose icp_step = features.T_target_source.inverse() * aligned.T_target_source;
  const Pose correction = T_from_to_estimate.inverse() * aligned.T_target_source;
  const double max_correction_m = config.max_correction_m + config.drift_per_m * path_length_m;
  const double max_correction_deg =
      config.max_correction_deg + config.drift_deg_per_m * path_length_m;
  if (fit.overlap < config.min_overlap) {
    loop.verdict = "overlap " + std::to_string(fit.overlap);
  } else if (fit.rmse_m > config.max_rmse_m) {
    loop.verdict = "rmse " + std::to_string(fit.rmse_m) + " m";
  } else if (icp_step.translation().norm() > config.max_icp_correction_m ||
             AngleDeg(icp_step.linear()) > config.max_icp_correction_deg) {
    loop.verdict = "icp moved the feature estimate too far";
  } else if (correction.translation().norm() > max_correction_m ||
             AngleDeg(correction.linear()) > max_correction_deg) {
    loop.verdict = "correction of " + std::to_string(correction.translation().norm()) +
                   " m exceeds the drift bound";
  } else {
    loop.accepted = true;
    loop.verdict = "accepted";
  }
  return loop;
}

}  // namespace rgbdlab::slam
