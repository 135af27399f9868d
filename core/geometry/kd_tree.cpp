#include "core/geometry/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "core/check.hpp"
#include "core/geometry/next_above.hpp"
#include "core/vector_clones.hpp"

namespace rgbdlab::geometry {

namespace {

// the k best candidates so far, sorted by (distance, index)
class KnnHeap {
 public:
  explicit KnnHeap(int k) : k_(k) { items_.reserve(static_cast<size_t>(k) + 1); }
  double worst() const {
    return static_cast<int>(items_.size()) < k_ ? std::numeric_limits<double>::infinity()
                                                : items_.back().first;
  }
  void Push(double d2, int index) {
    if (static_cast<int>(items_.size()) == k_ && !Less({d2, index}, items_.back())) return;
    const auto it = std::upper_bound(items_.begin(), items_.end(), std::make_pair(d2, index), Less);
    items_.insert(it, {d2, index});
    if (static_cast<int>(items_.size()) > k_) items_.pop_back();
  }
  const std::vector<std::pair<double, int>>& items() const { return items_; }

 private:
  static bool Less(const std::pair<double, int>& a, const std::pair<double, int>& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  }
  int k_;
  std::vector<std::pair<double, int>> items_;
};

}  // namespace

void CheckKdTreeSize(size_t points, const std::string& what) {
  if (points <= kMaxKdTreePoints) return;
  char text[160];
  std::snprintf(text,
                sizeof(text),
                ": %zu points, more than the limit of %.2g of a k-d tree over them "
                "(docs/bad_input.md)",
                points,
                static_cast<double>(kMaxKdTreePoints));
  throw std::length_error(what + text);
}

KdTree::KdTree(const PointCloud& points, int max_leaf_size) {
  RGBDLAB_CHECK(max_leaf_size >= 1, "KdTree: max_leaf_size must be >= 1");
  CheckKdTreeSize(points.size(), "KdTree");
  indices_.resize(points.size());
  std::iota(indices_.begin(), indices_.end(), 0);
  points_ = points;
  nodes_.reserve(2 * points.size() / static_cast<size_t>(max_leaf_size) + 2);
  if (!points.empty()) Build(0, static_cast<int>(points.size()), max_leaf_size);
  // store the points in tree order so that a leaf is contiguous in memory
  for (size_t i = 0; i < indices_.size(); ++i) points_[i] = points[indices_[i]];
}

int KdTree::Build(int begin, int end, int max_leaf_size) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{begin, end});
  Eigen::Vector3d lo = points_[indices_[begin]];
  Eigen::Vector3d hi = lo;
  for (int i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[indices_[i]]);
    hi = hi.cwiseMax(points_[indices_[i]]);
  }
  for (int d = 0; d < 3; ++d) {
    nodes_[id].lo[d] = lo[d];
    nodes_[id].hi[d] = hi[d];
  }
  if (end - begin <= max_leaf_size) return id;

  // split the widest axis of the bounding box at the median
  int dim = 0;
  (hi - lo).maxCoeff(&dim);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(
      indices_.begin() + begin, indices_.begin() + mid, indices_.begin() + end, [&](int a, int b) {
        const double ca = points_[a][dim];
        const double cb = points_[b][dim];
        return ca < cb || (ca == cb && a < b);
      });
  const double split = points_[indices_[mid]][dim];
  const int left = Build(begin, mid, max_leaf_size);
  const int right = Build(mid, end, max_leaf_size);
  nodes_[id].left = left;
  nodes_[id].right = right;
  nodes_[id].dim = dim;
  nodes_[id].split = split;
  return id;
}

RGBDLAB_INLINE_IN_CLONES double KdTree::BoxDistanceSq(int id, const Eigen::Vector3d& q) const {
  const Node& n = nodes_[id];
  double d2 = 0.0;
  for (int d = 0; d < 3; ++d) {
    const double below = n.lo[d] - q[d];
    const double above = q[d] - n.hi[d];
    const double out = std::max(std::max(below, above), 0.0);
    d2 += out * out;
  }
  return d2 * (1.0 - 1e-12);
}

