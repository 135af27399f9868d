// Tests of RESULT/loops.csv: the strict parser and its errors, the closure counts and the false
// closures against a hand-made truth, and metrics.json's "loop_closures" through EvaluateFolders.

#include "evaluation/evaluate/loops_csv.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/evaluate.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kHeader = std::string(kLoopsCsvHeader) + "\n";

// a message of the exception `f` throws, or "" when it throws none
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_loops_csv_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// one loops.csv row as apps/result_folder.cpp writes it (TUM order t, q; 9 decimals)
std::string LoopLine(TimestampNs from_ns,
                     TimestampNs to_ns,
                     int from_frame,
                     int to_frame,
                     const Pose& T_from_to,
                     const char* verdict,
                     const char* reason = "") {
  const Eigen::Vector3d t = T_from_to.translation();
  const Eigen::Quaterniond q(T_from_to.linear());
  char line[512];
  std::snprintf(line,
                sizeof(line),
                "%s,%s,%d,%d,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,25,0.8,0.004,%s,%s\n",
                io::FormatNsAsSeconds(from_ns).c_str(),
                io::FormatNsAsSeconds(to_ns).c_str(),
                from_frame,
                to_frame,
                t.x(),
                t.y(),
                t.z(),
                q.x(),
                q.y(),
                q.z(),
                q.w(),
                verdict,
                reason);
  return line;
}

// a truth that turns and climbs: pose i at 1 + 0.1 i s, so relative poses need both rotations
Trajectory TurningTruth() {
  Trajectory truth;
  for (int i = 0; i < 20; ++i) {
    Pose T_world_camera(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(0.2, 0.3, 1.0).normalized()));
    T_world_camera.translation() = Eigen::Vector3d(0.5 * std::cos(0.3 * i), 0.4 * i, 0.05 * i);
    truth.Append(1'000'000'000LL + 100'000'000LL * i, T_world_camera);
  }
  return truth;
}

TimestampNs StampOf(int i) {
  return 1'000'000'000LL + 100'000'000LL * i;
}

// the true pose of camera j in camera i of TurningTruth()
Pose TrueRelative(const Trajectory& truth, int i, int j) {
  return truth.T_parent_body[static_cast<size_t>(i)].inverse() *
         truth.T_parent_body[static_cast<size_t>(j)];
}

// `T` moved by `offset_m` along its own x axis
Pose Shifted(const Pose& T, double offset_m) {
  Pose out = T;
  out.translation() += T.linear() * Eigen::Vector3d(offset_m, 0, 0);
  return out;
}

// three closures: a true one (exact), a false one (15 cm off), and a rejected one (far off)
std::string HandMadeLoops(const Trajectory& truth) {
  return kHeader +
         LoopLine(StampOf(2), StampOf(15), 60, 450, TrueRelative(truth, 2, 15), "accepted") +
         LoopLine(StampOf(4),
                  StampOf(17),
                  120,
                  510,
                  Shifted(TrueRelative(truth, 4, 17), 0.15),
                  "accepted") +
         LoopLine(StampOf(1),
                  StampOf(18),
                  30,
                  540,
                  Pose::Identity(),
                  "rejected",
                  "icp: overlap 0.1 below 0.3");
}

