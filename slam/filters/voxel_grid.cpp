#include "slam/filters/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rgbdlab::slam {

std::optional<std::string> VoxelGridConfig::Validate() const {
  if (!(leaf_size_m > 0.0) || !std::isfinite(leaf_size_m)) {
    return "VoxelGridConfig::leaf_size_m must be > 0 and finite";
  }
  return std::nullopt;
}

PointCloud VoxelDownsample(const PointCloud& cloud, const VoxelGridConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const double inverse_leaf = 1.0 / config.leaf_size_m;

  // integer voxel coordinates and their bounding box
  std::vector<Eigen::Vector3d> finite;
  finite.reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) {
    if (p.allFinite()) finite.push_back(p);
  }
  if (finite.empty()) return {};
  const double kLimit = 4.0e18;  // well inside int64
  std::vector<Eigen::Matrix<std::int64_t, 3, 1>> voxel(finite.size());
  Eigen::Matrix<std::int64_t, 3, 1> lo =
      Eigen::Matrix<std::int64_t, 3, 1>::Constant(std::numeric_limits<std::int64_t>::max());
  Eigen::Matrix<std::int64_t, 3, 1> hi =
      Eigen::Matrix<std::int64_t, 3, 1>::Constant(std::numeric_limits<std::int64_t>::lowest());
  for (size_t i = 0; i < finite.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      const double f = std::floor(finite[i][d] * inverse_leaf);
      if (!(std::abs(f) < kLimit)) throw std::invalid_argument("VoxelDownsample: point too far");
      voxel[i][d] = static_cast<std::int64_t>(f);
    }
    lo = lo.cwiseMin(voxel[i]);
    hi = hi.cwiseMax(voxel[i]);
  }

  // linear index as pcl::VoxelGrid computes it: x fastest, then y, then z
  const Eigen::Matrix<std::int64_t, 3, 1> extent =
      hi - lo + Eigen::Matrix<std::int64_t, 3, 1>::Ones();
  const double cells = static_cast<double>(extent[0]) * static_cast<double>(extent[1]) *
                       static_cast<double>(extent[2]);
  if (!(cells < 4.0e18)) {
    throw std::invalid_argument("VoxelDownsample: the cloud spans too many voxels of " +
                                std::to_string(config.leaf_size_m) + " m");
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(finite.size());
  for (size_t i = 0; i < finite.size(); ++i) {
    const Eigen::Matrix<std::int64_t, 3, 1> c = voxel[i] - lo;
    const auto key = static_cast<std::uint64_t>(c[0] + extent[0] * (c[1] + extent[1] * c[2]));
    keys[i] = {key, static_cast<std::uint32_t>(i)};
  }
  // (key, index) pairs are unique, so the sorted order is fully determined
  std::sort(keys.begin(), keys.end());

  // one centroid per run of equal keys, summed in input order
  PointCloud out;
  for (size_t begin = 0; begin < keys.size();) {
    size_t end = begin;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (end < keys.size() && keys[end].first == keys[begin].first) {
      sum += finite[keys[end].second];
      ++end;
    }
    out.push_back(sum / static_cast<double>(end - begin));
    begin = end;
  }
  return out;
}

}  // namespace rgbdlab::slam
