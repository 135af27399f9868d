// Stochastic cloning in the EKF against the filter of the augmented state (x, clone) written out
// here, and the covariance of the camera motion since the clone against Monte-Carlo samples.

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/lie.hpp"
#include "core/random.hpp"
#include "slam/fusion/ekf.hpp"

namespace rgbdlab::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kAug = kEkfStateDim + 6;
using AugState = Eigen::Matrix<double, kAug, 1>;
using AugMatrix = Eigen::Matrix<double, kAug, kAug>;

// the filter of (x, clone): the clone does not move, and a measurement of x sees C_a = (C, 0)
struct Augmented {
  AugState x;
  AugMatrix P;

  void Predict(const EkfConfig& c, double T_s) {
    AugMatrix F = AugMatrix::Identity();
    F.topLeftCorner<kEkfStateDim, kEkfStateDim>() =
        CoordinatedTurnJacobian(x.head<kEkfStateDim>(), T_s);
    x.head<kEkfStateDim>() = CoordinatedTurnStep(x.head<kEkfStateDim>(), T_s);
    AugMatrix Q = AugMatrix::Zero();
    Q.topLeftCorner<kEkfStateDim, kEkfStateDim>() = ProcessNoise(c, T_s);
    P = F * P * F.transpose() + Q;
  }
  template <int M>
  void Update(const Eigen::Matrix<double, M, kEkfStateDim>& C,
              const Eigen::Matrix<double, M, 1>& innovation,
              const Eigen::Matrix<double, M, M>& R) {
    Eigen::Matrix<double, M, kAug> C_a = Eigen::Matrix<double, M, kAug>::Zero();
    C_a.template leftCols<kEkfStateDim>() = C;
    const Eigen::Matrix<double, M, M> S = C_a * P * C_a.transpose() + R;
    const Eigen::Matrix<double, kAug, M> K = P * C_a.transpose() * S.inverse();
    x += K * innovation;
    const AugMatrix I_KC = AugMatrix::Identity() - K * C_a;
    P = I_KC * P * I_KC.transpose() + K * R * K.transpose();
  }
};

// an initial covariance with correlations between the pose and the speeds
EkfMatrix CorrelatedCovariance() {
  EkfMatrix A = EkfMatrix::Identity() * 0.02;
  for (int i = 0; i < kEkfStateDim; ++i) {
    for (int j = 0; j < i; ++j) A(i, j) = 0.004 * std::sin(1.0 + i * 3.0 + j);
  }
  return A * A.transpose() + InitialCovariance(EkfConfig{});
}

