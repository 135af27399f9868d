#include "slam/filters/bionic_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/random.hpp"
#include "slam/filters/random_sampling.hpp"

namespace rgbdlab::slam {

std::optional<std::string> BionicFilterConfig::Validate() const {
  if (!(beta_m > 0.0) || !std::isfinite(beta_m)) return "BionicFilterConfig::beta_m must be > 0";
  if (!(a_m >= 0.0)) return "BionicFilterConfig::a_m must be >= 0";
  if (!(b_m > a_m) || !std::isfinite(b_m)) return "BionicFilterConfig::b_m must be > a_m";
  if (num_bands < 1) return "BionicFilterConfig::num_bands must be >= 1";
  return std::nullopt;
}

double BionicWeight(double depth_m, const BionicFilterConfig& config) {
  // eq. (3) of paper 000; clamped at 0 in case b > beta
  if (!(depth_m > config.a_m && depth_m < config.b_m)) return 0.0;
  const double r = depth_m / config.beta_m;
  return std::max(0.0, 1.0 - r * r);
}

PointCloud BionicDepthFilter(const PointCloud& cloud_camera,
                             const BionicFilterConfig& config,
                             BionicFilterSummary* summary) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const int num_bands = config.num_bands;
  const double width_m = (config.b_m - config.a_m) / num_bands;

  // assign each point inside (a, b) to its band
  std::vector<std::vector<size_t>> members(static_cast<size_t>(num_bands));
  std::vector<double> depth_sum(static_cast<size_t>(num_bands), 0.0);
  int outside = 0;
  for (size_t i = 0; i < cloud_camera.size(); ++i) {
    const double d = cloud_camera[i].z();
    if (!(d > config.a_m && d < config.b_m) || !cloud_camera[i].allFinite()) {
      ++outside;
      continue;
    }
    const int band = std::min(num_bands - 1, static_cast<int>((d - config.a_m) / width_m));
    members[static_cast<size_t>(band)].push_back(i);
    depth_sum[static_cast<size_t>(band)] += d;
  }

  // per band: keep the fraction h(mean depth) of its points, eqs. (5)-(7) of paper 000
  std::vector<char> keep(cloud_camera.size(), 0);
  std::vector<BionicBand> bands(static_cast<size_t>(num_bands));
  for (int b = 0; b < num_bands; ++b) {
    const auto& in_band = members[static_cast<size_t>(b)];
    BionicBand& band = bands[static_cast<size_t>(b)];
    band.lower_m = config.a_m + b * width_m;
    band.upper_m = b + 1 == num_bands ? config.b_m : config.a_m + (b + 1) * width_m;
    band.points_in = static_cast<int>(in_band.size());
    if (in_band.empty()) continue;
    band.mean_depth_m = depth_sum[static_cast<size_t>(b)] / static_cast<double>(in_band.size());
    band.keep_fraction = BionicWeight(band.mean_depth_m, config);
    const auto m =
        static_cast<size_t>(std::llround(band.keep_fraction * static_cast<double>(in_band.size())));
    band.points_kept = static_cast<int>(m);
    Rng rng(DeriveSeed(config.seed, static_cast<std::uint64_t>(b)));
    for (const size_t j : SampleIndices(in_band.size(), m, &rng)) keep[in_band[j]] = 1;
  }

  PointCloud out;
  for (size_t i = 0; i < cloud_camera.size(); ++i) {
    if (keep[i]) out.push_back(cloud_camera[i]);
  }
  if (summary != nullptr) {
    summary->points_in = static_cast<int>(cloud_camera.size());
    summary->points_outside = outside;
    summary->points_kept = static_cast<int>(out.size());
    summary->bands = std::move(bands);
  }
  return out;
}

}  // namespace rgbdlab::slam
