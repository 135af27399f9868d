#include "slam/registration/rgbd_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/lie.hpp"

namespace rgbdlab::slam {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// fixed chunks, reduced in chunk order: the sums do not depend on the thread count
constexpr size_t kChunk = 1024;
constexpr int kMinCorrespondences = 6;

// whitened normal equations of one linearisation
struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();  // J^T W J (upper triangle while accumulating)
  Vector6d g = Vector6d::Zero();  // J^T W r
  double sum_r2 = 0.0;            // unweighted point-to-plane residuals, squared [m^2]
  int count = 0;
};

// Huber's weight of a residual of e sigmas
double HuberWeight(double e, double k) {
  return std::abs(e) <= k ? 1.0 : k / std::abs(e);
}

// the pose increment exp([omega, v]) of a left perturbation (rotation and translation apart,
// as the point-to-plane ICPs of rgbdlab: exact to first order)
Pose Increment(const Vector6d& x) {
  Pose delta = Pose::Identity();
  delta.linear() = ExpSo3(x.head<3>());
  delta.translation() = x.tail<3>();
  return delta;
}

// dense point-to-plane terms of the source points i = 0, stride, 2 stride, ... at pose T
NormalEquations DenseTerms(const PointCloud& source,
                           const IcpTarget& target,
                           const Pose& T,
                           size_t stride,
                           int window_px,
                           double gate_m,
                           const RgbdAlignmentConfig& config) {
  const size_t n = (source.size() + stride - 1) / stride;
  const size_t num_chunks = (n + kChunk - 1) / kChunk;
  std::vector<NormalEquations> partial(num_chunks);
  const double gate_d2 = gate_m * gate_m;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, num_chunks), [&](const auto& range) {
    for (size_t c = range.begin(); c != range.end(); ++c) {
      NormalEquations& acc = partial[c];
      for (size_t k = c * kChunk; k < std::min(n, (c + 1) * kChunk); ++k) {
        const Eigen::Vector3d& p_source = source[k * stride];
        const Eigen::Vector3d p = R * p_source + t;
        double d2 = 0.0;
        const int j = ProjectiveNearest(target, p, window_px, gate_d2, &d2);
        if (j < 0) continue;
        const Eigen::Vector3d& normal = target.normals()[j];
        const double r = normal.dot(p - target.points()[j]);
        // the source return's noise along its ray, seen along the normal
        const double sigma = config.noise.DepthSigmaM(p_source.z());
        const double w = HuberWeight(r / sigma, config.huber_k) / (sigma * sigma);
        Vector6d J;
        J << p.cross(normal), normal;
        acc.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
        acc.g += w * r * J;
        acc.sum_r2 += r * r;
        ++acc.count;
      }
    }
  });
  NormalEquations total;
  for (const NormalEquations& a : partial) {
    total.H += a.H;
    total.g += a.g;
    total.sum_r2 += a.sum_r2;
    total.count += a.count;
  }
  total.H = total.H.selfadjointView<Eigen::Upper>();
  return total;
}

// covariance of a back-projected keypoint x (camera frame): the depth noise along its ray, the
// pixel error across it
Eigen::Matrix3d KeypointCovariance(const Eigen::Vector3d& x,
                                   double f,
                                   const DepthNoiseModel& noise) {
  const Eigen::Vector3d ray = x.normalized();
  const double lateral_m = noise.pixel_sigma_px * x.z() / f;
  const double along_m = noise.DepthSigmaM(x.z());
  return lateral_m * lateral_m * Eigen::Matrix3d::Identity() +
         (along_m * along_m - lateral_m * lateral_m) * ray * ray.transpose();
}

