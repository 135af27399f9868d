#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::geometry {

/// Most points a KdTree is built over: with its copy of them, the indices and the nodes about
/// 40 bytes a point, so 2 GB (docs/bad_input.md).
inline constexpr size_t kMaxKdTreePoints = 50'000'000;

/// Throws std::length_error "WHAT: N points, more than the limit of 5e+07 of a k-d tree over
/// them (docs/bad_input.md)" when `points` exceeds kMaxKdTreePoints; `what` names their source.
void CheckKdTreeSize(size_t points, const std::string& what);

/// An exact k-d tree over 3D points for nearest, k-nearest and radius queries.
///
/// Built once (median split on the widest axis) and immutable afterwards, so queries may run
/// from many threads at once. Results are deterministic: equal inputs give equal outputs. The
/// tree keeps its own copy of the points, reordered for cache locality; indices it returns refer
/// to the cloud it was built from.
class KdTree {
 public:
  /// Builds the tree. @pre max_leaf_size >= 1. Non-finite points must not be present.
  /// @throws std::length_error for more than kMaxKdTreePoints points (CheckKdTreeSize).
  explicit KdTree(const PointCloud& points, int max_leaf_size = 10);

  /// Number of points.
  size_t size() const { return points_.size(); }

  /// Index of the nearest point to q with squared distance <= max_dist_sq [m^2], or -1 when none
  /// is that close. On success writes its squared distance to *dist_sq (may be null).
  int Nearest(const Eigen::Vector3d& q, double max_dist_sq, double* dist_sq) const;

  /// The k nearest points to q, by ascending distance (ties by index); fewer when the tree holds
  /// fewer points. Fills indices and squared distances [m^2]. @pre k >= 1.
  void Knn(const Eigen::Vector3d& q,
           int k,
           std::vector<int>* indices,
           std::vector<double>* dists_sq) const;

  /// Every point within radius_m of q (inclusive), by ascending distance (ties by index).
  void Radius(const Eigen::Vector3d& q,
              double radius_m,
              std::vector<int>* indices,
              std::vector<double>* dists_sq) const;

 private:
  struct Node {
    int begin = 0;   // first point in tree order
    int end = 0;     // one past the last point
    int left = -1;   // child with coordinates <= split; -1 for a leaf
    int right = -1;  // child with coordinates >= split
    int dim = 0;     // split axis
    double split = 0.0;
    double lo[3] = {}, hi[3] = {};  // bounding box of the node's points
  };
  // squared distance from q to node id's bounding box, shrunk a little so that rounding never
  // prunes a box that holds a closer point
  double BoxDistanceSq(int id, const Eigen::Vector3d& q) const;

  int Build(int begin, int end, int max_leaf_size);

  std::vector<Eigen::Vector3d> points_;  // tree order
  std::vector<int> indices_;             // tree order -> index in the input cloud
  std::vector<Node> nodes_;              // nodes_[0] is the root
};

}  // namespace rgbdlab::geometry
