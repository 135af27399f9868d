#include "slam/registration/rigid_fit.hpp"

#include <Eigen/SVD>

#include "core/check.hpp"

namespace rgbdlab::slam {

Pose FitRigid(const RigidMoments& moments) {
  Pose T = Pose::Identity();
  if (moments.count < 1.0) return T;
  const double n = moments.count;
  const Eigen::Vector3d mean_p = moments.sum_p / n;
  const Eigen::Vector3d mean_q = moments.sum_q / n;
  // cross-covariance of the centred pairs: sum (p - mean_p)(q - mean_q)^T
  const Eigen::Matrix3d H = moments.sum_pq - n * mean_p * mean_q.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((V * U.transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  const Eigen::Matrix3d R = V * D * U.transpose();
  T.linear() = R;
  T.translation() = mean_q - R * mean_p;
  return T;
}

Pose FitRigid(const PointCloud& source, const PointCloud& target) {
  RGBDLAB_CHECK(source.size() == target.size(), "FitRigid: source and target sizes differ");
  RigidMoments m;
  for (size_t i = 0; i < source.size(); ++i) m.Add(source[i], target[i]);
  return FitRigid(m);
}

}  // namespace rgbdlab::slam
