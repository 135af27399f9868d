#pragma once

#include <vector>

namespace rgbdlab::eval {

/// Summary statistics of a list of non-negative errors, as numpy prints them in the TUM scripts.
/// Every field is NaN when the list is empty.
struct ErrorStats {
  int n = 0;          ///< Number of errors.
  double rmse = 0;    ///< sqrt(sum(e^2) / n).
  double mean = 0;    ///< sum(e) / n.
  double median = 0;  ///< numpy median: the middle value, or the mean of the two middle ones.
  double std = 0;     ///< Population standard deviation (numpy ddof = 0).
  double min = 0;     ///< Smallest error.
  double max = 0;     ///< Largest error.
  double sse = 0;     ///< sum(e^2).
};

/// Computes ErrorStats of `errors` (in whatever unit they are).
ErrorStats ComputeErrorStats(const std::vector<double>& errors);

/// Returns `stats` with every value (not n) multiplied by `factor`, and sse by factor^2.
ErrorStats ScaleErrorStats(const ErrorStats& stats, double factor);

}  // namespace rgbdlab::eval
