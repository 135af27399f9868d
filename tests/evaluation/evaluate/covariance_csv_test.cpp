// covariance.csv: its round trip, its errors, and the EKF consistency statistics against a truth
// whose errors and covariances the test chooses.

#include "evaluation/evaluate/covariance_csv.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/lie.hpp"
#include "core/random.hpp"

namespace rgbdlab::eval {
namespace {

using ::testing::HasSubstr;

// the body truth of a robot driving a circle of 2 m radius at 0.2 m/s, sampled at 10 Hz, in a
// world frame where it starts away from the origin
Trajectory CircleTruth(int n) {
  Trajectory truth;
  for (int k = 0; k < n; ++k) {
    const double yaw = 0.1 * 0.1 * k;  // omega = v / r = 0.1 rad/s
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(yaw + 0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(3.0 + 2.0 * std::sin(yaw), 1.0 - 2.0 * std::cos(yaw), 0.3);
    truth.Append(static_cast<TimestampNs>(k) * 100'000'000, T);
  }
  return truth;
}

// rows whose state is the truth in the filter's map (the first body frame) plus `error`
std::vector<CovarianceRow> RowsOf(const Trajectory& truth,
                                  const Eigen::Matrix<double, 6, 6>& covariance,
                                  const std::vector<Eigen::Matrix<double, 6, 1>>& errors) {
  std::vector<CovarianceRow> rows;
  for (size_t k = 0; k < truth.size(); ++k) {
    const Pose T_map_body = truth.T_parent_body[0].inverse() * truth.T_parent_body[k];
    CovarianceRow row;
    row.stamp_ns = truth.stamps_ns[k];
    row.state.head<3>() = T_map_body.translation() + errors[k].head<3>();
    row.state.segment<3>(3) = RollPitchYaw(T_map_body.linear()) + errors[k].tail<3>();
    row.state[6] = 0.2;
    row.state[7] = 0.1;
    row.variance.head<6>() = covariance.diagonal();
    row.variance.tail<2>().setConstant(1e-4);
    row.pose_covariance = covariance;
    row.nis_visual = k == 0 ? -1.0 : 6.0;
    row.nis_odometry = k == 0 ? -1.0 : 1.0;
    rows.push_back(row);
  }
  return rows;
}

TEST(CovarianceCsv, RoundTripsEveryColumn) {
  const Trajectory truth = CircleTruth(5);
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  P(0, 1) = P(1, 0) = 3e-5;
  P(2, 5) = P(5, 2) = -1e-6;
  std::vector<Eigen::Matrix<double, 6, 1>> errors(5, Eigen::Matrix<double, 6, 1>::Zero());
  errors[3] << 0.01, -0.02, 0.0, 0.001, 0.0, -0.003;
  const std::vector<CovarianceRow> rows = RowsOf(truth, P, errors);
  const std::string text = FormatCovarianceCsv(rows);
  EXPECT_EQ(text.substr(0, text.find('\n')), CovarianceCsvHeader());
  EXPECT_THAT(CovarianceCsvHeader(), HasSubstr("timestamp,x,y,z,roll,pitch,yaw,v,omega,var_x,"));
  EXPECT_THAT(CovarianceCsvHeader(), HasSubstr(",p_x_x,p_x_y,"));
  EXPECT_THAT(CovarianceCsvHeader(), HasSubstr(",p_yaw_yaw,nis_odometry,nis_visual,"));

  const std::vector<CovarianceRow> read = ParseCovarianceCsv(text, "c.csv");
  ASSERT_EQ(read.size(), rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(read[k].stamp_ns, rows[k].stamp_ns);
    EXPECT_LT((read[k].state - rows[k].state).norm(), 1e-8);
    EXPECT_LT((read[k].variance - rows[k].variance).norm(), 1e-12);
    EXPECT_LT((read[k].pose_covariance - rows[k].pose_covariance).norm(), 1e-12);
    EXPECT_EQ(read[k].nis_visual, rows[k].nis_visual);
    EXPECT_EQ(read[k].nis_accelerometer, -1.0);
  }
}

TEST(CovarianceCsv, MalformedFilesNameTheFileAndLine) {
  const std::string header = CovarianceCsvHeader() + "\n";
  EXPECT_THAT(
      [] {
        try {
          ParseCovarianceCsv("timestamp,x\n", "c.csv");
        } catch (const std::exception& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("c.csv:1"));
  std::string row = "0.1";
  for (int i = 0; i < 40; ++i) row += ",0";
  EXPECT_NO_THROW(ParseCovarianceCsv(header + row + "\n", "c.csv"));
  try {
    ParseCovarianceCsv(header + row + ",0\n", "c.csv");
    FAIL() << "a row of 42 fields";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.csv:2"));
  }
  try {
    ParseCovarianceCsv(header + "0.1,abc" + row.substr(5) + "\n", "c.csv");
    FAIL() << "a state that is not a number";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.csv:2"));
    EXPECT_THAT(e.what(), HasSubstr("abc"));
  }
  EXPECT_THROW(ParseCovarianceCsv("", "c.csv"), std::invalid_argument);
}

TEST(ComputeFusionStats, NeesIsTheQuadraticFormOfTheErrorInTheFirstBodyFrame) {
  const int n = 50;
  const Trajectory truth = CircleTruth(n);
  const Eigen::Matrix<double, 6, 6> P =
      (Eigen::Matrix<double, 6, 1>() << 1e-4, 4e-4, 1e-6, 1e-6, 1e-6, 1e-4).finished().asDiagonal();
  // errors of exactly 1, 2 and 0.5 sigma on x, y and yaw: NEES 1 + 4 + 0.25
  std::vector<Eigen::Matrix<double, 6, 1>> errors(n);
  for (auto& e : errors) e << 0.01, -0.04, 0.0, 0.0, 0.0, 0.005;
  const FusionStats stats = ComputeFusionStats(RowsOf(truth, P, errors), truth);
  ASSERT_TRUE(stats.nees.has_value()) << stats.message;
  EXPECT_EQ(stats.frames, n);
  EXPECT_EQ(stats.nees->samples, n);
  EXPECT_EQ(stats.nees->dof, 6);
  EXPECT_NEAR(stats.nees->mean, 5.25, 1e-6);
  // the bounds of an average of n chi-square(6) values straddle 6
  EXPECT_LT(stats.nees->bounds.lower, 6.0);
  EXPECT_GT(stats.nees->bounds.upper, 6.0);
  EXPECT_NEAR(stats.nis_visual.mean, 6.0, 1e-12);
  EXPECT_EQ(stats.nis_visual.samples, n - 1);
  EXPECT_EQ(stats.nis_accelerometer.samples, 0);
  // per dof: (6 (n - 1) + 1 (n - 1)) / (6 (n - 1) + 2 (n - 1))
  EXPECT_NEAR(stats.nis_per_dof.mean, 7.0 / 8.0, 1e-12);
  EXPECT_EQ(stats.nis_per_dof.samples, 8 * (n - 1));
  EXPECT_DOUBLE_EQ(stats.visual_share, 1.0);

  // a yaw error across the +-pi seam is wrapped, not 2 pi
  for (auto& e : errors) e << 0.0, 0.0, 0.0, 0.0, 0.0, 2.0 * std::numbers::pi - 0.01;
  const FusionStats wrapped = ComputeFusionStats(RowsOf(truth, P, errors), truth);
  ASSERT_TRUE(wrapped.nees.has_value());
  EXPECT_NEAR(wrapped.nees->mean, 1.0, 1e-6);
}

TEST(ComputeFusionStats, NeesIsEmptyWithoutBodyTruth) {
  const Trajectory truth = CircleTruth(4);
  const std::vector<Eigen::Matrix<double, 6, 1>> errors(4, Eigen::Matrix<double, 6, 1>::Zero());
  const std::vector<CovarianceRow> rows =
      RowsOf(truth, Eigen::Matrix<double, 6, 6>::Identity(), errors);
  const FusionStats none = ComputeFusionStats(rows, Trajectory{});
  EXPECT_FALSE(none.nees.has_value());
  EXPECT_THAT(none.message, HasSubstr("groundtruth_base.txt"));
  Trajectory short_truth = truth;
  short_truth.stamps_ns.resize(2);
  short_truth.T_parent_body.resize(2);
  const FusionStats partial = ComputeFusionStats(rows, short_truth);
  EXPECT_FALSE(partial.nees.has_value());
  EXPECT_THAT(partial.message, HasSubstr("no body truth at t = 0.2"));
}

}  // namespace
}  // namespace rgbdlab::eval
