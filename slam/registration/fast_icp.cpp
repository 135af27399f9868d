#include "slam/registration/fast_icp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/lie.hpp"
#include "core/vector_clones.hpp"
#include "slam/registration/rigid_fit.hpp"

namespace rgbdlab::slam {

namespace {

// fixed chunk size: partial sums per chunk are reduced in chunk order (deterministic)
constexpr size_t kChunk = 512;
constexpr int kMinCorrespondences = 3;  // PCL's min_number_correspondences_

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// per-chunk partial sums of one ICP iteration
struct Accumulator {
  RigidMoments moments;             // point-to-point
  Matrix6d JTJ = Matrix6d::Zero();  // point-to-plane normal equations
  Vector6d JTr = Vector6d::Zero();
  double sum_d2 = 0.0;  // for the mean squared distance
  int count = 0;
};

template <typename Body>
std::vector<Accumulator> ForEachChunk(size_t n, const Body& body) {
  const size_t num_chunks = (n + kChunk - 1) / kChunk;
  std::vector<Accumulator> partial(num_chunks);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, num_chunks),
                    [&](const auto& range) RGBDLAB_VECTOR_CLONES {
                      for (size_t c = range.begin(); c != range.end(); ++c) {
                        const size_t end = std::min(n, (c + 1) * kChunk);
                        for (size_t i = c * kChunk; i < end; ++i) body(i, &partial[c]);
                      }
                    });
  return partial;
}

// pcl::registration::DefaultConvergenceCriteria with its defaults (no similar-iteration slack,
// absolute MSE threshold 1e-12, rotation threshold 1 - transformation_epsilon)
class ConvergenceCriteria {
 public:
  explicit ConvergenceCriteria(const IcpConfig& config) : config_(config) {}

  // returns the termination after `iterations` iterations whose last increment was `delta` and
  // whose correspondences had mean squared distance `mse`, or nullopt to go on
  std::optional<IcpTermination> Check(int iterations, const Pose& delta, double mse) {
    if (iterations >= config_.max_iterations) return IcpTermination::kMaxIterations;
    const double cos_angle = 0.5 * (delta.linear().trace() - 1.0);
    const double translation_sqr = delta.translation().squaredNorm();
    if (cos_angle >= 1.0 - config_.transformation_epsilon &&
        translation_sqr <= config_.transformation_epsilon) {
      return IcpTermination::kTransformEpsilon;
    }
    const double change = std::abs(mse - prev_mse_);
    if (change < 1e-12) return IcpTermination::kAbsoluteMse;
    if (change / prev_mse_ < config_.euclidean_fitness_epsilon) return IcpTermination::kRelativeMse;
    prev_mse_ = mse;
    return std::nullopt;
  }

 private:
  const IcpConfig& config_;
  double prev_mse_ = std::numeric_limits<double>::max();
};

}  // namespace

std::optional<std::string> FastIcpConfig::Validate() const {
  if (auto error = icp.Validate()) return error;
  if (metric != "point_to_plane" && metric != "point_to_point") {
    return "FastIcpConfig::metric must be \"point_to_plane\" or \"point_to_point\", got \"" +
           metric + "\"";
  }
  if (normal_neighbors < 3) return "FastIcpConfig::normal_neighbors must be >= 3";
  if (association != "kdtree" && association != "projective") {
    return "FastIcpConfig::association must be \"kdtree\" or \"projective\", got \"" + association +
           "\"";
  }
  if (projective_window_px < 0) return "FastIcpConfig::projective_window_px must be >= 0";
  return std::nullopt;
}

