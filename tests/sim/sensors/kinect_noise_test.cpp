#include "sim/sensors/kinect_noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace rgbdlab::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(AxialSigma, MatchesNguyenBelowSixtyDegrees) {
  const KinectNoiseConfig noise;
  // sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 ([Nguyen] eq. (1))
  EXPECT_NEAR(AxialSigmaM(noise, 1.0, 0.0), 0.0012 + 0.0019 * 0.36, 1e-12);
  EXPECT_NEAR(AxialSigmaM(noise, 2.0, 30 * kDeg), 0.0012 + 0.0019 * 2.56, 1e-12);
  EXPECT_NEAR(AxialSigmaM(noise, 3.0, 60 * kDeg), 0.0012 + 0.0019 * 6.76, 1e-12);
}

TEST(AxialSigma, AddsTheAngleTermBeyondSixtyDegrees) {
  const KinectNoiseConfig noise;
  const double theta = 75 * kDeg;
  const double r = theta / (std::numbers::pi / 2 - theta);
  EXPECT_NEAR(AxialSigmaM(noise, 2.0, theta),
              0.0012 + 0.0019 * 2.56 + 0.0001 / std::sqrt(2.0) * r * r,
              1e-12);
}

TEST(LateralSigma, MatchesNguyen) {
  const KinectNoiseConfig noise;
  EXPECT_NEAR(LateralSigmaPx(noise, 0.0), 0.8, 1e-12);
  const double theta = 45 * kDeg;
  EXPECT_NEAR(LateralSigmaPx(noise, theta), 0.8 + 0.035 * 1.0, 1e-12);
}

TEST(AngleRatioOfCos, IsThetaOverNinetyDegreesLessTheta) {
  for (double deg = 0.5; deg < 89.9; deg += 0.5) {
    const float c = static_cast<float>(std::cos(deg * kDeg));
    const double theta = std::acos(static_cast<double>(c));  // of the float cosine
    const double r = theta / (std::numbers::pi / 2 - theta);
    EXPECT_NEAR(AngleRatioOfCos(c), r, 1e-6 * r + 1e-7) << deg;
  }
  EXPECT_EQ(AngleRatioOfCos(1.0f), 0.0f);
  EXPECT_EQ(AngleRatioOfCos(2.0f), 0.0f);
  // finite at and beyond 90 deg, as at cos theta = 1/8192
  EXPECT_EQ(AngleRatioOfCos(0.0f), AngleRatioOfCos(1.0f / 8192.0f));
  EXPECT_EQ(AngleRatioOfCos(-0.5f), AngleRatioOfCos(1.0f / 8192.0f));
  EXPECT_GT(AngleRatioOfCos(0.0f), 5000.0f);
}

TEST(InverseDepthSigma, IsSigmaZOverZSquared) {
  EXPECT_DOUBLE_EQ(InverseDepthSigma(0.004, 2.0), 0.001);
}

TEST(AxialInverseDepthSigma, IsTheAxialSigmaOverZSquared) {
  const KinectNoiseConfig noise;
  const double theta = 75 * kDeg;
  const double r = theta / (std::numbers::pi / 2 - theta);
  for (const double z : {0.5, 1.0, 2.5, 7.0}) {
    EXPECT_NEAR(AxialInverseDepthSigma(noise, 1.0 / z),
                InverseDepthSigma(AxialSigmaM(noise, z, 0.0), z),
                1e-15);
    EXPECT_NEAR(AxialInverseDepthSigma(noise, 1.0 / z, r),
                InverseDepthSigma(AxialSigmaM(noise, z, theta), z),
                1e-15);
  }
}

TEST(DepthOfRawDisparity, IsWhatQuantisationReportsOnTheGrid) {
  const KinectQuantisationConfig q;
  for (const long raw : {0L, 100L, 700L, 1000L}) {
    const double inv = q.offset_inv_m - static_cast<double>(raw) * q.step_inv_m;
    EXPECT_EQ(DepthOfRawDisparity(q, raw), QuantiseInverseDepth(q, inv)) << raw;
  }
}

