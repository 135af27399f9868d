#include "slam/mapping/mapper_3dlm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "core/io/trajectory_io.hpp"
#include "core/random.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/mapping/colorize.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/rigid_fit.hpp"
#include "slam/search/kd_tree.hpp"

namespace rgbdlab::slam {

namespace {

PointCloud TransformCloud(const PointCloud& cloud, const Pose& T_to_from) {
  PointCloud out;
  out.reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) out.push_back(T_to_from * p);
  return out;
}

std::string FrameName(const SensorFrame& frame) {
  return "frame " + std::to_string(frame.index) + " (t = " + io::FormatNsAsSeconds(frame.stamp_ns) +
         " s)";
}

// the k target features nearest to `query` in FPFH space (squared L2, as FLANN's L2_Simple),
// by ascending distance, ties by index
std::vector<int> NearestFeatures(const std::array<float, 33>& query,
                                 const std::vector<std::array<float, 33>>& target,
                                 int k) {
  std::vector<std::pair<float, int>> d(target.size());
  for (size_t j = 0; j < target.size(); ++j) {
    float sum = 0.0f;
    for (int b = 0; b < 33; ++b) {
      const float diff = query[static_cast<size_t>(b)] - target[j][static_cast<size_t>(b)];
      sum += diff * diff;
    }
    d[j] = {std::isnan(sum) ? std::numeric_limits<float>::infinity() : sum, static_cast<int>(j)};
  }
  const auto m = static_cast<std::ptrdiff_t>(std::min(d.size(), static_cast<size_t>(k)));
  std::partial_sort(d.begin(), d.begin() + m, d.end());
  std::vector<int> out;
  for (std::ptrdiff_t i = 0; i < m; ++i) out.push_back(d[static_cast<size_t>(i)].second);
  return out;
}

}  // namespace

FpfhCloudConfig FpfhConfigOf(const SacIaConfig& config) {
  return {.voxel_size_m = config.voxel_size_m,
          .remove_outliers = config.remove_outliers,
          .outliers = config.outliers,
          .normal_radius_m = config.normal_radius_m,
          .fpfh_radius_m = config.fpfh_radius_m};
}

namespace {

// a uniform index in [0, n) (PCL's getRandomIndex, on our Rng)
size_t RandomIndex(Rng* rng, size_t n) {
  return std::min(n - 1, static_cast<size_t>(rng->Uniform() * static_cast<double>(n)));
}

// pcl::SampleConsensusInitialAlignment::computeTransformation with an identity guess
Pose SampleConsensusAlignment(const FpfhCloud& src,
                              const FpfhCloud& tgt,
                              const KdTree& tgt_tree,
                              const SacIaConfig& config) {
  Rng rng(config.seed);
  const size_t ns = src.points.size();
  const auto nr_samples = static_cast<size_t>(config.num_samples);
  const double gate_d2 = config.max_correspondence_m * config.max_correspondence_m;
  double min_sample_distance = config.min_sample_distance_m;
  std::vector<std::vector<int>> similar(ns);  // nearest features, computed on first use
  std::vector<size_t> samples;
  PointCloud sample_points(nr_samples);
  PointCloud corresponding_points(nr_samples);
  Pose best = Pose::Identity();
  double lowest_error = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    // samples far enough apart; the distance is halved after 3 n misses in a row (as PCL)
    samples.clear();
    size_t misses = 0;
    while (samples.size() < nr_samples) {
      const size_t candidate = RandomIndex(&rng, ns);
      bool valid = true;
      for (const size_t s : samples) {
        if (s == candidate ||
            (src.points[candidate] - src.points[s]).norm() < min_sample_distance) {
          valid = false;
          break;
        }
      }
      if (valid) {
        samples.push_back(candidate);
        misses = 0;
      } else if (++misses >= 3 * ns) {
        min_sample_distance *= 0.5;
        misses = 0;
      }
    }

    // each sample's correspondence: one of its nearest target features, at random
    for (size_t i = 0; i < nr_samples; ++i) {
      std::vector<int>& nearest = similar[samples[i]];
      if (nearest.empty()) {
        nearest = NearestFeatures(src.fpfh[samples[i]], tgt.fpfh, config.correspondence_randomness);
      }
      const int j = nearest[RandomIndex(&rng, nearest.size())];
      sample_points[i] = src.points[samples[i]];
      corresponding_points[i] = tgt.points[static_cast<size_t>(j)];
    }
    const Pose T = FitRigid(sample_points, corresponding_points);

    // truncated error of all source features; a sum already >= the lowest cannot win
    double error = 0.0;
    for (size_t i = 0; i < ns && error < lowest_error; ++i) {
      double d2 = gate_d2;
      if (tgt_tree.Nearest(T * src.points[i], gate_d2, &d2) < 0) d2 = gate_d2;
      error += d2 / gate_d2;
    }
    if (error < lowest_error) {
      lowest_error = error;
      best = T;
    }
  }
  return best;
}

}  // namespace