std::vector<Eigen::Vector3d> EstimateNormals(const PointCloud& points,
                                             const geometry::KdTree& tree,
                                             int k) {
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size()), [&](const auto& range) {
    std::vector<int> indices;
    std::vector<double> d2;
    for (size_t i = range.begin(); i != range.end(); ++i) {
      tree.Knn(points[i], k, &indices, &d2);
      if (indices.size() < 3) continue;
      // covariance of the neighbourhood; the normal is its least-variance direction
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const int j : indices) mean += points[j];
      mean /= static_cast<double>(indices.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (const int j : indices) {
        const Eigen::Vector3d d = points[j] - mean;
        cov += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(cov);
      normals[i] = solver.eigenvectors().col(0).normalized();
    }
  });
  return normals;
}

IcpTarget::IcpTarget(const PointCloud& points, const FastIcpConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  for (const Eigen::Vector3d& p : points) {
    if (p.allFinite()) points_.push_back(p);
  }
  // leaves of 16 points: about 5 % faster than 10 on ICP's 4-15 cm searches (6 is slower, 24 no
  // faster). The leaf size decides which of two points at exactly the same distance wins (the
  // depth's grid makes such ties), so it is part of the results' bytes
  constexpr int kLeafSize = 16;
  tree_ = std::make_shared<const geometry::KdTree>(points_, kLeafSize);
  near_ = std::make_shared<const geometry::CellTable>(points_, kTableCellM);
  // a cloud too wide for the table's 4 cm cells gets coarser ones, whose rows hold too many points
  if (near_->cell_size_m() != kTableCellM) near_.reset();
  if (config.metric == "point_to_plane") {
    normals_ = EstimateNormals(points_, *tree_, config.normal_neighbors);
  }
}

IcpTarget::IcpTarget(const PixelCloud& cloud,
                     const CameraIntrinsics& K,
                     const FastIcpConfig& config)
    : IcpTarget(cloud.points, config) {
  if (cloud.pixels.size() != cloud.points.size()) {
    throw std::invalid_argument("IcpTarget: PixelCloud has " + std::to_string(cloud.pixels.size()) +
                                " pixels for " + std::to_string(cloud.points.size()) + " points");
  }
  if (points_.size() != cloud.points.size()) {
    throw std::invalid_argument("IcpTarget: PixelCloud holds non-finite points");
  }
  IndexPixels(cloud.pixels, K);
}

IcpTarget::IcpTarget(const OrganizedCloud& cloud,
                     const CameraIntrinsics& K,
                     const FastIcpConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (cloud.width != K.width || cloud.height != K.height ||
      cloud.points.size() != static_cast<size_t>(K.width) * K.height ||
      cloud.normals.size() != cloud.points.size() ||
      cloud.surface_points.size() != cloud.points.size()) {
    throw std::invalid_argument("IcpTarget: the organised cloud does not match the intrinsics");
  }
  // the pixels with a normal, at their measured points, in pixel order: each row's count, their
  // prefix sums, then the rows filled in parallel. Not the window-smoothed surface points: where a
  // window spans a crease or an edge they leave the surface, and the alignment's minimum with them
  // (8x the rotation error on exact depth, a pitch drift of 1.2 degrees per lap of the omni loop)
  const int W = cloud.width;
  const auto has_normal = [&](size_t i) {
    return !cloud.normals[i].isZero() && cloud.points[i].allFinite();
  };
  std::vector<int> row_start(static_cast<size_t>(cloud.height) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, cloud.height), [&](const auto& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v) {
      int count = 0;
      for (int u = 0; u < W; ++u) count += has_normal(static_cast<size_t>(v) * W + u) ? 1 : 0;
      row_start[static_cast<size_t>(v) + 1] = count;
    }
  });
  for (int v = 0; v < cloud.height; ++v) row_start[v + 1] += row_start[v];
  points_.resize(static_cast<size_t>(row_start.back()));
  normals_.resize(points_.size());
  K_ = K;
  pixel_index_.resize(cloud.points.size());
  tbb::parallel_for(tbb::blocked_range<int>(0, cloud.height), [&](const auto& rows) {
    for (int v = rows.begin(); v != rows.end(); ++v) {
      int k = row_start[v];
      for (int u = 0; u < W; ++u) {
        const size_t i = static_cast<size_t>(v) * W + u;
        if (!has_normal(i)) {
          pixel_index_[i] = -1;
          continue;
        }
        pixel_index_[i] = k;
        points_[k] = cloud.points[i];
        normals_[k] = cloud.normals[i];
        ++k;
      }
    }
  });
}