RGBDLAB_VECTOR_CLONES int KdTree::Nearest(const Eigen::Vector3d& q,
                                          double max_dist_sq,
                                          double* dist_sq) const {
  if (nodes_.empty()) return -1;
  // best_d2 starts just above the bound so that a point at exactly the bound is accepted
  double best_d2 = NextAbove(max_dist_sq);
  int best = -1;
  // descend to the near side first; the far sides wait on a stack with the squared distance
  // from q to their points' bounding boxes, and a side whose box lies beyond the best so far is
  // not entered (tight boxes, not the split planes' cells: a query outside the cloud, whose
  // nearest point lies far away, would otherwise visit most of the tree). The depth of a
  // median-split tree is below 32, and each level pushes at most one far side.
  struct Pending {
    int id;
    double bound_d2;
  };
  Pending far[64];
  int top = 0;
  int id = 0;
  if (BoxDistanceSq(0, q) >= best_d2) return -1;
  while (true) {
    const Node& n = nodes_[id];
    if (n.left >= 0) {
      const bool left_first = q[n.dim] < n.split;
      const int near_id = left_first ? n.left : n.right;
      const int far_id = left_first ? n.right : n.left;
      const double far_d2 = BoxDistanceSq(far_id, q);
      if (far_d2 < best_d2) {
        RGBDLAB_CHECK(top < 64, "KdTree: stack overflow");
        far[top++] = {far_id, far_d2};
      }
      if (BoxDistanceSq(near_id, q) < best_d2) {
        id = near_id;
        continue;
      }
    } else {
      for (int i = n.begin; i < n.end; ++i) {
        const double d2 = (points_[i] - q).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = i;
        }
      }
    }
    // the nearest waiting far side that could still hold a closer point
    double bound_d2 = 0.0;
    do {
      if (top == 0) {
        if (best < 0) return -1;
        if (dist_sq != nullptr) *dist_sq = best_d2;
        return indices_[best];
      }
      const Pending& p = far[--top];
      id = p.id;
      bound_d2 = p.bound_d2;
    } while (bound_d2 >= best_d2);
  }
}

void KdTree::Knn(const Eigen::Vector3d& q,
                 int k,
                 std::vector<int>* indices,
                 std::vector<double>* dists_sq) const {
  RGBDLAB_CHECK(k >= 1, "KdTree::Knn: k must be >= 1");
  indices->clear();
  dists_sq->clear();
  if (nodes_.empty()) return;
  KnnHeap heap(k);
  // recursive descent, near side first
  auto visit = [&](auto&& self, int id) -> void {
    const Node& n = nodes_[id];
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) heap.Push((points_[i] - q).squaredNorm(), indices_[i]);
      return;
    }
    const double diff = q[n.dim] - n.split;
    self(self, diff < 0 ? n.left : n.right);
    if (diff * diff <= heap.worst()) self(self, diff < 0 ? n.right : n.left);
  };
  visit(visit, 0);
  for (const auto& [d2, index] : heap.items()) {
    indices->push_back(index);
    dists_sq->push_back(d2);
  }
}

void KdTree::Radius(const Eigen::Vector3d& q,
                    double radius_m,
                    std::vector<int>* indices,
                    std::vector<double>* dists_sq) const {
  indices->clear();
  dists_sq->clear();
  if (nodes_.empty()) return;
  const double r2 = radius_m * radius_m;
  std::vector<std::pair<double, int>> found;
  auto visit = [&](auto&& self, int id) -> void {
    const Node& n = nodes_[id];
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const double d2 = (points_[i] - q).squaredNorm();
        if (d2 <= r2) found.emplace_back(d2, indices_[i]);
      }
      return;
    }
    const double diff = q[n.dim] - n.split;
    self(self, diff < 0 ? n.left : n.right);
    if (diff * diff <= r2) self(self, diff < 0 ? n.right : n.left);
  };
  visit(visit, 0);
  std::sort(found.begin(), found.end());
  for (const auto& [d2, index] : found) {
    indices->push_back(index);
    dists_sq->push_back(d2);
  }
}

}  // namespace rgbdlab::geometry
