#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/cell_table.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/icp.hpp"

namespace rgbdlab::slam {

/// Parameters of AlignIcpFast().
struct FastIcpConfig {
  IcpConfig icp{};  ///< Gates and stopping rules, the same as the reference's (3DLM Table B.4).
  /// Error metric: "point_to_plane" (one Gauss-Newton step per iteration, target normals) or
  /// "point_to_point" (closed-form SVD per iteration, as PCL).
  std::string metric = "point_to_plane";
  /// Neighbours used to estimate each target normal by PCA [1] (ours; 10 on 2 cm voxels spans
  /// about 4 cm). Only used by point_to_plane. @pre >= 3.
  int normal_neighbors = 10;
  /// Correspondence search: "kdtree" (exact nearest target point, as PCL) or "projective" (the
  /// nearest among the target pixels around where the source point projects, KinectFusion style;
  /// needs an IcpTarget built from a PixelCloud, and a small motion between the frames).
  std::string association = "kdtree";
  int projective_window_px = 2;  ///< Half size of the projective search window [px]. @pre >= 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(icp));
    a->Visit(RGBDLAB_NVP(metric));
    a->Visit(RGBDLAB_NVP(normal_neighbors));
    a->Visit(RGBDLAB_NVP(association));
    a->Visit(RGBDLAB_NVP(projective_window_px));
  }
};

/// The target side of AlignIcpFast(): points, their k-d tree and (for point_to_plane) normals.
/// Build it once and align many sources against it; immutable, so safe to share across threads.
class IcpTarget {
 public:
  /// Builds the search structure (and normals when config.metric needs them).
  /// @throws std::exception if the config is invalid.
  IcpTarget(const PointCloud& points, const FastIcpConfig& config);
  /// Builds the target from a camera-frame cloud that remembers its pixels (DepthToPixelCloud of
  /// the target frame), which also enables projective association; K is that frame's camera.
  /// @throws std::exception if the config is invalid or a pixel lies outside K's image.
  IcpTarget(const PixelCloud& cloud, const CameraIntrinsics& K, const FastIcpConfig& config);

  /// Builds the target from an organised cloud (DepthToOrganizedCloud of the target frame): the
  /// pixels that have a point and a normal, their normals, and no k-d tree, so only projective
  /// association works on it (KinectFusion's target; cheap enough to build for every frame).
  /// @throws std::exception if the config is invalid or the cloud does not match K's image.
  IcpTarget(const OrganizedCloud& cloud, const CameraIntrinsics& K, const FastIcpConfig& config);

  /// True when built from a PixelCloud or an OrganizedCloud (projective association possible).
  bool has_pixels() const { return !pixel_index_.empty(); }
  /// Index of the point at pixel (u, v), or -1; @pre has_pixels() and (u, v) inside the image.
  int PointAt(int u, int v) const { return pixel_index_[static_cast<size_t>(v) * K_.width + u]; }
  /// The camera of the PixelCloud (default intrinsics otherwise).
  const CameraIntrinsics& intrinsics() const { return K_; }

  const PointCloud& points() const { return points_; }
  /// One unit normal per point (zero where too few neighbours); empty for point_to_point.
  const std::vector<Eigen::Vector3d>& normals() const { return normals_; }
  /// False for a target built from an OrganizedCloud.
  bool has_tree() const { return tree_ != nullptr; }
  /// @pre has_tree().
  const geometry::KdTree& tree() const { return *tree_; }
  /// Index of the nearest target point to p with squared distance <= max_dist_sq [m^2], or -1;
  /// writes the squared distance to *dist_sq. Exact: the cell table answers searches within
  /// kTableSearchM (those of points that ICP's last iteration matched, bounded by that match,
  /// and most of the fitness's), the k-d tree the longer ones, and all of them where the cloud
  /// spans more than geometry::CellTable::kMaxCells of the table's cells. The two give the same
  /// distances, but of target points at exactly the same distance they may pick different ones.
  /// @pre has_tree().
  int Nearest(const Eigen::Vector3d& p, double max_dist_sq, double* dist_sq) const;
  /// The cells of the table [m]: about twice the 2 cm voxel spacing of the papers' clouds.
  static constexpr double kTableCellM = 0.04;
  /// The longest search the table answers [m], four of its cells: on the 3DLM corridor's turn it
  /// was faster than the tree up to about 20 cm (ICP's gate there is 15 cm), and 3 or 5 cm cells
  /// no faster. Any sizes give the same nearest distances, only at other speeds (and ties
  /// broken in another cell order).
  static constexpr double kTableSearchM = 0.16;

 private:
  PointCloud points_;
  std::vector<Eigen::Vector3d> normals_;
  std::shared_ptr<const geometry::KdTree> tree_;
  std::shared_ptr<const geometry::CellTable> near_;
  // pixel lookup of a projective target; @pre the points are set
  void IndexPixels(const std::vector<Eigen::Vector2i>& pixels, const CameraIntrinsics& K);

  CameraIntrinsics K_;
  std::vector<int> pixel_index_;  // (height x width), -1 where no point
};

/// The target point nearest to p (target camera frame) among the pixels within window_px of
/// where p projects, with squared distance <= max_dist_sq [m^2]: its index, or -1. Writes the
/// squared distance to *dist_sq. @pre target.has_pixels().
int ProjectiveNearest(const IcpTarget& target,
                      const Eigen::Vector3d& p,
                      int window_px,
                      double max_dist_sq,
                      double* dist_sq);

/// Unit surface normals by PCA of the k nearest neighbours (including the point itself); zero
/// vectors where fewer than 3 neighbours exist. Orientation is arbitrary. Parallel, deterministic.
std::vector<Eigen::Vector3d> EstimateNormals(const PointCloud& points,
                                             const geometry::KdTree& tree,
                                             int k);

/// rgbdlab's fast ICP: the same correspondences, gates and stopping rules as AlignIcpPcl() (the
/// PCL reference), in double precision, with the correspondence search and the normal equations
/// computed in parallel (TBB) and reduced in a fixed chunk order, so the result does not depend
/// on the thread count.
/// With projective association the fitness is ProjectiveFitness(), not PCL's.
/// @param guess initial T_target_source.
/// @throws std::exception if the config is invalid, or the target lacks what the config's
/// metric (normals) or association (pixels, or a k-d tree) needs. RGB-D frames with features
/// are aligned by AlignRgbd() (slam/registration/rgbd_alignment.hpp) instead.
IcpResult AlignIcpFast(const PointCloud& source,
                       const IcpTarget& target,
                       const Pose& guess,
                       const FastIcpConfig& config = {});

/// Convenience overload that builds the IcpTarget inside the call.
IcpResult AlignIcpFast(const PointCloud& source,
                       const PointCloud& target,
                       const Pose& guess,
                       const FastIcpConfig& config = {});

/// PCL's getFitnessScore() of `source` moved by T_target_source against `target`: the mean
/// squared nearest-neighbour distance [m^2] over the points whose nearest target is within
/// max_distance_m (0: no limit); -1 when no point counts.
double ComputeFitness(const PointCloud& source,
                      const geometry::KdTree& target_tree,
                      const Pose& T_target_source,
                      double max_distance_m = 0.0);

/// ComputeFitness() with projective association: the nearest target point is searched only
/// among the pixels within window_px of where the moved source point projects (a target with
/// pixels, and no k-d tree, cannot do better); source points with none there do not count.
/// @pre target.has_pixels().
double ProjectiveFitness(const PointCloud& source,
                         const IcpTarget& target,
                         const Pose& T_target_source,
                         int window_px,
                         double max_distance_m = 0.0);

}  // namespace rgbdlab::slam
