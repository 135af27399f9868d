#include "evaluation/metrics/ate.hpp"

#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/testing/eval_ref.hpp"

namespace rgbdlab::eval {
namespace {

using testing::AssociateLikeEvo;
using testing::EvalRefDir;
using testing::KittiText;
using testing::LoadFr2DeskExpected;
using testing::MatchesPrinted;

constexpr int kPrintedDecimals = 6;  // expected.json rounds like the scripts' "%f"

// checks every statistic that `expected` lists against `stats`, to the printed digits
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

Trajectory MakeWigglyTrajectory(int n) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = 0.05 * i;
    const Pose pose = Eigen::Translation3d(std::cos(s), std::sin(2 * s), 0.1 * s) *
                      Eigen::AngleAxisd(0.3 * s, Eigen::Vector3d(0.2, 0.3, 1.0).normalized());
    t.Append(1'000'000'000LL + 33'333'333LL * i, pose);
  }
  return t;
}

Trajectory Transformed(const Trajectory& t, const Pose& T_map_world, double scale = 1.0) {
  Trajectory out;
  out.parent_frame = "map";
  for (size_t i = 0; i < t.size(); ++i) {
    Pose p = T_map_world * t.T_parent_body[i];
    p.translation() = scale * p.translation();
    out.Append(t.stamps_ns[i], p);
  }
  return out;
}

TEST(AteConfig, DefaultsAreValid) {
  EXPECT_EQ(AteConfig{}.Validate(), std::nullopt);
}

TEST(AteConfig, RejectsInvalid) {
  AteConfig c;
  c.max_difference_s = 0.0;
  EXPECT_NE(c.Validate(), std::nullopt);
  c = {};
  c.offset_s = std::nan("");
  EXPECT_NE(c.Validate(), std::nullopt);
  c = {};
  c.alignment = "affine";
  ASSERT_NE(c.Validate(), std::nullopt);
  EXPECT_NE(c.Validate()->find("AteConfig::alignment"), std::string::npos);
  EXPECT_THROW(ComputeAte(MakeWigglyTrajectory(5), MakeWigglyTrajectory(5), c),
               std::invalid_argument);
}

TEST(AteConfig, YamlRoundTrip) {
  AteConfig c;
  c.max_difference_s = 0.01;
  c.offset_s = -0.25;
  c.alignment = "sim3";
  AteConfig read;
  ReadConfig(ParseYaml(SaveYaml(c), "test"), "test", &read);
  EXPECT_EQ(read.max_difference_s, c.max_difference_s);
  EXPECT_EQ(read.offset_s, c.offset_s);
  EXPECT_EQ(read.alignment, c.alignment);
}

TEST(Ate, RigidlyMovedCopyHasZeroError) {
  const Trajectory gt = MakeWigglyTrajectory(200);
  const Pose T_map_world = Eigen::Translation3d(3.0, -1.0, 0.5) *
                           Eigen::AngleAxisd(1.2, Eigen::Vector3d(1, -2, 0.5).normalized());
  const AteResult ate = ComputeAte(gt, Transformed(gt, T_map_world));
  ASSERT_TRUE(ate.ok()) << ate.message;
  EXPECT_EQ(ate.pairs(), 200);
  EXPECT_LT(ate.error_m.rmse, 1e-9);
  EXPECT_LT(ate.error_m.max, 1e-9);
  EXPECT_TRUE(ate.T_world_map.isApprox(T_map_world.inverse(), 1e-9));
  EXPECT_DOUBLE_EQ(ate.scale, 1.0);
}

TEST(Ate, Sim3RecoversScaleOfScaledCopy) {
  const Trajectory gt = MakeWigglyTrajectory(200);
  const Pose T_map_world =
      Eigen::Translation3d(0.5, 2.0, -1.0) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ());
  const Trajectory est = Transformed(gt, T_map_world, 2.5);
  AteConfig config;
  config.alignment = "sim3";
  const AteResult ate = ComputeAte(gt, est, config);
  ASSERT_TRUE(ate.ok());
  EXPECT_NEAR(ate.scale, 1.0 / 2.5, 1e-12);
  EXPECT_LT(ate.error_m.rmse, 1e-9);
  // se3 cannot undo the scale
  EXPECT_GT(ComputeAte(gt, est).error_m.rmse, 0.1);
}