// the feature pairs' reprojection terms at pose T: each source keypoint, moved by T, projected
// into the target image, against the target keypoint's pixel. Its covariance is the target
// keypoint's pixel error and the source point's 3D error seen through the projection: a far
// keypoint's depth error barely moves it where the motion is mostly a turn
void AddFeatureTerms(const PointCloud& source,
                     const PointCloud& target,
                     const CameraIntrinsics& K,
                     const Pose& T,
                     const RgbdAlignmentConfig& config,
                     NormalEquations* eq) {
  const double f = 0.5 * (K.fx + K.fy);
  const double pixel_variance = config.noise.pixel_sigma_px * config.noise.pixel_sigma_px;
  const Eigen::Matrix3d R = T.linear();
  for (size_t k = 0; k < source.size(); ++k) {
    const Eigen::Vector3d p = T * source[k];
    if (!(p.z() > 0.0) || !(target[k].z() > 0.0)) continue;
    const Eigen::Vector2d pixel(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
    const Eigen::Vector2d target_pixel(K.fx * target[k].x() / target[k].z() + K.cx,
                                       K.fy * target[k].y() / target[k].z() + K.cy);
    const Eigen::Vector2d r = pixel - target_pixel;
    // d pixel / d p
    Eigen::Matrix<double, 2, 3> J_pi;
    J_pi << K.fx / p.z(), 0.0, -K.fx * p.x() / (p.z() * p.z()), 0.0, K.fy / p.z(),
        -K.fy * p.y() / (p.z() * p.z());
    const Eigen::Matrix2d covariance = pixel_variance * Eigen::Matrix2d::Identity() +
                                       J_pi * R * KeypointCovariance(source[k], f, config.noise) *
                                           R.transpose() * J_pi.transpose();
    const Eigen::Matrix2d information = covariance.inverse();
    const double mahalanobis = std::sqrt(r.dot(information * r));
    const double w = config.feature_weight * HuberWeight(mahalanobis, config.huber_k);
    Eigen::Matrix<double, 3, 6> J_p;
    J_p << -SkewSymmetric(p), Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 2, 6> J = J_pi * J_p;
    eq->H += w * J.transpose() * information * J;
    eq->g += w * J.transpose() * information * r;
  }
}

// the prior's term at pose T: r = (log of R R_prior^T, t - R R_prior^T t_prior), whose Jacobian
// for a left perturbation (omega, v) of T is [I 0; -[r_t]x I] to first order
void AddPriorTerm(const PosePrior& prior, const Pose& T, NormalEquations* eq) {
  const Eigen::Matrix3d R_error = T.linear() * prior.T_target_source.linear().transpose();
  const Eigen::AngleAxisd angle_axis(R_error);
  Vector6d r;
  r.head<3>() = angle_axis.angle() * angle_axis.axis();
  r.tail<3>() = T.translation() - R_error * prior.T_target_source.translation();
  Matrix6d J = Matrix6d::Identity();
  J.bottomLeftCorner<3, 3>() = -SkewSymmetric(r.tail<3>());
  eq->H += J.transpose() * prior.information * J;
  eq->g += J.transpose() * prior.information * r;
}

}  // namespace

double DepthNoiseModel::DepthSigmaM(double z_m) const {
  const double dz = z_m - axial_z0_m;
  const double axial = axial_a_m + axial_b_per_m * dz * dz;
  // a uniform rounding of 1/Z to its step, in metres at depth z: step z^2 / sqrt(12)
  const double quantisation = disparity_step_per_m * z_m * z_m / std::sqrt(12.0);
  return std::sqrt(axial * axial + quantisation * quantisation);
}

std::optional<std::string> DepthNoiseModel::Validate() const {
  if (!(axial_a_m > 0.0)) return "DepthNoiseModel::axial_a_m must be > 0";
  if (!(axial_b_per_m >= 0.0)) return "DepthNoiseModel::axial_b_per_m must be >= 0";
  if (!std::isfinite(axial_z0_m)) return "DepthNoiseModel::axial_z0_m must be finite";
  if (!(disparity_step_per_m >= 0.0)) return "DepthNoiseModel::disparity_step_per_m must be >= 0";
  if (!(pixel_sigma_px > 0.0)) return "DepthNoiseModel::pixel_sigma_px must be > 0";
  return std::nullopt;
}

