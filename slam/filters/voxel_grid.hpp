#pragma once

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/filters/pass_through.hpp"

namespace rgbdlab::slam {

/// Parameters of VoxelDownsample().
struct VoxelGridConfig {
  double leaf_size_m = 0.02;  ///< Edge of the cubic voxels [m] (3DLM Table B.1). @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(leaf_size_m));
  }
};

/// Replaces the points of each occupied voxel by their centroid (pcl::VoxelGrid semantics).
///
/// Voxel (i, j, k) holds the points with floor(p / leaf_size_m) = (i, j, k). The output is ordered
/// as pcl::VoxelGrid orders it (by the voxel's linear index, x fastest, then y, then z), and the
/// result depends only on the input, not on thread count. Non-finite points are skipped.
/// @throws std::exception if the config is invalid or the cloud spans more than 2^62 voxels.
PointCloud VoxelDownsample(const PointCloud& cloud, const VoxelGridConfig& config = {});

/// VoxelDownsample(PassThrough(cloud, gate), config), without the intermediate cloud (the same
/// points, in the same order).
/// @throws std::exception if a config is invalid or the cloud spans more than 2^62 voxels.
PointCloud VoxelDownsample(const PointCloud& cloud,
                           const VoxelGridConfig& config,
                           const PassThroughConfig& gate);

}  // namespace rgbdlab::slam