TEST(Ekf, TheCloneFollowsTheFilterOfTheStateAndTheClone) {
  const EkfConfig c;
  EkfState x0;
  x0 << 0.5, -0.2, 0.3, 0.01, -0.02, 0.7, 0.25, 0.3;
  const EkfMatrix P0 = CorrelatedCovariance();
  Ekf ekf(c);
  ekf.Initialize(0, x0, P0);
  ekf.Predict(0.1);
  ekf.ClonePose();

  // the augmented filter starts from the same state with the copy of its pose
  Augmented aug;
  aug.x << ekf.state(), ekf.state().head<6>();
  aug.P.topLeftCorner<kEkfStateDim, kEkfStateDim>() = ekf.covariance();
  aug.P.topRightCorner<kEkfStateDim, 6>() = ekf.covariance().leftCols<6>();
  aug.P.bottomLeftCorner<6, kEkfStateDim>() = ekf.covariance().topRows<6>();
  aug.P.bottomRightCorner<6, 6>() = ekf.covariance().topLeftCorner<6, 6>();

  for (int k = 0; k < 6; ++k) {
    const double T_s = 0.03 + 0.01 * k;
    // the wheels: (v, omega) a little off the state's
    const Eigen::Vector2d vw(0.3 + 0.01 * k, 0.25 - 0.02 * k);
    Eigen::Matrix<double, 2, kEkfStateDim> C_odo = Eigen::Matrix<double, 2, kEkfStateDim>::Zero();
    C_odo(0, kEkfV) = C_odo(1, kEkfOmega) = 1.0;
    const Eigen::Vector2d nu_odo = vw - aug.x.segment<2>(kEkfV);
    aug.Update<2>(C_odo, nu_odo, OdometryNoise(c, vw, T_s));
    ASSERT_TRUE(ekf.UpdateOdometry(vw, T_s).applied);
    aug.Predict(c, T_s);
    ekf.Predict(T_s);

    // a visual pose near the state
    Pose T_visual = ekf.T_map_body();
    T_visual.translation() += Eigen::Vector3d(0.01, -0.005, 0.002);
    T_visual.rotate(Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitZ()));
    Eigen::Matrix<double, 6, kEkfStateDim> C_vis = Eigen::Matrix<double, 6, kEkfStateDim>::Zero();
    C_vis.leftCols<6>().setIdentity();
    Eigen::Matrix<double, 6, 1> y;
    y << T_visual.translation(), RollPitchYaw(T_visual.linear());
    Eigen::Matrix<double, 6, 1> nu_vis = y - aug.x.head<6>();
    for (int i = 3; i < 6; ++i) nu_vis[i] = WrapAngle(nu_vis[i]);
    Eigen::Matrix<double, 6, 1> sigma;
    sigma << Eigen::Vector3d::Constant(c.visual_position_sigma_m),
        Eigen::Vector3d::Constant(c.visual_angle_sigma_deg * kDeg);
    aug.Update<6>(C_vis, nu_vis, Eigen::Matrix<double, 6, 6>(sigma.cwiseAbs2().asDiagonal()));
    ASSERT_TRUE(ekf.UpdateVisualPose(T_visual).applied);

    const EkfClone& clone = *ekf.clone();
    EXPECT_LT((ekf.state() - aug.x.head<kEkfStateDim>()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((clone.pose - aug.x.tail<6>()).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
    EXPECT_LT((clone.covariance - aug.P.bottomRightCorner<6, 6>()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((clone.cross - aug.P.topRightCorner<kEkfStateDim, 6>()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((ekf.covariance() - aug.P.topLeftCorner<kEkfStateDim, kEkfStateDim>())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
  }
  // the updates moved the clone through its correlation with the state
  EXPECT_GT((ekf.clone()->pose - x0.head<6>()).norm(), 1e-4);
}

// the pose graph's residual of a camera motion measured as T_meas, at the poses of two states
Eigen::Matrix<double, 6, 1> Residual(const EkfPose& from,
                                     const EkfPose& to,
                                     const Pose& T_body_camera,
                                     const Pose& T_meas) {
  EkfState a = EkfState::Zero(), b = EkfState::Zero();
  a.head<6>() = from;
  b.head<6>() = to;
  const Pose T = (PoseOfState(a) * T_body_camera).inverse() * (PoseOfState(b) * T_body_camera);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = T.translation() - T_meas.translation();
  const Eigen::AngleAxisd log(T_meas.linear().transpose() * T.linear());
  r.tail<3>() = log.angle() * log.axis();
  return r;
}

TEST(CameraMotionSinceClone, CovarianceMatchesMonteCarloSamplesOfBothPoses) {
  const EkfConfig c;
  EkfState x0;
  x0 << 1.0, 2.0, 0.3, 0.02, -0.01, 2.5, 0.3, 0.4;
  Ekf ekf(c);
  ekf.Initialize(0, x0, CorrelatedCovariance());
  ekf.ClonePose();
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(ekf.UpdateOdometry(Eigen::Vector2d(0.3, 0.4), 0.05).applied);
    ekf.Predict(0.05);
  }
  Pose T_body_camera = Pose::Identity();
  T_body_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T_body_camera.translation() = Eigen::Vector3d(0.1, 0.0, 0.4);
  const EkfCameraMotion motion = CameraMotionSinceClone(ekf, T_body_camera);

  // the motion of the estimates
  EkfState clone_state = EkfState::Zero();
  clone_state.head<6>() = ekf.clone()->pose;
  const Pose expected = (PoseOfState(clone_state) * T_body_camera).inverse() *
                        (PoseOfState(ekf.state()) * T_body_camera);
  EXPECT_TRUE(motion.T_from_to.isApprox(expected, 1e-12));

  // samples of (clone, now) from their joint covariance, and the residual's covariance
  Eigen::Matrix<double, 12, 12> sigma;
  sigma << ekf.clone()->covariance, ekf.clone()->cross.topRows<6>().transpose(),
      ekf.clone()->cross.topRows<6>(), ekf.covariance().topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 12, 12> L = sigma.llt().matrixL();
  Rng rng(17);
  constexpr int kSamples = 20000;
  Eigen::Matrix<double, 6, 6> sampled = Eigen::Matrix<double, 6, 6>::Zero();
  for (int s = 0; s < kSamples; ++s) {
    Eigen::Matrix<double, 12, 1> z;
    for (int i = 0; i < 12; ++i) z[i] = rng.Gaussian();
    const Eigen::Matrix<double, 12, 1> d = L * z;
    const Eigen::Matrix<double, 6, 1> r = Residual(ekf.clone()->pose + d.head<6>(),
                                                   ekf.state().head<6>() + d.tail<6>(),
                                                   T_body_camera,
                                                   motion.T_from_to);
    sampled += r * r.transpose() / kSamples;
  }
  // each entry within 5 % of the largest variance of its row and column (sampling error 2 %)
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double scale = std::sqrt(sampled(i, i) * sampled(j, j));
      EXPECT_NEAR(motion.covariance(i, j), sampled(i, j), 0.05 * scale) << i << "," << j;
    }
  }
}

}  // namespace
}  // namespace rgbdlab::slam
