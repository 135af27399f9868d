#include "evaluation/metrics/rpe.hpp"

#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/config_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/testing/eval_ref.hpp"

namespace rgbdlab::eval {
namespace {

using testing::MatchesPrinted;

constexpr int kPrintedDecimals = 6;

void ExpectStatsMatch(const ErrorStats& stats, const nlohmann::json& expected) {
  EXPECT_EQ(stats.n, expected.at("n").get<int>());
  EXPECT_TRUE(MatchesPrinted(stats.rmse, expected.at("rmse"), kPrintedDecimals)) << "rmse";
  EXPECT_TRUE(MatchesPrinted(stats.mean, expected.at("mean"), kPrintedDecimals)) << "mean";
  EXPECT_TRUE(MatchesPrinted(stats.median, expected.at("median"), kPrintedDecimals)) << "median";
  EXPECT_TRUE(MatchesPrinted(stats.std, expected.at("std"), kPrintedDecimals)) << "std";
  EXPECT_TRUE(MatchesPrinted(stats.min, expected.at("min"), kPrintedDecimals)) << "min";
  EXPECT_TRUE(MatchesPrinted(stats.max, expected.at("max"), kPrintedDecimals)) << "max";
  EXPECT_TRUE(MatchesPrinted(stats.sse, expected.at("sse"), kPrintedDecimals)) << "sse";
}

double Stat(const ErrorStats& stats, const std::string& key) {
  if (key == "rmse") return stats.rmse;
  if (key == "mean") return stats.mean;
  if (key == "median") return stats.median;
  if (key == "std") return stats.std;
  if (key == "min") return stats.min;
  return stats.max;
}

// 30 Hz poses moving on a helix and turning, stamped like a TUM sequence
Trajectory MakeHelix(int n, TimestampNs start_ns = 1'311'868'164'363'181'000LL) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = 0.03 * i;
    const Pose pose = Eigen::Translation3d(std::cos(s), std::sin(s), 0.2 * s) *
                      Eigen::AngleAxisd(s, Eigen::Vector3d(0.1, 0.2, 1.0).normalized());
    t.Append(start_ns + 33'333'333LL * i, pose);
  }
  return t;
}

TEST(RpeConfig, DefaultsAreValid) {
  EXPECT_EQ(RpeConfig{}.Validate(), std::nullopt);
}

TEST(RpeConfig, RejectsInvalid) {
  RpeConfig c;
  c.delta = 0.0;
  EXPECT_NE(c.Validate(), std::nullopt);
  c = {};
  c.delta_unit = "km";
  ASSERT_NE(c.Validate(), std::nullopt);
  EXPECT_NE(c.Validate()->find("RpeConfig::delta_unit"), std::string::npos);
  c = {};
  c.offset_s = INFINITY;
  EXPECT_NE(c.Validate(), std::nullopt);
  c.offset_s = 0.0;
  c.delta = -1.0;
  EXPECT_THROW(ComputeRpe(MakeHelix(10), MakeHelix(10), c), std::invalid_argument);
}

TEST(RpeConfig, EvoPresetAndItsUnits) {
  const RpeConfig evo = RpePreset("evo");
  EXPECT_EQ(evo.pairing, "evo");
  EXPECT_EQ(evo.delta, 1.0);
  EXPECT_EQ(evo.delta_unit, "f");
  EXPECT_EQ(evo.max_difference_s, 0.01);
  EXPECT_EQ(evo.Validate(), std::nullopt);
  EXPECT_EQ(RpePreset("tum").pairing, "tum");
  EXPECT_THROW(RpePreset("kitti"), std::invalid_argument);
  RpeConfig seconds = evo;
  seconds.delta_unit = "s";  // evo has no seconds
  ASSERT_NE(seconds.Validate(), std::nullopt);
  EXPECT_NE(seconds.Validate()->find("evo"), std::string::npos);
  RpeConfig metres;
  metres.delta_unit = "m";
  EXPECT_EQ(metres.Validate(), std::nullopt);
  metres.max_difference_s = 0.0;
  EXPECT_NE(metres.Validate(), std::nullopt);
}

// 0.25 m steps along x, one per frame at 30 Hz (sums of 0.25 are exact)
Trajectory MakeLine(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    t.Append(1'000'000'000LL + 33'333'333LL * i, Pose(Eigen::Translation3d(0.25 * i, 0, 0)));
  }
  return t;
}

TEST(Rpe, MetresOfPathPairLikeTheEquivalentFrames) {
  // with the TUM pairing, 1 m of path along the line is 4 frames: the same pairs and errors
  const Trajectory est = MakeLine(200);
  const Trajectory gt = MakeHelix(200, est.stamps_ns[0]);
  const RpeResult by_path = ComputeRpe(gt, est, {.delta = 1.0, .delta_unit = "m"});
  const RpeResult by_frames = ComputeRpe(gt, est, {.delta = 4.0, .delta_unit = "f"});
  ASSERT_TRUE(by_path.ok()) << by_path.message;
  EXPECT_EQ(by_path.pairs(), by_frames.pairs());
  EXPECT_EQ(by_path.est_stamps_ns_1, by_frames.est_stamps_ns_1);
  EXPECT_EQ(by_path.trans_errors_m, by_frames.trans_errors_m);
}