SacIaResult AlignSacIaIcpFast(const PointCloud& source,
                              const PointCloud& target,
                              const FpfhCloud& target_features,
                              const SacIaConfig& config,
                              const IcpStageConfig& refine) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (const auto error = refine.Validate()) throw std::invalid_argument(*error);
  SacIaResult result;
  if (source.empty() || target.empty()) return result;

  // features of the source; the initial alignment when both sides have enough of them
  const FpfhCloud source_features = ComputeFpfhCloud(source, FpfhConfigOf(config));
  result.source_features = static_cast<int>(source_features.points.size());
  result.target_features = static_cast<int>(target_features.points.size());
  if (source_features.points.size() >= static_cast<size_t>(config.num_samples) &&
      target_features.points.size() >= static_cast<size_t>(config.num_samples)) {
    const KdTree target_tree(target_features.points);
    result.T_target_source_initial =
        SampleConsensusAlignment(source_features, target_features, target_tree, config);
    result.initial_fitness =
        ComputeFitness(source_features.points, target_tree, result.T_target_source_initial);
  }

  // refine on the full clouds, with the gates of sac_ia.icp
  IcpStageConfig icp = refine;
  icp.icp = config.icp;
  result.icp = AlignIcp(source, target, result.T_target_source_initial, icp);
  return result;
}

std::optional<std::string> Mapper3dlmConfig::Validate() const {
  if (auto e = depth_to_cloud.Validate()) return "Mapper3dlmConfig::depth_to_cloud: " + *e;
  if (auto e = filters.Validate()) return "Mapper3dlmConfig::filters: " + *e;
  if (!std::isfinite(tilt_offset_deg)) return "Mapper3dlmConfig::tilt_offset_deg must be finite";
  if (registration != "icp" && registration != "sac_ia_icp") {
    return "Mapper3dlmConfig::registration must be \"icp\" or \"sac_ia_icp\", got \"" +
           registration + "\"";
  }
  if (auto e = icp.Validate()) return "Mapper3dlmConfig::icp: " + *e;
  if (auto e = sac_ia.Validate()) return "Mapper3dlmConfig::sac_ia: " + *e;
  if (sac_ia_backend != "fast" && sac_ia_backend != "pcl") {
    return "Mapper3dlmConfig::sac_ia_backend must be \"fast\" or \"pcl\", got \"" + sac_ia_backend +
           "\"";
  }
  if (auto e = decision.Validate()) return "Mapper3dlmConfig::decision: " + *e;
  if (auto e = map.Validate()) return "Mapper3dlmConfig::map: " + *e;
  return std::nullopt;
}

Mapper3dlm::Mapper3dlm(const Mapper3dlmConfig& config)
    : config_(config), decision_rule_(config.decision), map_(config.map) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  trajectory_.parent_frame = "map";
}