TEST(LoopsCsv, ParsesEveryColumn) {
  Pose T(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  T.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  const std::string text = kHeader + LoopLine(StampOf(0), StampOf(9), 0, 270, T, "accepted") +
                           "1.100000,24.066666667,33,722,0.1,0.2,0.3,0,0,0,2,13,-1,-1,rejected,"
                           "features: too few inliers\n";
  const std::vector<LoopRow> rows = ParseLoopsCsv(text, "R/loops.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].from_stamp_ns, 1'000'000'000LL);
  EXPECT_EQ(rows[0].to_stamp_ns, 1'900'000'000LL);
  EXPECT_EQ(rows[0].from_frame, 0u);
  EXPECT_EQ(rows[0].to_frame, 270u);
  EXPECT_NEAR((rows[0].T_from_to.matrix() - T.matrix()).norm(), 0.0, 1e-8);
  EXPECT_EQ(rows[0].feature_inliers, 25);
  EXPECT_EQ(rows[0].overlap, 0.8);
  EXPECT_EQ(rows[0].rmse_m, 0.004);
  EXPECT_TRUE(rows[0].accepted);
  EXPECT_EQ(rows[0].reason, "");
  EXPECT_EQ(rows[1].from_stamp_ns, 1'100'000'000LL);
  EXPECT_EQ(rows[1].to_stamp_ns, 24'066'666'667LL);
  EXPECT_EQ(rows[1].to_frame, 722u);
  EXPECT_EQ(rows[1].feature_inliers, 13);
  EXPECT_EQ(rows[1].overlap, -1.0);
  EXPECT_FALSE(rows[1].accepted);
  EXPECT_EQ(rows[1].reason, "features: too few inliers");
  // the quaternion (0, 0, 0, 2) is normalised to the identity rotation
  EXPECT_NEAR((rows[1].T_from_to.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  // a header alone is a back end that tried nothing
  EXPECT_TRUE(ParseLoopsCsv(kHeader, "R/loops.csv").empty());
}

TEST(LoopsCsv, MalformedFilesNameTheFileAndLine) {
  const std::string good = "0.1,0.9,3,27,0,0,0,0,0,0,1,20,0.5,0.01,accepted,";
  ASSERT_EQ(ParseLoopsCsv(kHeader + good + "\n", "R/loops.csv").size(), 1u);
  EXPECT_THAT(ErrorOf([] { ParseLoopsCsv("", "R/loops.csv"); }),
              HasSubstr("R/loops.csv: empty file"));
  // a header that is not the 16 columns of INTERFACE.md
  EXPECT_THAT(ErrorOf([] { ParseLoopsCsv("from_timestamp,to_timestamp\n", "R/loops.csv"); }),
              HasSubstr("R/loops.csv:1: expected the header"));
  // a row with the wrong number of fields
  EXPECT_THAT(ErrorOf([] { ParseLoopsCsv(kHeader + "0.1,0.9,3,27,0,0,0\n", "R/loops.csv"); }),
              HasSubstr("R/loops.csv:2: expected 16 comma-separated fields, got 7"));
  EXPECT_THAT(ErrorOf([&] { ParseLoopsCsv(kHeader + good + ",extra\n", "R/loops.csv"); }),
              HasSubstr("R/loops.csv:2: expected 16 comma-separated fields, got 17"));
  // numbers that do not parse, on the line they are on
  EXPECT_THAT(ErrorOf([&] {
                ParseLoopsCsv(
                    kHeader + good + "\n" + "0.1,0.9,3,27,0,zero,0,0,0,0,1,20,0.5,0.01,accepted,\n",
                    "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:3: ty \"zero\" is not a number"));
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "t0,0.9,3,27,0,0,0,0,0,0,1,20,0.5,0.01,accepted,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: from_timestamp \"t0\" is not a decimal number of seconds"));
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "0.1,0.9,-3,27,0,0,0,0,0,0,1,20,0.5,0.01,accepted,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: from_frame \"-3\""));
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "0.1,0.9,3,27,0,0,0,0,0,0,1,2.5,0.5,0.01,accepted,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: feature_inliers \"2.5\" is not an integer"));
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "0.1,0.9,3,27,0,0,0,0,0,0,1,20,,0.01,accepted,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: overlap \"\" is not a number"));
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "0.1,0.9,3,27,nan,0,0,0,0,0,1,20,0.5,0.01,accepted,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: tx \"nan\" is not finite"));
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "0.1,0.9,3,27,0,0,0,0,0,0,0,20,0.5,0.01,accepted,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: quaternion has zero length"));
  // a verdict other than accepted | rejected
  EXPECT_THAT(ErrorOf([] {
                ParseLoopsCsv(kHeader + "0.1,0.9,3,27,0,0,0,0,0,0,1,20,0.5,0.01,maybe,\n",
                              "R/loops.csv");
              }),
              HasSubstr("R/loops.csv:2: verdict \"maybe\" is not one of accepted, rejected"));
  EXPECT_THAT(ErrorOf([] { ReadLoopsCsv("/nonexistent/loops.csv"); }),
              HasSubstr("/nonexistent/loops.csv: no such file"));
}

TEST(LoopClosureCheckConfig, DefaultsAreValid) {
  EXPECT_EQ(LoopClosureCheckConfig{}.Validate(), std::nullopt);
}

TEST(LoopClosureCheckConfig, RejectsInvalid) {
  LoopClosureCheckConfig c;
  c.max_translation_error_m = 0;
  EXPECT_THAT(c.Validate().value_or(""),
              HasSubstr("LoopClosureCheckConfig::max_translation_error_m"));
  c = {};
  c.max_rotation_error_deg = -1;
  EXPECT_THAT(c.Validate().value_or(""),
              HasSubstr("LoopClosureCheckConfig::max_rotation_error_deg"));
  EXPECT_THROW(ComputeLoopClosureStats({}, TurningTruth(), {}, c), std::invalid_argument);
}

