#include "sim/sensors/kinect_noise.hpp"

#include <algorithm>

namespace rgbdlab::sim {

const NormalQuantiles& NormalQuantiles::Get() {
  static const NormalQuantiles table;
  return table;
}

NormalQuantiles::NormalQuantiles() {
  // quantiles by bisection of Phi(x) = erfc(-x / sqrt 2) / 2
  for (int i = 0; i <= kN; ++i) {
    const double p = std::clamp(static_cast<double>(i) / kN, 0.25 / kN, 1.0 - 0.25 / kN);
    double lo = -10.0, hi = 10.0;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? lo : hi) = mid;
    }
    x_[i] = 0.5 * (lo + hi);
  }
  // variance of the piecewise-linear quantile function, exactly: mean of a^2 + ab + b^2 over 3
  double var = 0.0;
  for (int i = 0; i < kN; ++i) {
    var += (x_[i] * x_[i] + x_[i] * x_[i + 1] + x_[i + 1] * x_[i + 1]) / 3.0;
  }
  const double scale = 1.0 / std::sqrt(var / kN);
  for (double& x : x_) x *= scale;
}

}  // namespace rgbdlab::sim
