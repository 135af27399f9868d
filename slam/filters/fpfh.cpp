#include "slam/filters/fpfh.hpp"

#include <algorithm>
#include <stdexcept>

#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "slam/filters/voxel_grid.hpp"

namespace rgbdlab::slam {

std::optional<std::string> FpfhCloudConfig::Validate() const {
  if (!(voxel_size_m > 0.0)) return "FpfhCloudConfig::voxel_size_m must be > 0";
  if (auto error = outliers.Validate()) return "FpfhCloudConfig::outliers: " + *error;
  if (!(normal_radius_m > 0.0)) return "FpfhCloudConfig::normal_radius_m must be > 0";
  if (!(fpfh_radius_m > normal_radius_m)) {
    return "FpfhCloudConfig::fpfh_radius_m must be > normal_radius_m";
  }
  return std::nullopt;
}

FpfhCloud ComputeFpfhCloud(const PointCloud& cloud, const FpfhCloudConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  // voxelise, drop outliers, then normals and FPFH by radius search (3DLM Figure 4.14)
  PointCloud reduced = VoxelDownsample(cloud, VoxelGridConfig{.leaf_size_m = config.voxel_size_m});
  if (config.remove_outliers) reduced = RemoveStatisticalOutliers(reduced, config.outliers);
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  FpfhCloud out;
  for (const Eigen::Vector3d& p : reduced) {
    const Eigen::Vector3f f = p.cast<float>();
    points->push_back(pcl::PointXYZ(f.x(), f.y(), f.z()));
    out.points.push_back(f.cast<double>());
  }
  if (out.points.empty()) return out;
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> normal_estimation;
  normal_estimation.setInputCloud(points);
  normal_estimation.setSearchMethod(tree);
  normal_estimation.setRadiusSearch(config.normal_radius_m);
  normal_estimation.compute(*normals);
  pcl::PointCloud<pcl::FPFHSignature33> features;
  pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(points);
  fpfh.setInputNormals(normals);
  fpfh.setSearchMethod(tree);
  fpfh.setRadiusSearch(config.fpfh_radius_m);
  fpfh.compute(features);
  out.fpfh.resize(features.size());
  for (size_t i = 0; i < features.size(); ++i) {
    std::copy(features[i].histogram, features[i].histogram + 33, out.fpfh[i].begin());
  }
  return out;
}

}  // namespace rgbdlab::slam