int IcpTarget::Nearest(const Eigen::Vector3d& p, double max_dist_sq, double* dist_sq) const {
  return near_ != nullptr && max_dist_sq <= kTableSearchM * kTableSearchM
             ? near_->Nearest(p, max_dist_sq, dist_sq)
             : tree_->Nearest(p, max_dist_sq, dist_sq);
}

void IcpTarget::IndexPixels(const std::vector<Eigen::Vector2i>& pixels, const CameraIntrinsics& K) {
  K_ = K;
  pixel_index_.assign(static_cast<size_t>(K.width) * K.height, -1);
  for (size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2i& px = pixels[i];
    if (px.x() < 0 || px.y() < 0 || px.x() >= K.width || px.y() >= K.height) {
      throw std::invalid_argument("IcpTarget: pixel outside the image of the intrinsics");
    }
    pixel_index_[static_cast<size_t>(px.y()) * K.width + px.x()] = static_cast<int>(i);
  }
}

int ProjectiveNearest(const IcpTarget& target,
                      const Eigen::Vector3d& p,
                      int window_px,
                      double max_d2,
                      double* dist_sq) {
  if (!(p.z() > 0.0)) return -1;
  const CameraIntrinsics& K = target.intrinsics();
  const double u = K.fx * p.x() / p.z() + K.cx;
  const double v = K.fy * p.y() / p.z() + K.cy;
  if (!(u > -window_px - 1 && v > -window_px - 1 && u < K.width + window_px &&
        v < K.height + window_px)) {
    return -1;
  }
  const int ui = static_cast<int>(std::lround(u));
  const int vi = static_cast<int>(std::lround(v));
  int best = -1;
  double best_d2 = max_d2;
  for (int y = std::max(0, vi - window_px); y <= std::min(K.height - 1, vi + window_px); ++y) {
    for (int x = std::max(0, ui - window_px); x <= std::min(K.width - 1, ui + window_px); ++x) {
      const int k = target.PointAt(x, y);
      if (k < 0) continue;
      const double d2 = (target.points()[k] - p).squaredNorm();
      if (d2 < best_d2 || (best < 0 && d2 <= best_d2)) {
        best_d2 = d2;
        best = k;
      }
    }
  }
  if (best >= 0) *dist_sq = best_d2;
  return best;
}

namespace {

// mean squared distance of the moved source points to the target points that `nearest(i, p,
// max_d2, &d2)` finds for source point i moved to p within max_distance_m (0: no limit); -1 when
// it finds none
template <typename Nearest>
double MeanNearestDistanceSq(const PointCloud& source,
                             const Pose& T_target_source,
                             double max_distance_m,
                             const Nearest& nearest) {
  const double max_d2 =
      max_distance_m > 0.0 ? max_distance_m * max_distance_m : std::numeric_limits<double>::max();
  const std::vector<Accumulator> partial =
      ForEachChunk(source.size(), [&](size_t i, Accumulator* acc) {
        double d2 = 0.0;
        if (nearest(i, T_target_source * source[i], max_d2, &d2) < 0) return;
        acc->sum_d2 += d2;
        ++acc->count;
      });
  double sum = 0.0;
  int count = 0;
  for (const Accumulator& a : partial) {
    sum += a.sum_d2;
    count += a.count;
  }
  return count > 0 ? sum / count : -1.0;
}

}  // namespace

