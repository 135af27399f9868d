#pragma once

/// FPFH feature clouds for SAC-IA (Rusu et al. 2009), computed by PCL behind a PCL-free header.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "slam/filters/outlier_removal.hpp"

namespace rgbdlab::slam {

/// Parameters of ComputeFpfhCloud() (the feature side of 3DLM Table B.2).
struct FpfhCloudConfig {
  double voxel_size_m = 0.06;           ///< The cloud is voxelised first [m]. @pre > 0.
  bool remove_outliers = true;          ///< Statistical outlier removal after the voxel grid.
  StatisticalOutlierConfig outliers{};  ///< k 50, 1 sigma.
  double normal_radius_m = 0.2;         ///< Normal estimation search radius [m]. @pre > 0.
  double fpfh_radius_m = 0.3;           ///< FPFH search radius [m]. @pre > normal_radius_m.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
};

/// A feature cloud: the voxelised (and outlier-filtered) points with one FPFH descriptor each.
struct FpfhCloud {
  PointCloud points;                        ///< Same frame as the input, float-rounded [m].
  std::vector<std::array<float, 33>> fpfh;  ///< One per point (11 bins per angle feature).
};

/// Voxel grid, outlier removal, then pcl::NormalEstimation and pcl::FPFHEstimation by radius
/// search, exactly as AlignSacIaIcp() computes its features.
/// @throws std::exception if the config is invalid.
FpfhCloud ComputeFpfhCloud(const PointCloud& cloud, const FpfhCloudConfig& config = {});

}  // namespace rgbdlab::slam