std::optional<std::string> RgbdAlignmentConfig::Validate() const {
  if (levels < 1) return "RgbdAlignmentConfig::levels must be >= 1";
  if (max_iterations < 1) return "RgbdAlignmentConfig::max_iterations must be >= 1";
  if (!(gate_m > 0.0)) return "RgbdAlignmentConfig::gate_m must be > 0";
  if (!(stop_translation_m > 0.0)) return "RgbdAlignmentConfig::stop_translation_m must be > 0";
  if (!(stop_rotation_deg > 0.0)) return "RgbdAlignmentConfig::stop_rotation_deg must be > 0";
  if (!(huber_k > 0.0)) return "RgbdAlignmentConfig::huber_k must be > 0";
  if (!(feature_weight >= 0.0) || !std::isfinite(feature_weight)) {
    return "RgbdAlignmentConfig::feature_weight must be >= 0";
  }
  if (auto e = noise.Validate()) return "RgbdAlignmentConfig::noise: " + *e;
  return std::nullopt;
}

RgbdAlignmentResult AlignRgbd(const PointCloud& source,
                              const IcpTarget& target,
                              const Pose& guess,
                              const RgbdAlignmentConfig& config,
                              const PointCloud* feature_source,
                              const PointCloud* feature_target,
                              const PosePrior* prior) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (!target.has_pixels() || target.normals().size() != target.points().size()) {
    throw std::invalid_argument("AlignRgbd: the target needs pixels and normals");
  }
  if ((feature_source == nullptr) != (feature_target == nullptr) ||
      (feature_source != nullptr && feature_source->size() != feature_target->size())) {
    throw std::invalid_argument("AlignRgbd: the feature pairs differ in length");
  }
  const bool with_features =
      feature_source != nullptr && !feature_source->empty() && config.feature_weight > 0.0;
  RgbdAlignmentResult result;
  result.T_target_source = guess;
  if (source.empty() || target.points().empty()) {
    result.message = "empty source or target";
    return result;
  }

  const double stop_rotation_rad = config.stop_rotation_deg * std::numbers::pi / 180.0;
  Pose T = guess;
  result.iterations = 0;
  NormalEquations last;
  // coarse to fine: every 2^l-th source point, an l-pixel window and a wider gate at level l
  for (int level = config.levels - 1; level >= 0; --level) {
    const size_t stride = size_t{1} << level;
    const double gate_m = config.gate_m * (level + 1);
    bool stopped = false;
    for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
      // linearise: dense pairs, then the features
      NormalEquations eq = DenseTerms(source, target, T, stride, level, gate_m, config);
      result.pairs_tried += static_cast<std::int64_t>((source.size() + stride - 1) / stride);
      if (eq.count < kMinCorrespondences) {
        result.message = "too few correspondences (" + std::to_string(eq.count) + ")";
        result.correspondences = eq.count;
        return result;
      }
      if (with_features) {
        AddFeatureTerms(*feature_source, *feature_target, target.intrinsics(), T, config, &eq);
      }
      // the data's information, before the prior joins
      last = eq;
      if (prior != nullptr) AddPriorTerm(*prior, T, &eq);

      // the step: minimum-norm where the terms leave a direction free
      Eigen::CompleteOrthogonalDecomposition<Matrix6d> solver;
      solver.setThreshold(1e-12);
      solver.compute(eq.H);
      const Vector6d x = solver.solve(-eq.g);
      if (!x.allFinite()) {
        result.message = "singular normal equations";
        return result;
      }
      T = Increment(x) * T;
      ++result.iterations;
      if (x.tail<3>().norm() < config.stop_translation_m &&
          x.head<3>().norm() < stop_rotation_rad) {
        stopped = true;
        break;
      }
    }
    if (level == 0) result.converged = stopped;
  }

  // statistics of the last linearisation at the finest level
  result.T_target_source = T;
  result.correspondences = last.count;
  result.inlier_ratio = static_cast<double>(last.count) / static_cast<double>(source.size());
  result.rmse_m = std::sqrt(last.sum_r2 / last.count);
  result.information = last.H;
  return result;
}

}  // namespace rgbdlab::slam