TEST(Ate, KnownIsotropicNoiseGivesKnownRmse) {
  // positions jittered by N(0, sigma^2) per axis: the RMSE is sigma * sqrt(3), less what the
  // alignment's 6 degrees of freedom absorb
  constexpr double kSigmaM = 0.01;
  constexpr int kPoses = 20000;
  const Trajectory gt = MakeWigglyTrajectory(kPoses);
  Trajectory est = gt;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, kSigmaM);
  for (Pose& p : est.T_parent_body) {
    p.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
  const AteResult ate = ComputeAte(gt, est);
  ASSERT_TRUE(ate.ok());
  EXPECT_NEAR(ate.error_m.rmse, kSigmaM * std::sqrt(3.0), 0.02 * kSigmaM * std::sqrt(3.0));
  // the mean of a chi distribution with 3 dof: sigma * 2 sqrt(2 / pi)
  EXPECT_NEAR(ate.error_m.mean, kSigmaM * 2.0 * std::sqrt(2.0 / M_PI), 0.02 * kSigmaM);
  AteConfig none;
  none.alignment = "none";
  EXPECT_NEAR(ComputeAte(gt, est, none).error_m.rmse, kSigmaM * std::sqrt(3.0), 0.02 * kSigmaM);
}

TEST(Ate, NoOverlapIsReportedNotThrown) {
  const Trajectory gt = MakeWigglyTrajectory(10);
  Trajectory est = gt;
  for (TimestampNs& s : est.stamps_ns) s += 5'000'000'000LL;
  const AteResult ate = ComputeAte(gt, est);
  EXPECT_FALSE(ate.ok());
  EXPECT_EQ(ate.error_m.n, 0);
  EXPECT_TRUE(std::isnan(ate.error_m.rmse));
}

TEST(Ate, DecreasingStampsThrow) {
  Trajectory gt = MakeWigglyTrajectory(10);
  std::swap(gt.stamps_ns[3], gt.stamps_ns[4]);
  EXPECT_THROW(ComputeAte(gt, MakeWigglyTrajectory(10)), std::invalid_argument);
}

TEST(AssociateTum, TakesClosestPairsGreedilyAndOnce) {
  // truth at 0, 10, 20 ms, estimate at 4, 6, 19 ms, max 5 ms: each estimate stamp has exactly
  // one truth stamp within reach
  Trajectory gt;
  Trajectory est;
  for (const TimestampNs ms : {0, 10, 20}) gt.Append(ms * 1'000'000, Pose::Identity());
  for (const TimestampNs ms : {4, 6, 19}) est.Append(ms * 1'000'000, Pose::Identity());
  AteConfig config;
  config.max_difference_s = 0.005;
  const std::vector<PosePair> pairs = AssociateTum(gt, est, config);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].gt, 0u);
  EXPECT_EQ(pairs[0].est, 0u);
  EXPECT_EQ(pairs[1].gt, 1u);
  EXPECT_EQ(pairs[1].est, 1u);
  EXPECT_EQ(pairs[2].gt, 2u);
  EXPECT_EQ(pairs[2].est, 2u);
  // the offset shifts the estimate: with +10 ms, 4 -> 14 is 4 ms from 10 and 6 from 20
  config.offset_s = 0.010;
  const std::vector<PosePair> shifted = AssociateTum(gt, est, config);
  ASSERT_EQ(shifted.size(), 2u);
  EXPECT_EQ(shifted[0].gt, 1u);
  EXPECT_EQ(shifted[0].est, 0u);
  EXPECT_EQ(shifted[1].gt, 2u);
  EXPECT_EQ(shifted[1].est, 1u);
}

