#pragma once

/// The occupancy map of RESULT/map.bt (INTERFACE.md): an OctoMap octree (Hornung et al.,
/// "OctoMap: an efficient probabilistic 3D mapping framework based on octrees", 2013) built by
/// casting each keyframe's points from its camera: the cells a ray crosses are observed free, the
/// cell it ends in occupied. OctoMap itself stays in the .cpp; the tree leaves as the bytes of
/// its binary .bt format, which octovis, octomap_server and OctoMap's tools read.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of BuildOccupancyMapBt().
struct OccupancyMapConfig {
  /// Edge of the octree's leaf cells [m] (OctoMap's resolution; ours: 5 cm, the Kinect's depth
  /// noise at 3 m). @pre > 0.
  double resolution_m = 0.05;
  /// Rays longer than this are truncated here [m]: the cells up to it are free and no cell is
  /// occupied at their end (OctoMap's maxrange; ours: beyond 4 m the Kinect's disparity steps
  /// exceed the cells). @pre > 0.
  double max_range_m = 4.0;
  /// Cast every n-th point of each keyframe (in the order of its cloud) [1]. @pre >= 1.
  int point_stride = 1;
  /// Snap the points to their cells first and cast one ray per occupied cell (OctoMap's
  /// discretize, computeDiscreteUpdate): far faster on dense clouds; range truncation then
  /// applies to the cell centre.
  bool discretize = true;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(resolution_m));
    a->Visit(RGBDLAB_NVP(max_range_m));
    a->Visit(RGBDLAB_NVP(point_stride));
    a->Visit(RGBDLAB_NVP(discretize));
  }
};

/// One view cast into the occupancy map.
struct OccupancyScan {
  /// Ray end points in the camera frame [m]; viewed, not owned. Non-finite points are skipped.
  std::span<const Eigen::Vector3d> points_camera;
  /// The camera's pose in the map frame; its origin is where every ray of the view starts.
  Pose T_map_camera = Pose::Identity();
};

/// Builds an OctoMap octree (octomap::OcTree, OctoMap's default sensor model: hit 0.7, miss 0.4,
/// clamping 0.12 / 0.97) in the map frame from `scans`, in order, each with insertPointCloud
/// (free space along every ray, occupied at its end, occupied winning within one scan), and
/// returns it serialised in OctoMap's binary .bt format (OcTree::writeBinary: maximum-likelihood
/// free / occupied, pruned). No scans give an empty tree.
/// @throws std::exception if the config is invalid.
std::string BuildOccupancyMapBt(const std::vector<OccupancyScan>& scans,
                                const OccupancyMapConfig& config = {});

}  // namespace rgbdlab::slam
