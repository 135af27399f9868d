// pcl::SampleConsensusInitialAlignment with FPFH features, then ICP.
#include "slam/registration/sac_ia.hpp"

#include <cstdlib>
#include <stdexcept>

#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/ia_ransac.h>
#include <pcl/search/kdtree.h>

#include "slam/filters/voxel_grid.hpp"
#include "slam/registration/fast_icp.hpp"

namespace rgbdlab::slam {

namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

struct FeatureCloud {
  PclCloud::Ptr points;
  Features::Ptr features;
};

// voxelise, drop outliers, then normals and FPFH by radius search (3DLM Figure 4.14)
FeatureCloud ComputeFeatures(const PointCloud& cloud, const SacIaConfig& config) {
  PointCloud reduced = VoxelDownsample(cloud, VoxelGridConfig{.leaf_size_m = config.voxel_size_m});
  if (config.remove_outliers) reduced = RemoveStatisticalOutliers(reduced, config.outliers);

  FeatureCloud out;
  out.points = pcl::make_shared<PclCloud>();
  for (const Eigen::Vector3d& p : reduced) {
    const Eigen::Vector3f f = p.cast<float>();
    out.points->push_back(pcl::PointXYZ(f.x(), f.y(), f.z()));
  }
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> normal_estimation;
  normal_estimation.setInputCloud(out.points);
  normal_estimation.setSearchMethod(tree);
  normal_estimation.setRadiusSearch(config.normal_radius_m);
  normal_estimation.compute(*normals);

  out.features = pcl::make_shared<Features>();
  pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(out.points);
  fpfh.setInputNormals(normals);
  fpfh.setSearchMethod(tree);
  fpfh.setRadiusSearch(config.fpfh_radius_m);
  fpfh.compute(*out.features);
  return out;
}

}  // namespace

std::optional<std::string> SacIaConfig::Validate() const {
  if (!(voxel_size_m > 0.0)) return "SacIaConfig::voxel_size_m must be > 0";
  if (auto error = outliers.Validate()) return "SacIaConfig::outliers: " + *error;
  if (!(normal_radius_m > 0.0)) return "SacIaConfig::normal_radius_m must be > 0";
  if (!(fpfh_radius_m > normal_radius_m)) {
    return "SacIaConfig::fpfh_radius_m must be > normal_radius_m";
  }
  if (!(min_sample_distance_m >= 0.0)) return "SacIaConfig::min_sample_distance_m must be >= 0";
  if (!(max_correspondence_m > 0.0)) return "SacIaConfig::max_correspondence_m must be > 0";
  if (max_iterations < 1) return "SacIaConfig::max_iterations must be >= 1";
  if (num_samples < 3) return "SacIaConfig::num_samples must be >= 3";
  if (correspondence_randomness < 1) return "SacIaConfig::correspondence_randomness must be >= 1";
  if (auto error = icp.Validate()) return "SacIaConfig::icp: " + *error;
  if (icp_backend != "pcl" && icp_backend != "fast") {
    return "SacIaConfig::icp_backend must be \"pcl\" or \"fast\", got \"" + icp_backend + "\"";
  }
  return std::nullopt;
}

SacIaResult AlignSacIaIcp(const PointCloud& source,
                          const PointCloud& target,
                          const Pose& guess,
                          const SacIaConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  SacIaResult result;
  result.T_target_source_initial = guess;
  result.icp.T_target_source = guess;
  if (source.empty() || target.empty()) return result;

  // features of the source (moved by the guess) and of the target
  PointCloud source_guess;
  source_guess.reserve(source.size());
  for (const Eigen::Vector3d& p : source) source_guess.push_back(guess * p);
  const FeatureCloud src = ComputeFeatures(source_guess, config);
  const FeatureCloud tgt = ComputeFeatures(target, config);
  result.source_features = static_cast<int>(src.points->size());
  result.target_features = static_cast<int>(tgt.points->size());

  // initial alignment; PCL samples with std::rand(), so seed it here
  if (src.points->size() >= static_cast<size_t>(config.num_samples) &&
      tgt.points->size() >= static_cast<size_t>(config.num_samples)) {
    pcl::SampleConsensusInitialAlignment<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> sac;
    sac.setInputSource(src.points);
    sac.setSourceFeatures(src.features);
    sac.setInputTarget(tgt.points);
    sac.setTargetFeatures(tgt.features);
    sac.setMinSampleDistance(static_cast<float>(config.min_sample_distance_m));
    sac.setMaxCorrespondenceDistance(config.max_correspondence_m);
    sac.setMaximumIterations(config.max_iterations);
    sac.setNumberOfSamples(config.num_samples);
    sac.setCorrespondenceRandomness(config.correspondence_randomness);
    std::srand(static_cast<unsigned>(config.seed));
    PclCloud aligned;
    sac.align(aligned);
    Pose T_sac = Pose::Identity();
    T_sac.matrix() = sac.getFinalTransformation().cast<double>();
    T_sac.linear() = Eigen::Quaterniond(T_sac.linear()).normalized().toRotationMatrix();
    result.T_target_source_initial = T_sac * guess;
    result.initial_fitness = sac.getFitnessScore();
  }

  // refine on the full clouds
  if (config.icp_backend == "pcl") {
    result.icp = AlignIcpPcl(source, target, result.T_target_source_initial, config.icp);
  } else {
    FastIcpConfig fast;
    fast.icp = config.icp;
    result.icp = AlignIcpFast(source, target, result.T_target_source_initial, fast);
  }
  return result;
}

}  // namespace rgbdlab::slam
