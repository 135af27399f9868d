#include "slam/mapping/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rgbdlab::slam {

namespace {

constexpr double kMaxKey = 1073741824.0;  // 2^30: keys stay far from int overflow

Rgb8 MeanColor(const Eigen::Vector3d& sum_rgb, std::int64_t count) {
  const Eigen::Vector3d mean = sum_rgb / static_cast<double>(count);
  Rgb8 c;
  for (int i = 0; i < 3; ++i) {
    c[i] = static_cast<std::uint8_t>(std::clamp(std::lround(mean[i]), 0L, 255L));
  }
  return c;
}

}  // namespace

std::optional<std::string> VoxelMapConfig::Validate() const {
  if (!(voxel_size_m > 0.0) || !std::isfinite(voxel_size_m)) {
    return "VoxelMapConfig::voxel_size_m must be finite and > 0";
  }
  return std::nullopt;
}

std::size_t VoxelKeyHash::operator()(const Eigen::Vector3i& key) const {
  // splitmix64 finaliser over the packed 21-bit components
  std::uint64_t z = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.x())) << 42) ^
                    (static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.y())) << 21) ^
                    static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.z()));
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::size_t>(z ^ (z >> 31));
}

VoxelMap::VoxelMap(const VoxelMapConfig& config, std::size_t max_voxels)
    : config_(config), max_voxels_(max_voxels) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (max_voxels < 1 || max_voxels > kMaxVoxels) {
    throw std::invalid_argument("VoxelMap: max_voxels must be in [1, " +
                                std::to_string(kMaxVoxels) + "]");
  }
}

void VoxelMap::Clear() {
  voxels_.clear();
  slots_.clear();
}

std::size_t VoxelMap::FirstSlot(const Eigen::Vector3i& key) {
  // the 4 x 4 x 4 voxels of a block share 64 consecutive slots: the neighbouring voxels that
  // neighbouring pixels fall into are found in cache lines that are already loaded
  const Eigen::Vector3i block(key.x() >> 2, key.y() >> 2, key.z() >> 2);
  const std::size_t offset =
      static_cast<std::size_t>((key.x() & 3) | (key.y() & 3) << 2 | (key.z() & 3) << 4);
  return VoxelKeyHash{}(block) << 6 | offset;
}

VoxelMap::Voxel& VoxelMap::FindOrAdd(const Eigen::Vector3i& key) {
  if (2 * (voxels_.size() + 1) > slots_.size()) Grow();
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t s = FirstSlot(key) & mask;; s = (s + 1) & mask) {
    Slot& slot = slots_[s];
    if (slot.index < 0) {
      if (voxels_.size() >= max_voxels_) ThrowFull();
      slot = {key, static_cast<std::int32_t>(voxels_.size())};
      voxels_.push_back(Voxel{.key = key});
      return voxels_.back();
    }
    if (slot.key == key) return voxels_[static_cast<std::size_t>(slot.index)];
  }
}

void VoxelMap::ThrowFull() const {
  char text[240];
  std::snprintf(text,
                sizeof(text),
                "VoxelMapConfig::voxel_size_m %g m: the map would hold more than %zu voxels of "
                "that size (the limit; docs/bad_input.md): use a larger voxel size",
                config_.voxel_size_m,
                max_voxels_);
  throw std::length_error(text);
}

void VoxelMap::Grow() {
  slots_.assign(std::max<std::size_t>(1024, 2 * slots_.size()), Slot{});
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = 0; i < voxels_.size(); ++i) {
    std::size_t s = FirstSlot(voxels_[i].key) & mask;
    while (slots_[s].index >= 0) s = (s + 1) & mask;
    slots_[s] = {voxels_[i].key, static_cast<std::int32_t>(i)};
  }
}

