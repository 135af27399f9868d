#pragma once

/// The per-cloud filtering of 3DLM (paper 001, section 4.1, Table B.1), each step switchable.

#include <cstdint>
#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/filters/mls.hpp"
#include "slam/filters/outlier_removal.hpp"
#include "slam/filters/pass_through.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/mapping/frame_stats.hpp"

namespace rgbdlab::slam {

/// Parameters of ApplyFilterChain(): the steps run in this order, each when enabled.
struct FilterChainConfig {
  bool pass_through_enabled = true;          ///< Step 1 (3DLM 4.1.1).
  PassThroughConfig pass_through;            ///< z in [0, 6] m (3DLM Table B.1).
  bool voxel_grid_enabled = true;            ///< Step 2 (3DLM 4.1.2).
  VoxelGridConfig voxel_grid;                ///< 2 cm (3DLM Table B.1).
  bool outlier_removal_enabled = true;       ///< Step 3 (3DLM 4.1.3).
  StatisticalOutlierConfig outlier_removal;  ///< k = 50, 1 sigma (3DLM Table B.1).
  bool mls_enabled = true;                   ///< Step 4 (3DLM 4.1.4).
  MlsConfig mls;                             ///< See MlsConfig on its radius.
  /// Clouds still larger than this after the steps are randomly thinned to it [points] (3DLM
  /// 4.1.5 keeps clouds under 50 000 points by "a second filtering process", which it does not
  /// specify; ours is uniform random sampling). 0 disables the cap. @pre >= 0.
  int max_points = 50000;
  std::uint64_t seed = 0;  ///< Seed of that thinning, mixed with the frame index.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(pass_through_enabled));
    a->Visit(RGBDLAB_NVP(pass_through));
    a->Visit(RGBDLAB_NVP(voxel_grid_enabled));
    a->Visit(RGBDLAB_NVP(voxel_grid));
    a->Visit(RGBDLAB_NVP(outlier_removal_enabled));
    a->Visit(RGBDLAB_NVP(outlier_removal));
    a->Visit(RGBDLAB_NVP(mls_enabled));
    a->Visit(RGBDLAB_NVP(mls));
    a->Visit(RGBDLAB_NVP(max_points));
    a->Visit(RGBDLAB_NVP(seed));
  }
};

/// Runs pass-through, voxel grid, statistical outlier removal and MLS smoothing (those enabled)
/// on a camera-frame cloud, then caps its size. `frame_index` varies the seed of the cap. `work`,
/// when given, adds the points into each step (filter_points for pass-through, voxel grid and the
/// cap; neighbour_searches for outlier removal and MLS).
/// @throws std::exception if the config is invalid.
PointCloud ApplyFilterChain(const PointCloud& cloud_camera,
                            const FilterChainConfig& config,
                            std::uint64_t frame_index = 0,
                            WorkCounts* work = nullptr);

}  // namespace rgbdlab::slam
