#include "slam/filters/voxel_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rgbdlab::slam {

namespace {

// sorts (key, index) pairs whose indices ascend by key, keeping the index order within a key,
// which is std::sort of the pairs; an LSD radix sort when the keys fit 32 bits
void SortByKeyStable(std::vector<std::pair<std::uint64_t, std::uint32_t>>* keys,
                     std::uint64_t max_key) {
  if (max_key >= (std::uint64_t{1} << 32) || keys->size() < 4096) {
    std::sort(keys->begin(), keys->end());
    return;
  }
  // pack key (high half) and index (low half): one 64-bit word per point
  std::vector<std::uint64_t> packed(keys->size());
  for (size_t i = 0; i < keys->size(); ++i) {
    packed[i] = ((*keys)[i].first << 32) | (*keys)[i].second;
  }
  std::vector<std::uint64_t> buffer(packed.size());
  constexpr int kBits = 11;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;
  int key_bits = 0;
  while (key_bits < 32 && (max_key >> key_bits) != 0) ++key_bits;
  // stable passes over the key bits, least significant first
  for (int shift = 32; shift < 32 + key_bits; shift += kBits) {
    std::vector<size_t> count(kMask + 2, 0);
    for (const std::uint64_t w : packed) ++count[((w >> shift) & kMask) + 1];
    for (size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
    for (const std::uint64_t w : packed) buffer[count[(w >> shift) & kMask]++] = w;
    packed.swap(buffer);
  }
  for (size_t i = 0; i < keys->size(); ++i) {
    (*keys)[i] = {packed[i] >> 32, static_cast<std::uint32_t>(packed[i] & 0xffffffffu)};
  }
}

// VoxelDownsample() of the points of `cloud` for which keep(p) holds (finite ones only)
template <typename Keep>
PointCloud VoxelDownsampleIf(const PointCloud& cloud, const VoxelGridConfig& config, Keep keep) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const double inverse_leaf = 1.0 / config.leaf_size_m;
  if (cloud.size() >= static_cast<size_t>(std::numeric_limits<std::uint32_t>::max())) {
    throw std::invalid_argument("VoxelDownsample: too many points");
  }
  using Voxel = Eigen::Matrix<std::int64_t, 3, 1>;
  const double kLimit = 4.0e18;  // well inside int64
  const auto voxel_of = [&](const Eigen::Vector3d& p) {
    Voxel v;
    for (int d = 0; d < 3; ++d) v[d] = static_cast<std::int64_t>(std::floor(p[d] * inverse_leaf));
    return v;
  };

  // the bounding box of the voxel coordinates of the kept points
  Voxel lo = Voxel::Constant(std::numeric_limits<std::int64_t>::max());
  Voxel hi = Voxel::Constant(std::numeric_limits<std::int64_t>::lowest());
  size_t count = 0;
  for (const Eigen::Vector3d& p : cloud) {
    if (!p.allFinite() || !keep(p)) continue;
    if (!((p * inverse_leaf).cwiseAbs().maxCoeff() < kLimit)) {
      throw std::invalid_argument("VoxelDownsample: point too far");
    }
    const Voxel v = voxel_of(p);
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    ++count;
  }
  if (count == 0) return {};

  // linear index as pcl::VoxelGrid computes it: x fastest, then y, then z
  const Voxel extent = hi - lo + Voxel::Ones();
  const double cells = static_cast<double>(extent[0]) * static_cast<double>(extent[1]) *
                       static_cast<double>(extent[2]);
  if (!(cells < 4.0e18)) {
    char text[200];
    std::snprintf(text,
                  sizeof(text),
                  "VoxelDownsampleConfig::leaf_size_m %g m: the cloud spans %.3g voxels of that "
                  "size, more than 4e18 (use a larger leaf size)",
                  config.leaf_size_m,
                  cells);
    throw std::invalid_argument(text);
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
  keys.reserve(count);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud[i];
    if (!p.allFinite() || !keep(p)) continue;
    const Voxel c = voxel_of(p) - lo;
    const auto key = static_cast<std::uint64_t>(c[0] + extent[0] * (c[1] + extent[1] * c[2]));
    keys.emplace_back(key, static_cast<std::uint32_t>(i));
  }
  // by key, input order within a key (the indices are unique, so the order is fully determined)
  SortByKeyStable(&keys, static_cast<std::uint64_t>(cells - 1.0));

  // one centroid per run of equal keys, summed in input order
  PointCloud out;
  for (size_t begin = 0; begin < keys.size();) {
    size_t end = begin;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (end < keys.size() && keys[end].first == keys[begin].first) {
      sum += cloud[keys[end].second];
      ++end;
    }
    out.push_back(sum / static_cast<double>(end - begin));
    begin = end;
  }
  return out;
}

}  // namespace

std::optional<std::string> VoxelGridConfig::Validate() const {
  if (!(leaf_size_m > 0.0) || !std::isfinite(leaf_size_m)) {
    return "VoxelGridConfig::leaf_size_m must be > 0 and finite";
  }
  return std::nullopt;
}

PointCloud VoxelDownsample(const PointCloud& cloud, const VoxelGridConfig& config) {
  return VoxelDownsampleIf(cloud, config, [](const Eigen::Vector3d&) { return true; });
}

PointCloud VoxelDownsample(const PointCloud& cloud,
                           const VoxelGridConfig& config,
                           const PassThroughConfig& gate) {
  if (const auto error = gate.Validate()) throw std::invalid_argument(*error);
  const int axis = gate.axis[0] - 'x';
  return VoxelDownsampleIf(cloud, config, [&](const Eigen::Vector3d& p) {
    return p[axis] >= gate.min_m && p[axis] <= gate.max_m;
  });
}

}  // namespace rgbdlab::slam
