#include "sim/robot/speed_stats.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace rgbdlab::sim {

namespace {

constexpr double kRotThresholdDps = 10.0;  // 3DLM Table 5.10

void MeanStd(const std::vector<double>& x, double* mean, double* std_dev) {
  double sum = 0.0;
  for (double v : x) sum += v;
  *mean = sum / static_cast<double>(x.size());
  double sq = 0.0;
  for (double v : x) sq += (v - *mean) * (v - *mean);
  *std_dev = std::sqrt(sq / static_cast<double>(x.size()));
}

}  // namespace

SpeedStats ComputeSpeedStats(const std::vector<Eigen::Vector2d>& speeds, double max_linear_mps) {
  SpeedStats s;
  s.samples = static_cast<int>(speeds.size());
  if (speeds.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.linear_mean_mps = s.linear_std_mps = s.linear_above_half_max_pct = nan;
    s.angular_mean_dps = s.angular_std_dps = s.angular_above_10dps_pct = nan;
    return s;
  }
  std::vector<double> v, w;
  int above_half = 0, above_rot = 0;
  for (const Eigen::Vector2d& sample : speeds) {
    v.push_back(std::abs(sample[0]));
    w.push_back(std::abs(sample[1]) * 180.0 / std::numbers::pi);
    if (v.back() > 0.5 * max_linear_mps) ++above_half;
    if (w.back() > kRotThresholdDps) ++above_rot;
  }
  MeanStd(v, &s.linear_mean_mps, &s.linear_std_mps);
  MeanStd(w, &s.angular_mean_dps, &s.angular_std_dps);
  s.linear_above_half_max_pct = std::isfinite(max_linear_mps)
                                    ? 100.0 * above_half / static_cast<double>(speeds.size())
                                    : std::numeric_limits<double>::quiet_NaN();
  s.angular_above_10dps_pct = 100.0 * above_rot / static_cast<double>(speeds.size());
  return s;
}

}  // namespace rgbdlab::sim
