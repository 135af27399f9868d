#include "slam/mapping/sac_ia_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/geometry/gate_distance.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/random.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/rigid_fit.hpp"

namespace rgbdlab::slam {

namespace {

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
                              const geometry::KdTree& tgt_tree,
                              const SacIaConfig& config) {
  Rng rng(config.seed);
  const size_t ns = src.points.size();
  const auto nr_samples = static_cast<size_t>(config.num_samples);
  const double gate_d2 = config.max_correspondence_m * config.max_correspondence_m;
  const geometry::GateDistance gate(tgt.points, config.max_correspondence_m);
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

    // truncated error of all source features; a sum already >= the lowest cannot win. The
    // sum of lower bounds comes first: when it reaches the lowest (less a margin for the
    // rounding of either sum), no search is needed to know that T loses
    const double rule_out = lowest_error * (1.0 + 1e-9);
    double bound = 0.0;
    for (size_t i = 0; i < ns && bound < rule_out; ++i) {
      bound += gate.LowerBoundSq(T * src.points[i]) / gate_d2;
    }
    if (bound >= rule_out) continue;
    double error = 0.0;
    for (size_t i = 0; i < ns && error < lowest_error; ++i) {
      const Eigen::Vector3d p = T * src.points[i];
      double d2 = gate_d2;
      if (gate.LowerBoundSq(p) < gate_d2 && tgt_tree.Nearest(p, gate_d2, &d2) < 0) d2 = gate_d2;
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
                              const IcpStageConfig& refine,
                              const IcpTarget* refine_target) {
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
    const geometry::KdTree target_tree(target_features.points);
    result.T_target_source_initial =
        SampleConsensusAlignment(source_features, target_features, target_tree, config);
    result.initial_fitness =
        ComputeFitness(source_features.points, target_tree, result.T_target_source_initial);
  }

  // refine on the full clouds, with the gates of sac_ia.icp
  IcpStageConfig icp = refine;
  icp.icp = config.icp;
  result.icp =
      refine_target != nullptr && icp.backend == "fast"
          ? AlignIcpFast(source, *refine_target, result.T_target_source_initial, icp.fast())
          : AlignIcp(source, target, result.T_target_source_initial, icp);
  return result;
}

}  // namespace rgbdlab::slam
