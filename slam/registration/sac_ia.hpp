#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/filters/outlier_removal.hpp"
#include "slam/registration/icp.hpp"

namespace rgbdlab::slam {

/// Parameters of AlignSacIaIcp(): 3DLM's "SAC-IA + ICP" registration (3DLM section 4.2.4).
struct SacIaConfig {
  double voxel_size_m =
      0.06;  ///< Feature clouds are voxelised first [m] (3DLM Table B.2). @pre > 0.
  bool remove_outliers = true;  ///< Statistical outlier removal on the feature clouds (Table B.2).
  StatisticalOutlierConfig outliers{};  ///< k 50, 1 sigma (3DLM Table B.2).
  double normal_radius_m =
      0.2;                     ///< Normal estimation search radius [m] (3DLM Table B.2). @pre > 0.
  double fpfh_radius_m = 0.3;  ///< FPFH search radius [m] (3DLM Table B.2). @pre > normal_radius_m.
  /// Minimum pairwise distance of the sampled source points [m] (3DLM Table B.3). @pre >= 0.
  double min_sample_distance_m = 0.4;
  /// Correspondence gate of SAC-IA's error metric [m] (3DLM Table B.3 writes 0.3 * 0.3 m^2: PCL
  /// squares it). @pre > 0.
  double max_correspondence_m = 0.3;
  int max_iterations = 1000;  ///< SAC-IA iterations [1] (3DLM Table B.3). @pre >= 1.
  int num_samples = 3;        ///< Points sampled per hypothesis [1] (PCL default). @pre >= 3.
  /// Candidates among the nearest features from which a correspondence is drawn [1] (PCL
  /// default). @pre >= 1.
  int correspondence_randomness = 10;
  /// Seed of SAC-IA's sampling. PCL draws with std::rand(), so AlignSacIaIcp() calls
  /// std::srand(seed) right before the alignment: the result repeats on the same C library, but
  /// std::rand() is process-global, so do not run two SAC-IA alignments concurrently.
  std::uint64_t seed = 0;
  IcpConfig icp{};  ///< The refining ICP on the full clouds (3DLM Table B.4).
  /// Refine with "pcl" (AlignIcpPcl, as 3DLM) or "fast" (AlignIcpFast, point_to_plane).
  std::string icp_backend = "pcl";

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(voxel_size_m));
    a->Visit(RGBDLAB_NVP(remove_outliers));
    a->Visit(RGBDLAB_NVP(outliers));
    a->Visit(RGBDLAB_NVP(normal_radius_m));
    a->Visit(RGBDLAB_NVP(fpfh_radius_m));
    a->Visit(RGBDLAB_NVP(min_sample_distance_m));
    a->Visit(RGBDLAB_NVP(max_correspondence_m));
    a->Visit(RGBDLAB_NVP(max_iterations));
    a->Visit(RGBDLAB_NVP(num_samples));
    a->Visit(RGBDLAB_NVP(correspondence_randomness));
    a->Visit(RGBDLAB_NVP(seed));
    a->Visit(RGBDLAB_NVP(icp));
    a->Visit(RGBDLAB_NVP(icp_backend));
  }
};

/// Outcome of AlignSacIaIcp().
struct SacIaResult {
  Pose T_target_source_initial = Pose::Identity();  ///< SAC-IA's alignment, before ICP.
  double initial_fitness =
      -1.0;                  ///< PCL fitness of the SAC-IA alignment on the feature clouds [m^2].
  int source_features = -1;  ///< Points (= FPFH descriptors) of the source feature cloud.
  int target_features = -1;  ///< ... of the target feature cloud.
  IcpResult icp;             ///< The refinement; icp.T_target_source is the final answer.
};

/// SAC-IA with FPFH features (pcl::SampleConsensusInitialAlignment, Rusu et al. 2009), then ICP
/// from its result, on the full clouds. Features are computed on voxelised (and outlier-filtered)
/// copies; normals and FPFH by PCL with radius search.
/// @param guess applied to the source before the features are matched; the answer includes it.
/// @throws std::exception if the config is invalid.
SacIaResult AlignSacIaIcp(const PointCloud& source,
                          const PointCloud& target,
                          const Pose& guess,
                          const SacIaConfig& config = {});

}  // namespace rgbdlab::slam
