#include "evaluation/metrics/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rgbdlab::eval {

ErrorStats ComputeErrorStats(const std::vector<double>& errors) {
  ErrorStats stats;
  stats.n = static_cast<int>(errors.size());
  if (errors.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    stats.rmse = stats.mean = stats.median = stats.std = stats.min = stats.max = stats.sse = nan;
    return stats;
  }
  const double n = static_cast<double>(errors.size());
  double sum = 0.0;
  double sse = 0.0;
  for (const double e : errors) {
    sum += e;
    sse += e * e;
  }
  stats.sse = sse;
  stats.rmse = std::sqrt(sse / n);
  stats.mean = sum / n;

  // population variance from the deviations, as numpy.std does
  double var = 0.0;
  for (const double e : errors) var += (e - stats.mean) * (e - stats.mean);
  stats.std = std::sqrt(var / n);

  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t mid = sorted.size() / 2;
  stats.median = sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  stats.min = sorted.front();
  stats.max = sorted.back();
  return stats;
}

ErrorStats ScaleErrorStats(const ErrorStats& stats, double factor) {
  ErrorStats out = stats;
  out.rmse *= factor;
  out.mean *= factor;
  out.median *= factor;
  out.std *= factor;
  out.min *= factor;
  out.max *= factor;
  out.sse *= factor * factor;
  return out;
}

}  // namespace rgbdlab::eval