TEST(AtePreset, EvoIsEvoApesAssociationWithTheSameAlignment) {
  const AteConfig evo = AtePreset("evo");
  EXPECT_EQ(evo.max_difference_s, 0.01);
  EXPECT_EQ(evo.association, "evo");
  EXPECT_EQ(evo.alignment, "se3");
  EXPECT_EQ(AtePreset("tum").association, "tum");
  EXPECT_EQ(AtePreset("tum").max_difference_s, 0.02);
  EXPECT_THROW(AtePreset("rpg"), std::invalid_argument);
  AteConfig bad;
  bad.association = "nearest";
  ASSERT_NE(bad.Validate(), std::nullopt);
  EXPECT_NE(bad.Validate()->find("AteConfig::association"), std::string::npos);
}

TEST(AssociateEvo, TakesTheNearestStampOfTheLongerTrajectoryInclusively) {
  // stamps that float64 holds exactly: truth at 0, 0.25, 0.5, 0.75 s, estimate at 0.0625, 0.1875,
  // 0.375 and 1 s, max 0.25 s inclusive: 0.0625 and 0.1875 take 0 and 0.25, 0.375 lies as far
  // from 0.25 as from 0.5 and takes the first (0.25 again), 1 is exactly 0.25 s from 0.75
  Trajectory gt;
  Trajectory est;
  for (const TimestampNs ms : {0, 250, 500, 750}) gt.Append(ms * 1'000'000, Pose::Identity());
  for (const TimestampNs us : {62'500, 187'500, 375'000, 1'000'000}) {
    est.Append(us * 1'000, Pose::Identity());
  }
  AteConfig config{.max_difference_s = 0.25, .association = "evo"};
  const std::vector<PosePair> pairs = AssociateEvo(gt, est, config);
  ASSERT_EQ(pairs.size(), 4u);
  const size_t expected_gt[] = {0, 1, 1, 3};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(pairs[k].est, k);
    EXPECT_EQ(pairs[k].gt, expected_gt[k]) << k;
  }
  // just below 0.25 s it drops the last pose; TUM's greedy pairing uses each stamp once and pairs
  // 0.375 with 0.5 instead
  config.max_difference_s = 0.2499;
  EXPECT_EQ(AssociateEvo(gt, est, config).size(), 3u);
  const std::vector<PosePair> tum = AssociateTum(gt, est, {.max_difference_s = 0.2499});
  ASSERT_EQ(tum.size(), 3u);
  EXPECT_EQ(tum[2].gt, 2u);
  EXPECT_EQ(tum[2].est, 2u);

  // a longer estimate searches the truth the other way round, its stamps moved by the offset:
  // estimate 0, 0.25, 0.5, 0.75 s + 0.0625 s meets truth 0.0625 and 0.3125 s exactly (and with
  // the offset's sign turned, neither)
  config = {.max_difference_s = 0.01, .offset_s = 0.0625, .association = "evo"};
  Trajectory short_gt;
  short_gt.Append(62'500'000, Pose::Identity());
  short_gt.Append(312'500'000, Pose::Identity());
  EXPECT_TRUE(AssociateEvo(short_gt,
                           gt,
                           {.max_difference_s = 0.01, .offset_s = -0.0625, .association = "evo"})
                  .empty());
  const std::vector<PosePair> swapped = AssociateEvo(short_gt, gt, config);
  ASSERT_EQ(swapped.size(), 2u);
  EXPECT_EQ(swapped[0].gt, 0u);
  EXPECT_EQ(swapped[0].est, 0u);
  EXPECT_EQ(swapped[1].gt, 1u);
  EXPECT_EQ(swapped[1].est, 1u);
}

TEST(AssociateEvo, KeepsRepeatedStampsAndTakesTheFirstOfThem) {
  Trajectory gt;
  for (const TimestampNs ms : {0, 10, 10, 10, 20}) gt.Append(ms * 1'000'000, Pose::Identity());
  Trajectory est;
  for (const TimestampNs ms : {9, 9}) est.Append(ms * 1'000'000, Pose::Identity());
  const std::vector<PosePair> pairs =
      AssociateEvo(gt, est, {.max_difference_s = 0.01, .association = "evo"});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].gt, 1u);
  EXPECT_EQ(pairs[1].gt, 1u);
  EXPECT_EQ(pairs[1].est, 1u);
  Trajectory decreasing = est;
  decreasing.stamps_ns[1] = 0;
  EXPECT_THROW(AssociateEvo(gt, decreasing, {.association = "evo"}), std::invalid_argument);
}

