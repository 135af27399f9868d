#include "slam/filters/mls.hpp"

#include <stdexcept>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>

namespace rgbdlab::slam {

std::optional<std::string> MlsConfig::Validate() const {
  if (!(search_radius_m > 0.0) || !std::isfinite(search_radius_m)) {
    return "MlsConfig::search_radius_m must be > 0 and finite";
  }
  if (polynomial_order < 0 || polynomial_order > 4) {
    return "MlsConfig::polynomial_order must be in [0, 4]";
  }
  return std::nullopt;
}

PointCloud SmoothMls(const PointCloud& cloud,
                     const MlsConfig& config,
                     std::vector<Eigen::Vector3d>* normals) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (normals != nullptr) normals->clear();
  if (cloud.empty()) return {};

  auto input = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  input->reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) {
    if (p.allFinite())
      input->push_back(
          pcl::PointXYZ(p.cast<float>().x(), p.cast<float>().y(), p.cast<float>().z()));
  }

  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal> mls;
  mls.setInputCloud(input);
  mls.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  mls.setSearchRadius(config.search_radius_m);
  mls.setPolynomialOrder(config.polynomial_order);
  mls.setComputeNormals(config.compute_normals);
  pcl::PointCloud<pcl::PointNormal> output;
  mls.process(output);

  PointCloud out;
  out.reserve(output.size());
  for (const pcl::PointNormal& p : output) {
    out.emplace_back(p.x, p.y, p.z);
    if (normals != nullptr && config.compute_normals) {
      normals->emplace_back(p.normal_x, p.normal_y, p.normal_z);
    }
  }
  return out;
}

}  // namespace rgbdlab::slam
