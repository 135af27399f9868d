#include "slam/mapping/filter_chain.hpp"

#include <stdexcept>

#include "core/random.hpp"
#include "slam/filters/random_sampling.hpp"

namespace rgbdlab::slam {

std::optional<std::string> FilterChainConfig::Validate() const {
  if (auto e = pass_through.Validate()) return "FilterChainConfig::pass_through: " + *e;
  if (auto e = voxel_grid.Validate()) return "FilterChainConfig::voxel_grid: " + *e;
  if (auto e = outlier_removal.Validate()) return "FilterChainConfig::outlier_removal: " + *e;
  if (auto e = mls.Validate()) return "FilterChainConfig::mls: " + *e;
  if (max_points < 0) return "FilterChainConfig::max_points must be >= 0";
  return std::nullopt;
}

PointCloud ApplyFilterChain(const PointCloud& cloud_camera,
                            const FilterChainConfig& config,
                            std::uint64_t frame_index,
                            WorkCounts* work) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  WorkCounts counted;
  PointCloud cloud;
  if (config.pass_through_enabled || config.voxel_grid_enabled) {
    counted.filter_points += static_cast<std::int64_t>(cloud_camera.size());
  }

  // pass-through on depth, voxel grid, outlier removal, smoothing (3DLM Figure 4.1); the first
  // two run as one pass when both are on (the same points, without the intermediate cloud)
  if (config.pass_through_enabled && config.voxel_grid_enabled) {
    cloud = VoxelDownsample(cloud_camera, config.voxel_grid, config.pass_through);
  } else if (config.pass_through_enabled) {
    cloud = PassThrough(cloud_camera, config.pass_through);
  } else if (config.voxel_grid_enabled) {
    cloud = VoxelDownsample(cloud_camera, config.voxel_grid);
  } else {
    cloud = cloud_camera;
  }
  if (config.outlier_removal_enabled && !cloud.empty()) {
    counted.neighbour_searches += static_cast<std::int64_t>(cloud.size());
    cloud = RemoveStatisticalOutliers(cloud, config.outlier_removal);
  }
  if (config.mls_enabled && !cloud.empty()) {
    counted.neighbour_searches += static_cast<std::int64_t>(cloud.size());
    cloud = SmoothMls(cloud, config.mls);
  }

  // the size cap of 3DLM 4.1.5
  if (config.max_points > 0 && cloud.size() > static_cast<size_t>(config.max_points)) {
    RandomSamplingConfig cap;
    cap.target_count = config.max_points;
    cap.seed = DeriveSeed(config.seed, frame_index);
    counted.filter_points += static_cast<std::int64_t>(cloud.size());
    cloud = RandomSample(cloud, cap);
  }
  if (work != nullptr) *work += counted;
  return cloud;
}

}  // namespace rgbdlab::slam
