#pragma once

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::slam {

/// First and second moments of point pairs (p_i, q_i), enough to fit a rigid transform. Sums
/// combine with +=, so partial sums from parallel chunks can be reduced in a fixed order.
struct RigidMoments {
  double count = 0.0;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_q = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_pq = Eigen::Matrix3d::Zero();  ///< sum of p_i q_i^T.

  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    count += 1.0;
    sum_p += p;
    sum_q += q;
    sum_pq += p * q.transpose();
  }
  RigidMoments& operator+=(const RigidMoments& o) {
    count += o.count;
    sum_p += o.sum_p;
    sum_q += o.sum_q;
    sum_pq += o.sum_pq;
    return *this;
  }
};

/// The rigid transform T (rotation and translation, no scale) that minimises
/// sum_i |T * p_i - q_i|^2 (Umeyama 1991 with scale fixed to 1; the reflection case is
/// corrected). Returns identity when count < 1. Degenerate sets (collinear points) give one of the
/// minimisers.
Pose FitRigid(const RigidMoments& moments);

/// FitRigid() of the pairs (source[i], target[i]). @pre equal sizes.
Pose FitRigid(const PointCloud& source, const PointCloud& target);

}  // namespace rgbdlab::slam