TEST(Rpe, EvoPairsConsecutivePosesByFramesOrPath) {
  const Trajectory est = MakeLine(41);
  const Trajectory gt = MakeHelix(41, est.stamps_ns[0]);
  // frames: poses 0, 3, 6, ..., 39 give 13 consecutive pairs
  const RpeResult frames = ComputeRpe(gt, est, {.delta = 3.0, .delta_unit = "f", .pairing = "evo"});
  ASSERT_TRUE(frames.ok()) << frames.message;
  ASSERT_EQ(frames.pairs(), 13);
  EXPECT_EQ(frames.est_stamps_ns_0[1], est.stamps_ns[3]);
  EXPECT_EQ(frames.est_stamps_ns_1[1], est.stamps_ns[6]);
  // metres: the first pose to have travelled 1 m since the last chosen one: 4, 8, ..., 40
  const RpeResult path = ComputeRpe(gt, est, {.delta = 1.0, .delta_unit = "m", .pairing = "evo"});
  ASSERT_TRUE(path.ok()) << path.message;
  ASSERT_EQ(path.pairs(), 9);
  EXPECT_EQ(path.est_stamps_ns_0[0], est.stamps_ns[4]);
  EXPECT_EQ(path.est_stamps_ns_1[8], est.stamps_ns[40]);
  // each error is that of the true and estimated motion between the two poses
  const Pose Q = gt.T_parent_body[4].inverse() * gt.T_parent_body[8];
  const Pose P = est.T_parent_body[4].inverse() * est.T_parent_body[8];
  EXPECT_NEAR(path.trans_errors_m[0], (Q.inverse() * P).translation().norm(), 1e-12);
}

TEST(RpeConfig, YamlRoundTrip) {
  RpeConfig c;
  c.delta = 5.0;
  c.delta_unit = "f";
  c.offset_s = 0.5;
  RpeConfig read;
  ReadConfig(ParseYaml(SaveYaml(c), "test"), "test", &read);
  EXPECT_EQ(read.delta, c.delta);
  EXPECT_EQ(read.delta_unit, c.delta_unit);
  EXPECT_EQ(read.offset_s, c.offset_s);
}

TEST(Rpe, IdenticalTrajectoriesHaveZeroError) {
  const Trajectory gt = MakeHelix(300);
  for (const char* unit : {"s", "f"}) {
    const RpeConfig config{.delta_unit = unit};
    const RpeResult rpe = ComputeRpe(gt, gt, config);
    ASSERT_TRUE(rpe.ok()) << rpe.message;
    EXPECT_GT(rpe.pairs(), 200);
    EXPECT_LT(rpe.trans_m.max, 1e-9);
    EXPECT_LT(rpe.rot_deg.max, 1e-5);  // acos near 1 loses half the digits
  }
}

TEST(Rpe, RigidlyMovedCopyHasZeroError) {
  const Trajectory gt = MakeHelix(300);
  Trajectory est = gt;
  const Pose T_map_world =
      Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX());
  for (Pose& p : est.T_parent_body) p = T_map_world * p;
  const RpeResult rpe = ComputeRpe(gt, est);
  ASSERT_TRUE(rpe.ok());
  EXPECT_LT(rpe.trans_m.max, 1e-9);
}

TEST(Rpe, ConstantPerFrameErrorIsRecovered) {
  // every estimated frame-to-frame motion is the true one preceded by a fixed error C of 1 cm and
  // 0.5 deg, P_i^-1 P_i+1 = C Q_i^-1 Q_i+1, so with delta one frame every pair has E = C
  const Trajectory gt = MakeHelix(100);
  const Pose C = Eigen::Translation3d(0.006, 0.0, 0.008) *
                 Eigen::AngleAxisd(0.5 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY());
  Trajectory est = gt;
  for (size_t i = 1; i < est.size(); ++i) {
    est.T_parent_body[i] =
        est.T_parent_body[i - 1] * C * gt.T_parent_body[i - 1].inverse() * gt.T_parent_body[i];
  }
  const RpeConfig config{.delta_unit = "f"};
  const RpeResult rpe = ComputeRpe(gt, est, config);
  ASSERT_TRUE(rpe.ok());
  EXPECT_EQ(rpe.pairs(), 98);  // the pair ending at the last pose and the last pose are dropped
  EXPECT_NEAR(rpe.rot_deg.min, 0.5, 1e-6);
  EXPECT_NEAR(rpe.rot_deg.max, 0.5, 1e-6);
  EXPECT_NEAR(rpe.trans_m.min, 0.01, 1e-9);
  EXPECT_NEAR(rpe.trans_m.max, 0.01, 1e-9);
  EXPECT_NEAR(rpe.trans_m.rmse, 0.01, 1e-9);
}