double ComputeFitness(const PointCloud& source,
                      const geometry::KdTree& target_tree,
                      const Pose& T_target_source,
                      double max_distance_m) {
  return MeanNearestDistanceSq(source,
                               T_target_source,
                               max_distance_m,
                               [&](size_t, const Eigen::Vector3d& p, double max_d2, double* d2) {
                                 return target_tree.Nearest(p, max_d2, d2);
                               });
}

namespace {

// ComputeFitness() where hints[i] is a target point near source point i (or -1): its distance
// bounds the search, which gives the same nearest point sooner
double ComputeFitnessWithHints(const PointCloud& source,
                               const IcpTarget& target,
                               const Pose& T_target_source,
                               double max_distance_m,
                               const std::vector<int>& hints) {
  return MeanNearestDistanceSq(
      source,
      T_target_source,
      max_distance_m,
      [&](size_t i, const Eigen::Vector3d& p, double max_d2, double* d2) {
        const double bound_d2 =
            hints[i] >= 0 ? std::min(max_d2, (p - target.points()[hints[i]]).squaredNorm())
                          : max_d2;
        return target.Nearest(p, bound_d2, d2);
      });
}

}  // namespace

double ProjectiveFitness(const PointCloud& source,
                         const IcpTarget& target,
                         const Pose& T_target_source,
                         int window_px,
                         double max_distance_m) {
  return MeanNearestDistanceSq(source,
                               T_target_source,
                               max_distance_m,
                               [&](size_t, const Eigen::Vector3d& p, double max_d2, double* d2) {
                                 return ProjectiveNearest(target, p, window_px, max_d2, d2);
                               });
}

