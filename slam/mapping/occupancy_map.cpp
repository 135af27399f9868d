#include "slam/mapping/occupancy_map.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <octomap/OcTree.h>

namespace rgbdlab::slam {

std::optional<std::string> OccupancyMapConfig::Validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return "OccupancyMapConfig::resolution_m must be finite and > 0";
  }
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) {
    return "OccupancyMapConfig::max_range_m must be finite and > 0";
  }
  if (point_stride < 1) return "OccupancyMapConfig::point_stride must be >= 1";
  return std::nullopt;
}

std::string BuildOccupancyMapBt(const std::vector<OccupancyScan>& scans,
                                const OccupancyMapConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  octomap::OcTree tree(config.resolution_m);

  for (const OccupancyScan& scan : scans) {
    // every point_stride-th finite point, moved into the map frame
    octomap::Pointcloud points_map;
    points_map.reserve(scan.points_camera.size() / static_cast<size_t>(config.point_stride) + 1);
    for (size_t i = 0; i < scan.points_camera.size();
         i += static_cast<size_t>(config.point_stride)) {
      const Eigen::Vector3d& p_camera = scan.points_camera[i];
      if (!p_camera.allFinite()) continue;
      const Eigen::Vector3d p = scan.T_map_camera * p_camera;
      points_map.push_back(
          static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }

    // ray casting from the camera: free along each ray, occupied at its end, truncated at range
    const Eigen::Vector3d origin = scan.T_map_camera.translation();
    tree.insertPointCloud(points_map,
                          octomap::point3d(static_cast<float>(origin.x()),
                                           static_cast<float>(origin.y()),
                                           static_cast<float>(origin.z())),
                          config.max_range_m,
                          /*lazy_eval=*/false,
                          config.discretize);
  }

  // OctoMap's binary .bt as OcTree::writeBinary writes it: maximum likelihood, pruned, the header
  // of AbstractOccupancyOcTree::writeBinaryConst, then the nodes. Written here because Debian's
  // liboctomap prints " done." to stderr from writeBinary. The resolution is written in the
  // shortest form that reads back exactly.
  tree.toMaxLikelihood();
  tree.prune();
  char resolution[32];
  const auto [end, ec] =
      std::to_chars(resolution, resolution + sizeof(resolution), tree.getResolution());
  if (ec != std::errc()) throw std::runtime_error("BuildOccupancyMapBt: cannot format resolution");
  std::ostringstream bytes;
  bytes << "# Octomap OcTree binary file\n"
        << "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        << "id " << tree.getTreeType() << "\n"
        << "size " << tree.size() << "\n"
        << "res " << std::string_view(resolution, static_cast<size_t>(end - resolution)) << "\n"
        << "data\n";
  tree.writeBinaryData(bytes);
  if (!bytes) throw std::runtime_error("BuildOccupancyMapBt: writing the tree failed");
  return bytes.str();
}

}  // namespace rgbdlab::slam