TEST(ComputeLoopClosureStats, CountsVerdictsAndFalseClosuresAgainstTheTruth) {
  const Trajectory truth = TurningTruth();
  const LoopClosureStats s =
      ComputeLoopClosureStats(ParseLoopsCsv(HandMadeLoops(truth), "loops.csv"), truth);
  EXPECT_EQ(s.accepted, 2);
  EXPECT_EQ(s.rejected, 1);
  ASSERT_TRUE(s.false_closures.has_value()) << s.message;
  EXPECT_EQ(*s.false_closures, 1);
  EXPECT_EQ(s.message, "");
  // the errors of the two accepted ones: 0 (9 printed decimals) and 15 cm
  ASSERT_EQ(s.translation_errors_m.size(), 2u);
  EXPECT_NEAR(s.translation_errors_m[0], 0.0, 1e-7);
  EXPECT_NEAR(s.translation_errors_m[1], 0.15, 1e-7);
  EXPECT_NEAR(s.rotation_errors_deg[0], 0.0, 1e-5);
  EXPECT_NEAR(s.rotation_errors_deg[1], 0.0, 1e-5);
}

TEST(ComputeLoopClosureStats, BoundsAreInMetresAndDegreesOnTheRelativePose) {
  const Trajectory truth = TurningTruth();
  // 9 cm and 4.5 deg off are true; 11 cm or 5.5 deg off are false
  const Pose T_true = TrueRelative(truth, 3, 16);
  const auto turned = [&](double deg) {
    return Pose(T_true * Eigen::AngleAxisd(deg * std::numbers::pi / 180.0,
                                           Eigen::Vector3d(1, -1, 0.5).normalized()));
  };
  const std::vector<LoopRow> rows = ParseLoopsCsv(
      kHeader + LoopLine(StampOf(3), StampOf(16), 0, 1, Shifted(T_true, 0.09), "accepted") +
          LoopLine(StampOf(3), StampOf(16), 0, 1, turned(4.5), "accepted") +
          LoopLine(StampOf(3), StampOf(16), 0, 1, Shifted(T_true, 0.11), "accepted") +
          LoopLine(StampOf(3), StampOf(16), 0, 1, turned(5.5), "accepted"),
      "loops.csv");
  const LoopClosureStats s = ComputeLoopClosureStats(rows, truth);
  ASSERT_TRUE(s.false_closures.has_value()) << s.message;
  EXPECT_EQ(*s.false_closures, 2);
  EXPECT_NEAR(s.rotation_errors_deg[1], 4.5, 1e-5);
  EXPECT_NEAR(s.rotation_errors_deg[3], 5.5, 1e-5);

  // the estimate of the older camera in the newer's (the inverse) is wrong
  const std::vector<LoopRow> inverted = ParseLoopsCsv(
      kHeader + LoopLine(StampOf(3), StampOf(16), 0, 1, T_true.inverse(), "accepted"), "loops.csv");
  EXPECT_EQ(ComputeLoopClosureStats(inverted, truth).false_closures, 1);
}

TEST(ComputeLoopClosureStats, MatchesTruthPosesWithinTheAteTolerance) {
  const Trajectory truth = TurningTruth();
  // keyframe stamps 15 ms after the truth's: within the ATE's 20 ms
  const std::vector<LoopRow> near = ParseLoopsCsv(kHeader + LoopLine(StampOf(2) + 15'000'000,
                                                                     StampOf(15) + 15'000'000,
                                                                     0,
                                                                     1,
                                                                     TrueRelative(truth, 2, 15),
                                                                     "accepted"),
                                                  "loops.csv");
  const LoopClosureStats s = ComputeLoopClosureStats(near, truth);
  ASSERT_TRUE(s.false_closures.has_value()) << s.message;
  EXPECT_EQ(*s.false_closures, 0);
  // 30 ms off: no truth pose for it, so false closures cannot be counted
  const std::vector<LoopRow> far = ParseLoopsCsv(
      kHeader +
          LoopLine(
              StampOf(2), StampOf(15) + 30'000'000, 0, 1, TrueRelative(truth, 2, 15), "accepted"),
      "loops.csv");
  const LoopClosureStats f = ComputeLoopClosureStats(far, truth);
  EXPECT_EQ(f.accepted, 1);
  EXPECT_FALSE(f.false_closures.has_value());
  EXPECT_THAT(f.message, HasSubstr("2.530000"));
  // a tolerance of 50 ms takes it
  AteConfig wide;
  wide.max_difference_s = 0.05;
  EXPECT_EQ(ComputeLoopClosureStats(far, truth, wide).false_closures, 0);
  // rejected closures need no truth
  const std::vector<LoopRow> rejected = ParseLoopsCsv(
      kHeader + LoopLine(StampOf(2), StampOf(15) + 30'000'000, 0, 1, Pose::Identity(), "rejected"),
      "loops.csv");
  EXPECT_EQ(ComputeLoopClosureStats(rejected, truth).false_closures, 0);
}