IcpResult AlignIcpFast(const PointCloud& source,
                       const IcpTarget& target,
                       const Pose& guess,
                       const FastIcpConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const bool point_to_plane = config.metric == "point_to_plane";
  if (point_to_plane && target.normals().size() != target.points().size()) {
    throw std::invalid_argument(
        "AlignIcpFast: point_to_plane needs an IcpTarget built with normals");
  }
  const bool projective = config.association == "projective";
  if (projective && !target.has_pixels()) {
    throw std::invalid_argument(
        "AlignIcpFast: projective association needs an IcpTarget built from a PixelCloud");
  }
  if (!projective && !target.has_tree()) {
    throw std::invalid_argument(
        "AlignIcpFast: an IcpTarget built from an OrganizedCloud needs projective association");
  }
  IcpResult result;
  result.T_target_source = guess;
  if (source.empty() || target.points().empty()) return result;

  const double max_d2 = config.icp.max_correspondence_m * config.icp.max_correspondence_m;
  const PointCloud& target_points = target.points();
  const std::vector<Eigen::Vector3d>& normals = target.normals();
  ConvergenceCriteria criteria(config.icp);
  Pose T = guess;
  result.iterations = 0;
  // What the last iteration learnt about each source point, which makes the k-d tree searches
  // cheaper and gives the same matches: its match, whose distance bounds the next search; and
  // for a point without one, how far it may move from where it was searched before a target
  // point could come within the gate (its nearest one then lay at the gate plus that
  // clearance), so that it is not searched again until it has (triangle inequality).
  std::vector<int> previous(source.size(), -1);
  // and the nearest target point its last search found beyond the gate, whose distance bounds
  // the fitness's search
  std::vector<int> beyond(projective ? 0 : source.size(), -1);
  std::vector<double> clearance(projective ? 0 : source.size(), 0.0);
  std::vector<Eigen::Vector3d> searched_at(projective ? 0 : source.size());
  const double gate = config.icp.max_correspondence_m;
  const double wide_d2 = 4.0 * max_d2;  // an unmatched point looks for its nearest this far

  while (true) {
    // correspondences: nearest target point within the gate, in parallel
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d t = T.translation();
    const std::vector<Accumulator> partial =
        ForEachChunk(source.size(), [&](size_t i, Accumulator* acc) {
          const Eigen::Vector3d p = R * source[i] + t;
          double d2 = 0.0;
          int j = -1;
          if (projective) {
            j = ProjectiveNearest(target, p, config.projective_window_px, max_d2, &d2);
          } else if (const int jp = previous[i]; jp >= 0) {
            j = target.Nearest(p, std::min(max_d2, (p - target_points[jp]).squaredNorm()), &d2);
          } else if (clearance[i] <= 0.0 || (p - searched_at[i]).norm() >= clearance[i]) {
            // the target point found beyond the gate last time bounds the search
            const int jb = beyond[i];
            j = target.Nearest(
                p,
                jb >= 0 ? std::min(wide_d2, (p - target_points[jb]).squaredNorm()) : wide_d2,
                &d2);
            if (j < 0 || d2 > max_d2) {
              // the margin keeps a point at the gate's rounding from being skipped
              clearance[i] = (j < 0 ? 2.0 * gate : std::sqrt(d2)) - gate * (1.0 + 1e-9) - 1e-12;
              searched_at[i] = p;
              beyond[i] = j;
              j = -1;
            }
          }
          previous[i] = j;
          if (j < 0) return;
          acc->sum_d2 += d2;
          ++acc->count;
          if (point_to_plane) {
            // linearised residual n . (p + omega x p + dt - q)
            const Eigen::Vector3d& n = normals[j];
            Vector6d J;
            J << p.cross(n), n;
            const double r = n.dot(p - target_points[j]);
            acc->JTJ.selfadjointView<Eigen::Upper>().rankUpdate(J);
            acc->JTr += J * r;
          } else {
            acc->moments.Add(p, target_points[j]);
          }
        });
    Accumulator total;
    for (const Accumulator& a : partial) {
      total.moments += a.moments;
      total.JTJ += a.JTJ;
      total.JTr += a.JTr;
      total.sum_d2 += a.sum_d2;
      total.count += a.count;
    }
    result.num_correspondences = total.count;
    if (total.count < kMinCorrespondences) {
      result.converged = false;
      result.termination = IcpTermination::kTooFewCorrespondences;
      break;
    }

    // increment: closed-form SVD (point-to-point) or one Gauss-Newton step (point-to-plane)
    Pose delta = Pose::Identity();
    if (point_to_plane) {
      Matrix6d JTJ = total.JTJ.selfadjointView<Eigen::Upper>();
      Vector6d JTr = total.JTr;
      // minimum-norm step: directions the geometry does not constrain (a single wall, a
      // corridor's axis) are left alone instead of taking a huge step along them
      Eigen::CompleteOrthogonalDecomposition<Matrix6d> solver;
      solver.setThreshold(1e-10);
      solver.compute(JTJ);
      const Vector6d x = solver.solve(-JTr);
      if (x.allFinite()) {
        delta.linear() = ExpSo3(x.head<3>());
        delta.translation() = x.tail<3>();
      }
    } else {
      delta = FitRigid(total.moments);
    }
    T = delta * T;
    ++result.iterations;

    // stopping rules of PCL, on this iteration's increment and correspondences
    const double mse = total.sum_d2 / total.count;
    if (const auto stop = criteria.Check(result.iterations, delta, mse)) {
      result.converged = true;
      result.termination = *stop;
      break;
    }
  }
  result.T_target_source = T;
  if (!projective) {
    for (size_t i = 0; i < source.size(); ++i) {
      if (previous[i] < 0) previous[i] = beyond[i];
    }
  }
  result.fitness =
      projective
          ? ProjectiveFitness(
                source, target, T, config.projective_window_px, config.icp.fitness_max_distance_m)
          : ComputeFitnessWithHints(source, target, T, config.icp.fitness_max_distance_m, previous);
  return result;
}

IcpResult AlignIcpFast(const PointCloud& source,
                       const PointCloud& target,
                       const Pose& guess,
                       const FastIcpConfig& config) {
  return AlignIcpFast(source, IcpTarget(target, config), guess, config);
}

}  // namespace rgbdlab::slam