TEST(Rpe, PairsWithoutNearbyTruthAreDropped) {
  // truth at 30 Hz with a hole over frames 100..159, the estimate 10 ms late; an estimate pose
  // counts when a truth pose is within twice the median interval (66.7 ms): 101..157 do not
  const Trajectory full = MakeHelix(300);
  Trajectory gt;
  for (size_t i = 0; i < full.size(); ++i) {
    if (i < 100 || i >= 160) gt.Append(full.stamps_ns[i], full.T_parent_body[i]);
  }
  Trajectory est = full;
  for (TimestampNs& s : est.stamps_ns) s += 10'000'000;
  const RpeConfig config{.delta_unit = "f"};
  const RpeResult rpe = ComputeRpe(gt, est, config);
  ASSERT_TRUE(rpe.ok());
  // pairs (i, i+1) for i in 0..297, less i in 100..157
  EXPECT_EQ(rpe.pairs(), 298 - 58);
}

TEST(Rpe, NoOverlapIsReportedNotThrown) {
  const Trajectory gt = MakeHelix(10);
  const RpeResult rpe = ComputeRpe(gt, MakeHelix(10, 0));
  EXPECT_FALSE(rpe.ok());
  EXPECT_TRUE(std::isnan(rpe.trans_m.rmse));
}

class RpeReference : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::EvalRefDir();
    expected_ = testing::LoadFr2DeskExpected();
    gt_ = io::ReadTumTrajectory(dir_ + "/tum/fr2_desk_groundtruth.txt");
    est_ = io::ReadTumTrajectory(dir_ + "/tum/fr2_desk_ORB.txt");
  }
  std::string dir_;
  nlohmann::json expected_;
  Trajectory gt_;
  Trajectory est_;
};

TEST_F(RpeReference, Fr2DeskOneSecondMatchesEvaluateRpe) {
  const RpeResult rpe = ComputeRpe(gt_, est_);
  ASSERT_TRUE(rpe.ok()) << rpe.message;
  ExpectStatsMatch(rpe.trans_m, expected_["tum_evaluate_rpe_fixed_delta_1s"]["trans_m"]);
  ExpectStatsMatch(rpe.rot_deg, expected_["tum_evaluate_rpe_fixed_delta_1s"]["rot_deg"]);
}

TEST_F(RpeReference, Fr2DeskOneFrameMatchesEvaluateRpe) {
  const RpeConfig config{.delta_unit = "f"};
  const RpeResult rpe = ComputeRpe(gt_, est_, config);
  ASSERT_TRUE(rpe.ok()) << rpe.message;
  ExpectStatsMatch(rpe.trans_m, expected_["tum_evaluate_rpe_fixed_delta_1frame"]["trans_m"]);
  ExpectStatsMatch(rpe.rot_deg, expected_["tum_evaluate_rpe_fixed_delta_1frame"]["rot_deg"]);
}

TEST_F(RpeReference, Fr2DeskEvoPresetMatchesEvoRpe) {
  for (const std::string max_diff : {"0.01", "0.02"}) {
    SCOPED_TRACE("t_max_diff " + max_diff);
    RpeConfig config = RpePreset("evo");
    config.max_difference_s = std::stod(max_diff);
    const RpeResult rpe = ComputeRpe(gt_, est_, config);
    ASSERT_TRUE(rpe.ok()) << rpe.message;
    const std::string prefix = "evo_t_max_diff_" + max_diff + "_rpe_delta1f_";
    ExpectStatsMatch(rpe.trans_m, expected_[prefix + "trans"]);
    ExpectStatsMatch(rpe.rot_deg, expected_[prefix + "angle_deg"]);
  }
}

TEST_F(RpeReference, Kitti00TenMetresMatchesEvoRpe) {
  // evo_rpe kitti --delta 10 --delta_unit m; KITTI poses are stamped 1 s apart, so evo's
  // association pairs pose i with pose i
  const std::string kitti = testing::SharedKittiDir();
  if (kitti.empty())
    GTEST_SKIP() << "no ../shared/eval_ref/kitti (not in the repository: CC BY-NC-SA)";
  const nlohmann::json expected = testing::LoadSharedKittiExpected()["evo_rpe_delta10m_trans"];
  const Trajectory gt = io::ReadKittiTrajectory(kitti + "/KITTI_00_gt.txt");
  const Trajectory est = io::ReadKittiTrajectory(kitti + "/KITTI_00_ORB.txt");
  RpeConfig config = RpePreset("evo");
  config.delta = 10.0;
  config.delta_unit = "m";
  const RpeResult rpe = ComputeRpe(gt, est, config);
  ASSERT_TRUE(rpe.ok()) << rpe.message;
  // the same pairs; rgbdlab's KITTI reader re-orthonormalises the rotations that KITTI prints
  // with 6 to 9 digits, evo takes the printed matrices, so the errors differ by ~1e-7 m
  EXPECT_EQ(rpe.trans_m.n, expected.at("n").get<int>());
  for (const char* key : {"rmse", "mean", "median", "std", "min", "max"}) {
    EXPECT_NEAR(Stat(rpe.trans_m, key), expected.at(key).get<double>(), 1e-6) << key;
  }
  EXPECT_NEAR(rpe.trans_m.sse, expected.at("sse").get<double>(), 2e-5);
}

}  // namespace
}  // namespace rgbdlab::eval
