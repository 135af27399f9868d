#include "slam/filters/outlier_removal.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "slam/search/kd_tree.hpp"

namespace rgbdlab::slam {

std::optional<std::string> StatisticalOutlierConfig::Validate() const {
  if (mean_k < 1) return "StatisticalOutlierConfig::mean_k must be >= 1";
  if (!std::isfinite(stddev_mul)) return "StatisticalOutlierConfig::stddev_mul must be finite";
  return std::nullopt;
}

PointCloud RemoveStatisticalOutliers(const PointCloud& cloud,
                                     const StatisticalOutlierConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  PointCloud finite;
  finite.reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) {
    if (p.allFinite()) finite.push_back(p);
  }
  if (finite.size() < 2) return finite;
  const KdTree tree(finite);

  // mean distance of each point to its k nearest neighbours, the point itself excluded
  std::vector<double> mean_dist(finite.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, finite.size()), [&](const auto& range) {
    std::vector<int> indices;
    std::vector<double> d2;
    for (size_t i = range.begin(); i != range.end(); ++i) {
      tree.Knn(finite[i], config.mean_k + 1, &indices, &d2);
      double sum = 0.0;
      for (size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(d2[j]);
      mean_dist[i] = d2.size() > 1 ? sum / static_cast<double>(d2.size() - 1) : 0.0;
    }
  });

  // global statistics, summed in index order for determinism
  double sum = 0.0;
  double sq_sum = 0.0;
  for (const double d : mean_dist) {
    sum += d;
    sq_sum += d * d;
  }
  const double n = static_cast<double>(mean_dist.size());
  const double mean = sum / n;
  const double variance = (sq_sum - sum * sum / n) / (n - 1.0);
  const double threshold = mean + config.stddev_mul * std::sqrt(std::max(variance, 0.0));

  PointCloud out;
  out.reserve(finite.size());
  for (size_t i = 0; i < finite.size(); ++i) {
    if (mean_dist[i] <= threshold) out.push_back(finite[i]);
  }
  return out;
}

}  // namespace rgbdlab::slam