TEST(AteReference, Fr2DeskSe3MatchesEvaluateAte) {
  const std::string dir = EvalRefDir();
  const nlohmann::json expected = LoadFr2DeskExpected()["tum_evaluate_ate_se3_maxdiff0.02"];
  const Trajectory gt = io::ReadTumTrajectory(dir + "/tum/fr2_desk_groundtruth.txt");
  const Trajectory est = io::ReadTumTrajectory(dir + "/tum/fr2_desk_ORB.txt");
  const AteResult ate = ComputeAte(gt, est);
  ASSERT_TRUE(ate.ok()) << ate.message;
  ExpectStatsMatch(ate.error_m, expected);
  EXPECT_TRUE(MatchesPrinted(ate.scale, expected.at("scale"), kPrintedDecimals));
  // the README's headline digits
  EXPECT_EQ(ate.pairs(), 2223);
  EXPECT_TRUE(MatchesPrinted(ate.error_m.rmse, 0.008144, 6));
}

TEST(AteReference, Fr2DeskSim3MatchesEvaluateAteScale) {
  const std::string dir = EvalRefDir();
  const nlohmann::json expected = LoadFr2DeskExpected()["tum_evaluate_ate_scale_sim3_maxdiff0.02"];
  const Trajectory gt = io::ReadTumTrajectory(dir + "/tum/fr2_desk_groundtruth.txt");
  const Trajectory est = io::ReadTumTrajectory(dir + "/tum/fr2_desk_ORB.txt");
  AteConfig config;
  config.alignment = "sim3";
  const AteResult ate = ComputeAte(gt, est, config);
  ASSERT_TRUE(ate.ok()) << ate.message;
  ExpectStatsMatch(ate.error_m, expected);
  EXPECT_TRUE(MatchesPrinted(ate.scale, expected.at("scale"), kPrintedDecimals));
}

TEST(AteReference, KittiFilesOfTheEvoPairsMatchEvoApe) {
  // KITTI poses are stamped by index, so association pairs pose i with pose i: the fr2/desk pairs
  // that evo associates (t_max_diff 0.01 s), written as KITTI files, give evo's APE numbers
  const nlohmann::json expected = LoadFr2DeskExpected();
  const std::string dir = EvalRefDir();
  const auto [gt_matched, est_matched] =
      AssociateLikeEvo(io::ReadTumTrajectory(dir + "/tum/fr2_desk_groundtruth.txt"),
                       io::ReadTumTrajectory(dir + "/tum/fr2_desk_ORB.txt"),
                       0.01);
  const std::string folder = ::testing::TempDir();
  io::WriteFileAtomic(folder + "/gt_kitti.txt", KittiText(gt_matched));
  io::WriteFileAtomic(folder + "/est_kitti.txt", KittiText(est_matched));
  const Trajectory gt = io::ReadKittiTrajectory(folder + "/gt_kitti.txt");
  const Trajectory est = io::ReadKittiTrajectory(folder + "/est_kitti.txt");
  const AteResult aligned = ComputeAte(gt, est);
  ASSERT_TRUE(aligned.ok());
  ExpectStatsMatch(aligned.error_m, expected["evo_t_max_diff_0.01_ape_align_se3"]);
  AteConfig none;
  none.alignment = "none";
  const AteResult unaligned = ComputeAte(gt, est, none);
  ASSERT_TRUE(unaligned.ok());
  ExpectStatsMatch(unaligned.error_m, expected["evo_t_max_diff_0.01_ape_not_aligned"]);
}

