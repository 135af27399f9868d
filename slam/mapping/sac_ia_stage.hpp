#pragma once

/// SAC-IA + ICP for the mappers: PCL's SAC-IA algorithm on rgbdlab's search, refined by the ICP
/// stage (IcpStageConfig's backend).

#include "core/types.hpp"
#include "slam/filters/fpfh.hpp"
#include "slam/mapping/icp_stage.hpp"
#include "slam/registration/sac_ia.hpp"

namespace rgbdlab::slam {

/// The feature parameters of a SacIaConfig.
FpfhCloudConfig FpfhConfigOf(const SacIaConfig& config);

/// rgbdlab's SAC-IA + ICP: pcl::SampleConsensusInitialAlignment's algorithm (samples at least
/// min_sample_distance_m apart, each matched to one of its correspondence_randomness nearest
/// target features, a rigid fit, kept when its truncated error sum
/// sum min(d^2, max_correspondence_m^2) / max_correspondence_m^2 is the lowest so far) with
/// rgbdlab's seeded Rng instead of std::rand, an exact k-d tree instead of FLANN, and a sum
/// that stops once it exceeds the best one (the same decision). The refinement is AlignIcp()
/// with `refine` from the SAC-IA pose. Deterministic; safe to run concurrently.
/// @param target_features ComputeFpfhCloud(target, FpfhConfigOf(config)), to be reused.
/// @param refine_target IcpTarget(target, refine.fast()), to be reused by a fast refinement;
/// null to build it inside.
/// @throws std::exception if a config is invalid.
SacIaResult AlignSacIaIcpFast(const PointCloud& source,
                              const PointCloud& target,
                              const FpfhCloud& target_features,
                              const SacIaConfig& config,
                              const IcpStageConfig& refine,
                              const IcpTarget* refine_target = nullptr);

}  // namespace rgbdlab::slam
