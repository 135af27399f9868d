#include "core/consistency.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "core/random.hpp"

namespace rgbdlab {
namespace {

TEST(ChiSquareQuantile, MatchesTables) {
  // scipy.stats.chi2.ppf
  EXPECT_NEAR(ChiSquareQuantile(0.975, 1), 5.023886187314888, 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 1), 0.0009820691171752555, 1e-12);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 8), 17.534546139484647, 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 8), 2.1797307472526497, 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 2), 5.991464547107979, 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 100), 99.33412923598846, 1e-8);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 3), 16.26623619623813, 1e-8);
  EXPECT_NEAR(ChiSquareQuantile(0.001, 3), 0.024297585815692732, 1e-11);
  EXPECT_THROW(ChiSquareQuantile(1.0, 2), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(0.5, 0), std::invalid_argument);
}

TEST(AverageChiSquareBounds, MatchBarShalomsExampleAndScipy) {
  // Bar-Shalom et al. 2001 sec. 5.4.2: 50 runs of a 2-dof NEES, 95 %: [1.5, 2.6]
  const ChiSquareBounds two = AverageChiSquareBounds(2, 50);
  EXPECT_NEAR(two.lower, 1.4844385494984746, 1e-9);
  EXPECT_NEAR(two.upper, 2.5912239437167317, 1e-9);
  const ChiSquareBounds eight = AverageChiSquareBounds(8, 200);
  EXPECT_NEAR(eight.lower, 7.455169930506006, 1e-9);
  EXPECT_NEAR(eight.upper, 8.563771425047612, 1e-9);
  const ChiSquareBounds six = AverageChiSquareBounds(6, 1000);
  EXPECT_NEAR(six.lower, 5.787197241969326, 1e-9);
  EXPECT_NEAR(six.upper, 6.216591278981366, 1e-9);
  EXPECT_THROW(AverageChiSquareBounds(8, 0), std::invalid_argument);
  EXPECT_THROW(AverageChiSquareBounds(8, 10, 1.0), std::invalid_argument);
}

TEST(Nees, IsTheMahalanobisNormSquared) {
  EXPECT_DOUBLE_EQ(Nees(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(1.0, 4.0).asDiagonal()), 2.0);
  EXPECT_DOUBLE_EQ(Nis(Eigen::Vector2d(3.0, 0.0), Eigen::Matrix2d::Identity() * 9.0), 1.0);
  EXPECT_TRUE(std::isnan(Nees(Eigen::Vector2d(1.0, 0.0), Eigen::Matrix2d::Zero())));
  EXPECT_THROW(Nees(Eigen::Vector3d::Zero(), Eigen::Matrix2d::Identity()), std::invalid_argument);
}

TEST(Nees, OfLinearGaussianErrorsAveragesTheDimension) {
  // errors drawn from N(0, P) for a random 8x8 P: the mean NEES lies in the chi-square bounds
  Rng rng(42);
  Eigen::MatrixXd A(8, 8);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = rng.Gaussian();
  const Eigen::MatrixXd P = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(8, 8);
  const Eigen::MatrixXd L = P.llt().matrixL();
  constexpr int kSamples = 2000;
  double sum = 0.0;
  for (int s = 0; s < kSamples; ++s) {
    Eigen::VectorXd z(8);
    for (int i = 0; i < 8; ++i) z[i] = rng.Gaussian();
    sum += Nees(L * z, P);
  }
  const ChiSquareBounds bounds = AverageChiSquareBounds(8, kSamples);
  EXPECT_GT(sum / kSamples, bounds.lower);
  EXPECT_LT(sum / kSamples, bounds.upper);
}

}  // namespace
}  // namespace rgbdlab
