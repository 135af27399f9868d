// Command-level tests of `rgbdlab ate` and `rgbdlab rpe`: the subcommand functions are linked in
// directly, their stdout captured; errors surface as the exceptions that main() prints as one line.

#include <cstdio>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "core/io/file_io.hpp"
#include "tests/evaluation/eval_ref.hpp"

namespace rgbdlab::apps {
namespace {

using ::testing::HasSubstr;

std::string TempFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "rgbdlab_trajectory_commands_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  io::WriteFileAtomic(path, text);
  return path;
}

// runs a subcommand and returns what it printed on stdout
std::string RunCommand(int (*command)(const CommandArgs&),
                       const CommandArgs& args,
                       int* rc = nullptr) {
  ::testing::internal::CaptureStdout();
  int code = -1;
  try {
    code = command(args);
  } catch (...) {
    std::fflush(stdout);
    ::testing::internal::GetCapturedStdout();
    throw;
  }
  std::fflush(stdout);
  if (rc != nullptr) *rc = code;
  return ::testing::internal::GetCapturedStdout();
}

// the message of the exception a command throws, or "" when it throws none
std::string ErrorOf(int (*command)(const CommandArgs&), const CommandArgs& args) {
  try {
    RunCommand(command, args);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

const std::string kGood =
    "# timestamp tx ty tz qx qy qz qw\n"
    "1.0 0 0 0 0 0 0 1\n"
    "1.1 1 0 0 0 0 0 1\n"
    "1.2 1 1 0 0 0 0 1\n"
    "1.3 0 1 1 0 0 0 1\n";

TEST(AteCommand, HelpExplainsOptions) {
  int rc = -1;
  const std::string help = RunCommand(AteMain, {"--help"}, &rc);
  EXPECT_EQ(rc, 0);
  for (const char* word : {"usage: rgbdlab ate",
                           "--max-diff",
                           "--offset",
                           "--scale",
                           "--format",
                           "--json",
                           "evaluate_ate.py"}) {
    EXPECT_THAT(help, HasSubstr(word));
  }
  EXPECT_THAT(RunCommand(RpeMain, {"-h"}), HasSubstr("--delta-unit"));
}

TEST(AteCommand, IdenticalFilesGiveZero) {
  const std::string path = TempFile("good.txt", kGood);
  const std::string text = RunCommand(AteMain, {path, path});
  EXPECT_THAT(text, HasSubstr("compared_pose_pairs 4 pairs\n"));
  EXPECT_THAT(text, HasSubstr("absolute_translational_error.rmse 0.000000 m\n"));
  const auto json = nlohmann::json::parse(RunCommand(AteMain, {path, path, "--json", "--scale"}));
  EXPECT_EQ(json["ate"]["pairs"], 4);
  EXPECT_EQ(json["ate"]["alignment"], "sim3");
  EXPECT_NEAR(json["ate"]["rmse_m"].template get<double>(), 0.0, 1e-9);
}

TEST(AteCommand, MalformedFilesAreOneLineErrorsNamingFileAndLine) {
  const std::string good = TempFile("good.txt", kGood);
  const std::string seven = TempFile("seven.txt", "1.0 0 0 0 0 0 1\n");
  const std::string nan = TempFile("nan.txt", "1.0 0 0 0 0 0 0 1\n1.1 nan 0 0 0 0 0 1\n");
  const std::string unsorted = TempFile("unsorted.txt", "1.1 0 0 0 0 0 0 1\n1.0 0 0 0 0 0 0 1\n");
  const std::string empty = TempFile("empty.txt", "# nothing here\n");
  for (int (*command)(const CommandArgs&) : {AteMain, RpeMain}) {
    EXPECT_THAT(ErrorOf(command, {good, seven}), HasSubstr(seven + ":1: expected 8 columns"));
    EXPECT_THAT(ErrorOf(command, {nan, good}), HasSubstr(nan + ":2: non-finite"));
    EXPECT_THAT(ErrorOf(command, {good, unsorted}), HasSubstr(unsorted + ":2: timestamps"));
    EXPECT_THAT(ErrorOf(command, {empty, good}), HasSubstr(empty + ": no poses"));
    EXPECT_THAT(ErrorOf(command, {good, good + ".missing"}), HasSubstr(good + ".missing"));
    for (const std::string& message :
         {ErrorOf(command, {good, seven}), ErrorOf(command, {nan, good})}) {
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

TEST(AteCommand, BadArgumentsAreErrors) {
  const std::string good = TempFile("good.txt", kGood);
  EXPECT_THAT(ErrorOf(AteMain, {good}), HasSubstr("positional"));
  EXPECT_THAT(ErrorOf(AteMain, {good, good, "--bogus"}), HasSubstr("--bogus"));
  EXPECT_THAT(ErrorOf(AteMain, {good, good, "--max-diff", "x"}), HasSubstr("--max-diff"));
  EXPECT_THAT(ErrorOf(AteMain, {good, good, "--max-diff", "-1"}), HasSubstr("max_difference_s"));
  EXPECT_THAT(ErrorOf(AteMain, {good, good, "--format", "euroc"}), HasSubstr("--format"));
  EXPECT_THAT(ErrorOf(RpeMain, {good, good, "--delta-unit", "m"}), HasSubstr("delta_unit"));
}

TEST(AteCommand, NoOverlapIsAnError) {
  const std::string good = TempFile("good.txt", kGood);
  const std::string later = TempFile("later.txt", "5.0 0 0 0 0 0 0 1\n6.0 0 0 0 0 0 0 1\n");
  EXPECT_THAT(ErrorOf(AteMain, {good, later}), HasSubstr("pose pairs"));
  EXPECT_THAT(ErrorOf(RpeMain, {good, later}), HasSubstr("overlap"));
}

TEST(AteCommand, Fr2DeskPrintsTheScriptsLines) {
  RGBDLAB_REQUIRE_EVAL_REF(dir);
  const std::string gt = dir + "/tum/fr2_desk_groundtruth.txt";
  const std::string est = dir + "/tum/fr2_desk_ORB.txt";
  EXPECT_EQ(RunCommand(AteMain, {gt, est}),
            "compared_pose_pairs 2223 pairs\n"
            "absolute_translational_error.rmse 0.008144 m\n"
            "absolute_translational_error.mean 0.007514 m\n"
            "absolute_translational_error.median 0.007432 m\n"
            "absolute_translational_error.std 0.003140 m\n"
            "absolute_translational_error.min 0.000332 m\n"
            "absolute_translational_error.max 0.024329 m\n");
  EXPECT_THAT(RunCommand(AteMain, {gt, est, "--scale"}),
              HasSubstr("absolute_translational_error.rmse 0.006186 m\n"));
  EXPECT_THAT(RunCommand(AteMain, {gt, est, "--scale"}), HasSubstr("alignment_scale 0.997002\n"));
  const auto json = nlohmann::json::parse(RunCommand(AteMain, {gt, est, "--json"}));
  EXPECT_EQ(json["ate"]["pairs"], 2223);
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["ate"]["rmse_m"], 0.008144, 6));
}

TEST(RpeCommand, Fr2DeskPrintsTheScriptsLines) {
  RGBDLAB_REQUIRE_EVAL_REF(dir);
  const std::string gt = dir + "/tum/fr2_desk_groundtruth.txt";
  const std::string est = dir + "/tum/fr2_desk_ORB.txt";
  EXPECT_EQ(RunCommand(RpeMain, {gt, est}),
            "compared_pose_pairs 1998 pairs\n"
            "translational_error.rmse 0.007161 m\n"
            "translational_error.mean 0.006502 m\n"
            "translational_error.median 0.006218 m\n"
            "translational_error.std 0.003001 m\n"
            "translational_error.min 0.000167 m\n"
            "translational_error.max 0.021224 m\n"
            "rotational_error.rmse 0.455005 deg\n"
            "rotational_error.mean 0.401638 deg\n"
            "rotational_error.median 0.365846 deg\n"
            "rotational_error.std 0.213814 deg\n"
            "rotational_error.min 0.008244 deg\n"
            "rotational_error.max 1.732641 deg\n");
  const auto json = nlohmann::json::parse(
      RunCommand(RpeMain, {gt, est, "--delta", "1", "--delta-unit", "f", "--json"}));
  EXPECT_EQ(json["rpe"]["pairs"], 2060);
  EXPECT_EQ(json["rpe"]["unit"], "f");
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["rpe"]["trans_rmse_m"], 0.003381, 6));
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["rpe"]["rot_rmse_deg"], 0.266378, 6));
}

TEST(AteCommand, Kitti00MatchesEvoApe) {
  RGBDLAB_REQUIRE_EVAL_REF(dir);
  const std::string gt = dir + "/kitti/KITTI_00_gt.txt";
  const std::string est = dir + "/kitti/KITTI_00_ORB.txt";
  const std::string text = RunCommand(AteMain, {gt, est, "--format", "kitti"});
  EXPECT_THAT(text, HasSubstr("compared_pose_pairs 4541 pairs\n"));
  EXPECT_THAT(text, HasSubstr("absolute_translational_error.rmse 1.303450 m\n"));
  EXPECT_THAT(RunCommand(AteMain, {gt, est, "--format", "kitti", "--no-align"}),
              HasSubstr("absolute_translational_error.rmse 7.790289 m\n"));
  // a KITTI file read as TUM is a clear error
  EXPECT_THAT(ErrorOf(AteMain, {gt, est}), HasSubstr(gt + ":1: expected 8 columns"));
}

}  // namespace
}  // namespace rgbdlab::apps