// evo_ape on fr2/desk: the alignment and error part of ComputeAte reproduce evo's numbers once
// the stamps are associated evo's way
TEST(AteReference, Fr2DeskMatchesEvoApeWithEvoAssociation) {
  const std::string dir = EvalRefDir();
  const nlohmann::json expected = LoadFr2DeskExpected();
  const Trajectory gt = io::ReadTumTrajectory(dir + "/tum/fr2_desk_groundtruth.txt");
  const Trajectory est = io::ReadTumTrajectory(dir + "/tum/fr2_desk_ORB.txt");
  for (const std::string max_diff : {"0.01", "0.02"}) {
    SCOPED_TRACE("t_max_diff " + max_diff);
    const std::string prefix = "evo_t_max_diff_" + max_diff + "_ape_";
    const auto [gt_matched, est_matched] = AssociateLikeEvo(gt, est, std::stod(max_diff));
    const AteResult none = ComputeAte(gt_matched, est_matched, {.alignment = "none"});
    ExpectStatsMatch(none.error_m, expected[prefix + "not_aligned"]);
    const AteResult se3 = ComputeAte(gt_matched, est_matched, {.alignment = "se3"});
    ExpectStatsMatch(se3.error_m, expected[prefix + "align_se3"]);
    ExpectStatsMatch(se3.rot_error_deg, expected[prefix + "align_se3_angle_deg"]);
    const AteResult sim3 = ComputeAte(gt_matched, est_matched, {.alignment = "sim3"});
    ExpectStatsMatch(sim3.error_m, expected[prefix + "align_sim3"]);
    EXPECT_TRUE(MatchesPrinted(sim3.scale, expected[prefix + "align_sim3"]["scale"], 6));
  }
}

// the evo preset itself, against evo_ape --align's published numbers and the pairs of the
// association above
TEST(AteReference, Fr2DeskEvoPresetMatchesEvoApe) {
  const std::string dir = EvalRefDir();
  const nlohmann::json expected = LoadFr2DeskExpected();
  const Trajectory gt = io::ReadTumTrajectory(dir + "/tum/fr2_desk_groundtruth.txt");
  const Trajectory est = io::ReadTumTrajectory(dir + "/tum/fr2_desk_ORB.txt");
  const AteResult ate = ComputeAte(gt, est, AtePreset("evo"));
  ASSERT_TRUE(ate.ok()) << ate.message;
  EXPECT_EQ(ate.pairs(), 2174);
  EXPECT_TRUE(MatchesPrinted(ate.error_m.rmse, 0.008119, 6));
  ExpectStatsMatch(ate.error_m, expected["evo_t_max_diff_0.01_ape_align_se3"]);
  ExpectStatsMatch(ate.rot_error_deg, expected["evo_t_max_diff_0.01_ape_align_se3_angle_deg"]);
  AteConfig wider = AtePreset("evo");
  wider.max_difference_s = 0.02;
  ExpectStatsMatch(ComputeAte(gt, est, wider).error_m,
                   expected["evo_t_max_diff_0.02_ape_align_se3"]);

  const auto [gt_matched, est_matched] = AssociateLikeEvo(gt, est, 0.01);
  ASSERT_EQ(gt_matched.size(), ate.gt_stamps_ns.size());
  const std::vector<PosePair> pairs = AssociateEvo(gt, est, AtePreset("evo"));
  for (size_t k = 0; k < pairs.size(); ++k) {
    ASSERT_TRUE(gt_matched.T_parent_body[k].isApprox(gt.T_parent_body[pairs[k].gt], 0.0)) << k;
    ASSERT_TRUE(est_matched.T_parent_body[k].isApprox(est.T_parent_body[pairs[k].est], 0.0)) << k;
  }
}

TEST(Ate, RotationalErrorOfAKnownTilt) {
  // the estimate's orientations are all tilted by 2 deg about their own x axis; positions agree
  const Trajectory gt = MakeWigglyTrajectory(100);
  Trajectory est = gt;
  for (Pose& p : est.T_parent_body)
    p = p * Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitX());
  const AteResult ate = ComputeAte(gt, est);
  EXPECT_LT(ate.error_m.max, 1e-9);
  EXPECT_NEAR(ate.rot_error_deg.min, 2.0, 1e-9);
  EXPECT_NEAR(ate.rot_error_deg.max, 2.0, 1e-9);
}

}  // namespace
}  // namespace rgbdlab::eval
