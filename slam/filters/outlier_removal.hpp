#pragma once

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of RemoveStatisticalOutliers().
struct StatisticalOutlierConfig {
  int mean_k = 50;  ///< Neighbours per point for the mean distance [1] (3DLM Table B.1). @pre >= 1.
  double stddev_mul =
      1.0;  ///< Threshold = mean + stddev_mul * stddev [1] (3DLM Table B.1). @pre finite.
  /// Run pcl::StatisticalOutlierRemoval itself (single precision), the baseline, instead of
  /// rgbdlab's (exact k nearest neighbours on a cell grid, TBB, double precision).
  bool use_pcl = false;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(mean_k));
    a->Visit(RGBDLAB_NVP(stddev_mul));
    a->Visit(RGBDLAB_NVP(use_pcl));
  }
};

/// Statistical outlier removal (Rusu 2009; pcl::StatisticalOutlierRemoval semantics).
///
/// For each point, the mean distance to its mean_k nearest neighbours (itself excluded) is
/// computed; over all points these have a mean mu and a sample standard deviation sigma; points
/// whose mean distance exceeds mu + stddev_mul * sigma are dropped. Input order is kept;
/// non-finite points are dropped. rgbdlab's version runs in parallel and its result does not
/// depend on the thread count.
/// @throws std::exception if the config is invalid.
PointCloud RemoveStatisticalOutliers(const PointCloud& cloud,
                                     const StatisticalOutlierConfig& config = {});

}  // namespace rgbdlab::slam