TEST(ComputeLoopClosureStats, FalseIsEmptyWithoutTruth) {
  const LoopClosureStats s = ComputeLoopClosureStats(
      ParseLoopsCsv(HandMadeLoops(TurningTruth()), "loops.csv"), Trajectory{});
  EXPECT_EQ(s.accepted, 2);
  EXPECT_EQ(s.rejected, 1);
  EXPECT_FALSE(s.false_closures.has_value());
  EXPECT_THAT(s.message, HasSubstr("no ground truth"));
  EXPECT_TRUE(s.translation_errors_m.empty());
}

// a dataset (groundtruth.txt only) and a result (trajectory.txt, frames.csv) of TurningTruth()
struct Folders {
  fs::path dataset;
  fs::path result;
};

Folders WriteFolders(const std::string& name) {
  const fs::path root = TempDir(name);
  Folders f{root / "dataset", root / "result"};
  fs::create_directories(f.dataset);
  fs::create_directories(f.result);
  const Trajectory truth = TurningTruth();
  io::WriteTumTrajectory((f.dataset / "groundtruth.txt").string(), truth);
  io::WriteTumTrajectory((f.result / "trajectory.txt").string(), truth);
  std::string frames = std::string(kFramesCsvHeader) + "\n";
  for (int i = 0; i < 20; ++i)
    frames += io::FormatNsAsSeconds(StampOf(i)) + ",accepted,0,1,1,1,1,0\n";
  io::WriteFileAtomic((f.result / "frames.csv").string(), frames);
  return f;
}

TEST(EvaluateFolders, LoopClosuresOfAHandMadeLoopsCsv) {
  const Folders f = WriteFolders("counts");
  io::WriteFileAtomic((f.result / "loops.csv").string(), HandMadeLoops(TurningTruth()));
  const Evaluation e = EvaluateFolders(f.dataset.string(), f.result.string());
  ASSERT_TRUE(e.loop_closures.has_value());
  const nlohmann::json j = nlohmann::json::parse(EvaluationToJson(e).dump());
  ASSERT_TRUE(j["loop_closures"].is_object());
  EXPECT_EQ(j["loop_closures"].size(), 3u);
  EXPECT_EQ(j["loop_closures"]["accepted"], 2);
  EXPECT_EQ(j["loop_closures"]["rejected"], 1);
  EXPECT_EQ(j["loop_closures"]["false"], 1);
  // the fields before it are untouched
  EXPECT_EQ(j["decisions"]["frames"], 20);
  EXPECT_EQ(j["ate"]["pairs"], 20);
}

TEST(EvaluateFolders, LoopClosuresAreNullWithoutLoopsCsv) {
  const Folders f = WriteFolders("no_loops");
  const Evaluation e = EvaluateFolders(f.dataset.string(), f.result.string());
  EXPECT_FALSE(e.loop_closures.has_value());
  const nlohmann::json j = nlohmann::json::parse(EvaluationToJson(e).dump());
  ASSERT_TRUE(j.contains("loop_closures"));
  EXPECT_TRUE(j["loop_closures"].is_null());
}

TEST(EvaluateFolders, FalseLoopClosuresAreNullWithoutTruthForThem) {
  // the truth ends before the closures' newer keyframes: a sequence without truth there
  const Folders f = WriteFolders("no_truth");
  Trajectory short_truth;
  const Trajectory truth = TurningTruth();
  for (size_t i = 0; i < 10; ++i) short_truth.Append(truth.stamps_ns[i], truth.T_parent_body[i]);
  io::WriteTumTrajectory((f.dataset / "groundtruth.txt").string(), short_truth);
  io::WriteFileAtomic((f.result / "loops.csv").string(), HandMadeLoops(truth));
  const nlohmann::json j = nlohmann::json::parse(
      EvaluationToJson(EvaluateFolders(f.dataset.string(), f.result.string())).dump());
  EXPECT_EQ(j["loop_closures"]["accepted"], 2);
  EXPECT_EQ(j["loop_closures"]["rejected"], 1);
  ASSERT_TRUE(j["loop_closures"].contains("false"));
  EXPECT_TRUE(j["loop_closures"]["false"].is_null());
}

TEST(EvaluateFolders, MalformedLoopsCsvIsNamed) {
  const Folders f = WriteFolders("malformed");
  io::WriteFileAtomic((f.result / "loops.csv").string(),
                      kHeader + "0.1,0.9,3,27,0,0,0,0,0,0,1,20,0.5,0.01,perhaps,\n");
  EXPECT_THAT(ErrorOf([&] { EvaluateFolders(f.dataset.string(), f.result.string()); }),
              HasSubstr((f.result / "loops.csv").string() + ":2: verdict \"perhaps\""));
}

}  // namespace
}  // namespace rgbdlab::eval