bool VoxelMap::KeyOf(const Eigen::Vector3d& p_map,
                     double voxel_size_m,
                     Eigen::Vector3i* key) const {
  const Eigen::Vector3d scaled = p_map * (1.0 / voxel_size_m);  // as pcl::VoxelGrid
  for (int i = 0; i < 3; ++i) {
    const double f = std::floor(scaled[i]);
    if (!(std::abs(f) < kMaxKey)) return false;  // also false for NaN
    (*key)[i] = static_cast<int>(f);
  }
  return true;
}

void VoxelMap::Insert(const PointCloud& points_camera,
                      const std::vector<Rgb8>& colors,
                      const Pose& T_map_camera) {
  if (!colors.empty() && colors.size() != points_camera.size()) {
    throw std::invalid_argument("VoxelMap::Insert: " + std::to_string(colors.size()) +
                                " colours for " + std::to_string(points_camera.size()) + " points");
  }
  // consecutive points that fall into one voxel (neighbouring pixels of a depth image mostly
  // do) are summed first and enter the hash table once
  Voxel run;
  Eigen::Vector3i run_key = Eigen::Vector3i::Zero();
  const auto flush = [&] {
    if (run.count == 0) return;
    Voxel& voxel = FindOrAdd(run_key);
    voxel.sum_m += run.sum_m;
    voxel.sum_rgb += run.sum_rgb;
    voxel.count += run.count;
    voxel.color_count += run.color_count;
    run = Voxel{};
  };
  for (std::size_t i = 0; i < points_camera.size(); ++i) {
    const Eigen::Vector3d p_map = T_map_camera * points_camera[i];
    Eigen::Vector3i key;
    if (!KeyOf(p_map, config_.voxel_size_m, &key)) continue;
    if (key != run_key) {
      flush();
      run_key = key;
    }
    run.sum_m += p_map;
    ++run.count;
    if (!colors.empty()) {
      run.sum_rgb += colors[i].cast<double>();
      ++run.color_count;
    }
  }
  flush();
}

void VoxelMap::Revoxelize(double voxel_size_m) {
  VoxelMapConfig config = config_;
  config.voxel_size_m = voxel_size_m;
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);

  // each voxel moves, sums and all, into the new voxel holding its centroid (in the order the
  // voxels were first hit)
  const std::vector<Voxel> old_voxels = std::move(voxels_);
  Clear();
  for (const Voxel& voxel : old_voxels) {
    const Eigen::Vector3d centroid = voxel.sum_m / static_cast<double>(voxel.count);
    Eigen::Vector3i key;
    if (!KeyOf(centroid, voxel_size_m, &key)) continue;
    Voxel& merged = FindOrAdd(key);
    merged.sum_m += voxel.sum_m;
    merged.sum_rgb += voxel.sum_rgb;
    merged.count += voxel.count;
    merged.color_count += voxel.color_count;
  }
  config_ = config;
}

MapCloud VoxelMap::Export() const {
  // a fixed order (z, y, x) that does not depend on the hash table
  std::vector<const Voxel*> entries;
  entries.reserve(voxels_.size());
  bool any_color = false;
  for (const Voxel& voxel : voxels_) {
    entries.push_back(&voxel);
    any_color = any_color || voxel.color_count > 0;
  }
  std::sort(entries.begin(), entries.end(), [](const Voxel* a, const Voxel* b) {
    const Eigen::Vector3i& ka = a->key;
    const Eigen::Vector3i& kb = b->key;
    if (ka.z() != kb.z()) return ka.z() < kb.z();
    if (ka.y() != kb.y()) return ka.y() < kb.y();
    return ka.x() < kb.x();
  });

  MapCloud out;
  out.points.reserve(entries.size());
  if (any_color) out.colors.reserve(entries.size());
  for (const Voxel* entry : entries) {
    const Voxel& voxel = *entry;
    out.points.push_back(voxel.sum_m / static_cast<double>(voxel.count));
    if (!any_color) continue;
    out.colors.push_back(voxel.color_count > 0 ? MeanColor(voxel.sum_rgb, voxel.color_count)
                                               : Rgb8(128, 128, 128));
  }
  return out;
}

}  // namespace rgbdlab::slam