Pose Mapper3dlm::PriorPose(const SensorFrame& frame) {
  // the source is fixed by the first frame: localizer, else odometry
  if (prior_source_ == PriorSource::kUnknown) {
    if (frame.T_map_body_localizer) {
      prior_source_ = PriorSource::kLocalizer;
    } else if (frame.T_odom_body) {
      prior_source_ = PriorSource::kOdometry;
    } else {
      throw std::runtime_error(FrameName(frame) +
                               " has neither a localizer nor an odometry pose; the 3dlm pipeline "
                               "needs a pose prior (localizer.txt or odometry.txt in the dataset)");
    }
  }
  const std::optional<Pose>& T_map_body =
      prior_source_ == PriorSource::kLocalizer ? frame.T_map_body_localizer : frame.T_odom_body;
  if (!T_map_body) {
    throw std::runtime_error(
        FrameName(frame) + " has no " +
        (prior_source_ == PriorSource::kLocalizer ? "localizer" : "odometry") +
        " pose, which the run's first frame had; the 3dlm pipeline needs one for every frame");
  }
  // T_K^G = T_R^G T_K^R T_offset (3DLM Figures 4.10 and 4.11)
  const double omega_rad = config_.tilt_offset_deg * std::numbers::pi / 180.0;
  const Pose T_offset(Eigen::AngleAxisd(omega_rad, Eigen::Vector3d::UnitX()));
  return *T_map_body * frame.T_body_camera * T_offset;
}

IcpResult Mapper3dlm::Register(const PointCloud& cloud_map) {
  // ICP from the prior (3DLM 4.2.3)
  const IcpResult icp = AlignIcp(cloud_map, last_included_map_, Pose::Identity(), config_.icp);
  if (config_.registration != "sac_ia_icp" || decision_rule_.IsAcceptable(icp.fitness)) return icp;
  // a second guess from SAC-IA on FPFH features, refined by ICP (3DLM 4.2.4)
  if (config_.sac_ia_backend == "pcl") {
    return AlignSacIaIcp(cloud_map, last_included_map_, Pose::Identity(), config_.sac_ia).icp;
  }
  // the target's features serve every registration until the next cloud enters the map
  if (!target_features_) {
    target_features_ = ComputeFpfhCloud(last_included_map_, FpfhConfigOf(config_.sac_ia));
  }
  return AlignSacIaIcpFast(
             cloud_map, last_included_map_, *target_features_, config_.sac_ia, config_.icp)
      .icp;
}

FrameStats Mapper3dlm::Process(const SensorFrame& frame) {
  FrameStats stats;
  stats.index = frame.index;
  stats.stamp_ns = frame.stamp_ns;

  // pose prior from the localizer (3DLM 4.2.2)
  const Pose T_map_camera_prior = PriorPose(frame);

  // filter the camera-frame cloud (3DLM 4.1)
  const PointCloud points = DepthToCloud(frame, config_.depth_to_cloud);
  const PointCloud filtered = ApplyFilterChain(points, config_.filters, frame.index);
  stats.points_in = static_cast<int>(points.size());
  stats.points_used = static_cast<int>(filtered.size());
  if (filtered.empty()) return stats;  // skipped: nothing to register or map

  // move it to the map frame with the prior
  const PointCloud cloud_map = TransformCloud(filtered, T_map_camera_prior);

  // the first cloud starts the map (3DLM 4.2.1); later ones are registered and decided on
  Pose T_corrected_prior = Pose::Identity();
  if (last_included_map_.empty()) {
    stats.decision = FrameDecision::kAccepted;
  } else {
    const IcpResult registration = Register(cloud_map);
    stats.fitness = registration.fitness;
    stats.iterations = registration.iterations;
    stats.decision = decision_rule_.Decide(registration.fitness);
    if (stats.decision == FrameDecision::kAccepted) {
      T_corrected_prior = registration.T_target_source;
    }
  }
  const Pose T_map_camera = T_corrected_prior * T_map_camera_prior;
  trajectory_.Append(frame.stamp_ns, T_map_camera);
  if (stats.decision == FrameDecision::kRejected) return stats;

  // insert (forced clouds at their prior pose); the map stays voxelized (3DLM "Final Process")
  map_.Insert(filtered, ColorsFromImage(filtered, frame), T_map_camera);
  // the included cloud is the next target (3DLM "Prepare next iteration")
  last_included_map_ = TransformCloud(filtered, T_map_camera);
  target_features_.reset();
  return stats;
}

}  // namespace rgbdlab::slam