TEST(QuantiseInverseDepth, ReportsWholeMillimetresOnTheRawGrid) {
  const KinectQuantisationConfig q;
  const double z = QuantiseInverseDepth(q, 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(z * 1000.0, std::round(z * 1000.0));
  EXPECT_NEAR(z, 2.0, 0.5 * q.step_inv_m * 4.0 + 5e-4);
  // adjacent raw values differ by step_inv_m in 1/Z
  const long raw = RawDisparity(q, 0.5);
  const double z0 = 1.0 / (q.offset_inv_m - raw * q.step_inv_m);
  const double z1 = 1.0 / (q.offset_inv_m - (raw + 1) * q.step_inv_m);
  EXPECT_NEAR(z1 - z0, q.step_inv_m * 4.0, 0.02 * q.step_inv_m * 4.0);
}

TEST(QuantiseInverseDepth, ReturnsZeroOffTheGrid) {
  const KinectQuantisationConfig q;
  EXPECT_EQ(QuantiseInverseDepth(q, 10.0), 0.0);   // 0.1 m: raw < 0
  EXPECT_EQ(QuantiseInverseDepth(q, -10.0), 0.0);  // beyond raw_invalid
}

TEST(RawDisparityOrInvalid, IsRawDisparityOnTheGridElseRawInvalid) {
  const KinectQuantisationConfig q;
  // both sides of the grid's ends and of rounding boundaries, far off it, and not a number
  std::vector<double> inverse_depths = {-1e300, -10.0, 10.0, 1e300, std::nan("")};
  for (const double raw : {-1.0, -0.5, 0.0, 0.5, 1.0, 700.5, 2045.5, 2046.0, 2046.5, 2047.0}) {
    for (const double nudge : {-1e-9, 0.0, 1e-9}) {
      inverse_depths.push_back(q.offset_inv_m - (raw + nudge) * q.step_inv_m);
    }
  }
  for (const double inv : inverse_depths) {
    const long raw = RawDisparity(q, inv);
    const long expected = raw >= 0 && raw < q.raw_invalid ? raw : q.raw_invalid;
    EXPECT_EQ(RawDisparityOrInvalid(q, inv), expected) << inv;
  }
}

TEST(RowRng, AheadAndSkipAreTheCallsOfBits) {
  RowRng a(123), b(123);
  for (std::uint64_t k = 0; k < 5; ++k) EXPECT_EQ(a.Ahead(k), RowRng(b).Ahead(k));
  const std::uint64_t third = a.Ahead(2);
  b.Bits();
  b.Bits();
  EXPECT_EQ(b.Bits(), third);
  a.Skip(3);
  EXPECT_EQ(a.Bits(), b.Bits());
  const double u = RowRng(9).Uniform();
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
}

TEST(NormalDraws, AreStandardNormal) {
  NormalDraws draws(77);
  const int n = 400000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0, largest = 0.0;
  int beyond_two = 0;
  for (int i = 0; i < n; ++i) {
    const double x = draws();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    largest = std::max(largest, std::abs(x));
    beyond_two += std::abs(x) > 2.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // the normal's kurtosis
  EXPECT_NEAR(static_cast<double>(beyond_two) / n, std::erfc(2.0 / std::numbers::sqrt2), 0.002);
  EXPECT_LT(largest, 3.9);  // the table ends at the quantile of 1/16384
}

TEST(NormalDraws, FloatsAreTheDrawsOneByOne) {
  for (const int skip : {0, 1}) {  // with and without a spare half word
    for (const int n : {0, 1, 2, 7, 640}) {
      NormalDraws one_by_one(5), at_once(5);
      for (int i = 0; i < skip; ++i) {
        one_by_one();
        at_once();
      }
      std::vector<float> out(n);
      std::vector<std::uint32_t> halves(n + 1);
      at_once.Floats(n, halves.data(), out.data());
      for (int i = 0; i < n; ++i) ASSERT_EQ(out[i], static_cast<float>(one_by_one())) << i;
      EXPECT_EQ(at_once(), one_by_one()) << "the next draw after " << n;
    }
  }
}

}  // namespace
}  // namespace rgbdlab::sim
