// Command-level tests of `rgbdlab ate` and `rgbdlab rpe` through the real binary: their stdout
// captured; errors are the one line that main() prints on stderr, with a non-zero exit code.

#include <array>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "tests/testing/eval_ref.hpp"

namespace rgbdlab::eval {
namespace {

using CommandArgs = std::vector<std::string>;

using ::testing::HasSubstr;

std::string TempFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "rgbdlab_trajectory_commands_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  io::WriteFileAtomic(path, text);
  return path;
}

// `rgbdlab ate` or `rgbdlab rpe`
using Command = const char*;
constexpr Command kAte = "ate";
constexpr Command kRpe = "rpe";

// runs `rgbdlab COMMAND ARGS` with the shell's redirection `redirect`; returns what it printed
std::string Run(Command command, const CommandArgs& args, const char* redirect, int* rc) {
  std::string line = std::string(RGBDLAB_BINARY) + " " + command;
  for (const std::string& arg : args) line += " '" + arg + "'";
  line += redirect;
  FILE* pipe = popen(line.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed: " + line);
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = pclose(pipe);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

// runs a subcommand and returns what it printed on stdout
std::string RunCommand(Command command, const CommandArgs& args, int* rc = nullptr) {
  int code = -1;
  std::string output = Run(command, args, " 2>/dev/null", &code);
  if (rc != nullptr) *rc = code;
  return output;
}

// the message of the error a command exits with (the line main() prints on stderr, without its
// "rgbdlab ate: error: " prefix and final newline), or "" when it succeeds
std::string ErrorOf(Command command, const CommandArgs& args) {
  int code = -1;
  std::string output = Run(command, args, " 2>&1 >/dev/null", &code);
  if (code == 0) return "";
  const std::string prefix = std::string("rgbdlab ") + command + ": error: ";
  if (output.rfind(prefix, 0) == 0) output.erase(0, prefix.size());
  if (!output.empty() && output.back() == '\n') output.pop_back();
  return output;
}

const std::string kGood =
    "# timestamp tx ty tz qx qy qz qw\n"
    "1.0 0 0 0 0 0 0 1\n"
    "1.1 1 0 0 0 0 0 1\n"
    "1.2 1 1 0 0 0 0 1\n"
    "1.3 0 1 1 0 0 0 1\n";

TEST(AteCommand, HelpExplainsOptions) {
  int rc = -1;
  const std::string help = RunCommand(kAte, {"--help"}, &rc);
  EXPECT_EQ(rc, 0);
  for (const char* word : {"usage: rgbdlab ate",
                           "--max-diff",
                           "--offset",
                           "--scale",
                           "--format",
                           "--json",
                           "--preset",
                           "--pose-relation",
                           "evo_ape",
                           "evaluate_ate.py"}) {
    EXPECT_THAT(help, HasSubstr(word));
  }
  EXPECT_THAT(RunCommand(kRpe, {"-h"}), HasSubstr("--delta-unit"));
}

TEST(AteCommand, IdenticalFilesGiveZero) {
  const std::string path = TempFile("good.txt", kGood);
  const std::string text = RunCommand(kAte, {path, path});
  EXPECT_THAT(text, HasSubstr("compared_pose_pairs 4 pairs\n"));
  EXPECT_THAT(text, HasSubstr("absolute_translational_error.rmse 0.000000 m\n"));
  const auto json = nlohmann::json::parse(RunCommand(kAte, {path, path, "--json", "--scale"}));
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
  for (Command command : {kAte, kRpe}) {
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
  EXPECT_THAT(ErrorOf(kAte, {good}), HasSubstr("positional"));
  EXPECT_THAT(ErrorOf(kAte, {good, good, "--bogus"}), HasSubstr("--bogus"));
  EXPECT_THAT(ErrorOf(kAte, {good, good, "--max-diff", "x"}), HasSubstr("--max-diff"));
  EXPECT_THAT(ErrorOf(kAte, {good, good, "--max-diff", "-1"}), HasSubstr("max_difference_s"));
  EXPECT_THAT(ErrorOf(kAte, {good, good, "--format", "euroc"}), HasSubstr("--format"));
  EXPECT_THAT(ErrorOf(kRpe, {good, good, "--delta-unit", "km"}),
              HasSubstr("--delta-unit km: expected s"));
  EXPECT_THAT(ErrorOf(kAte, {good, good, "--preset", "rpg"}), HasSubstr("preset 'rpg'"));
  EXPECT_THAT(ErrorOf(kAte, {good, good, "--pose-relation", "full"}),
              HasSubstr("--pose-relation 'full'"));
  EXPECT_THAT(ErrorOf(kRpe, {good, good, "--preset", "evo", "--delta-unit", "s"}),
              HasSubstr("--delta-unit s: evo"));
  EXPECT_THAT(ErrorOf(kRpe, {good, good, "--preset", "evo", "--max-diff", "0"}),
              HasSubstr("--max-diff 0"));
}

TEST(AteCommand, NoOverlapIsAnError) {
  const std::string good = TempFile("good.txt", kGood);
  const std::string later = TempFile("later.txt", "5.0 0 0 0 0 0 0 1\n6.0 0 0 0 0 0 0 1\n");
  EXPECT_THAT(ErrorOf(kAte, {good, later}), HasSubstr("pose pairs"));
  EXPECT_THAT(ErrorOf(kRpe, {good, later}), HasSubstr("overlap"));
}

TEST(AteCommand, Fr2DeskPrintsTheScriptsLines) {
  const std::string dir = testing::EvalRefDir();
  const std::string gt = dir + "/tum/fr2_desk_groundtruth.txt";
  const std::string est = dir + "/tum/fr2_desk_ORB.txt";
  EXPECT_EQ(RunCommand(kAte, {gt, est}),
            "compared_pose_pairs 2223 pairs\n"
            "absolute_translational_error.rmse 0.008144 m\n"
            "absolute_translational_error.mean 0.007514 m\n"
            "absolute_translational_error.median 0.007432 m\n"
            "absolute_translational_error.std 0.003140 m\n"
            "absolute_translational_error.min 0.000332 m\n"
            "absolute_translational_error.max 0.024329 m\n");
  EXPECT_THAT(RunCommand(kAte, {gt, est, "--scale"}),
              HasSubstr("absolute_translational_error.rmse 0.006186 m\n"));
  EXPECT_THAT(RunCommand(kAte, {gt, est, "--scale"}), HasSubstr("alignment_scale 0.997002\n"));
  const auto json = nlohmann::json::parse(RunCommand(kAte, {gt, est, "--json"}));
  EXPECT_EQ(json["ate"]["pairs"], 2223);
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["ate"]["rmse_m"], 0.008144, 6));
}

TEST(RpeCommand, Fr2DeskPrintsTheScriptsLines) {
  const std::string dir = testing::EvalRefDir();
  const std::string gt = dir + "/tum/fr2_desk_groundtruth.txt";
  const std::string est = dir + "/tum/fr2_desk_ORB.txt";
  EXPECT_EQ(RunCommand(kRpe, {gt, est}),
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
      RunCommand(kRpe, {gt, est, "--delta", "1", "--delta-unit", "f", "--json"}));
  EXPECT_EQ(json["rpe"]["pairs"], 2060);
  EXPECT_EQ(json["rpe"]["unit"], "f");
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["rpe"]["trans_rmse_m"], 0.003381, 6));
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["rpe"]["rot_rmse_deg"], 0.266378, 6));
}

TEST(AteCommand, Fr2DeskEvoPresetPrintsEvosNumbers) {
  const std::string dir = testing::EvalRefDir();
  const std::string gt = dir + "/tum/fr2_desk_groundtruth.txt";
  const std::string est = dir + "/tum/fr2_desk_ORB.txt";
  const std::string ate = RunCommand(kAte, {gt, est, "--preset", "evo"});
  EXPECT_THAT(ate, HasSubstr("compared_pose_pairs 2174 pairs\n"));
  EXPECT_THAT(ate, HasSubstr("absolute_translational_error.rmse 0.008119 m\n"));
  const std::string rot = RunCommand(kAte, {gt, est, "--preset", "evo", "--pose-relation", "rot"});
  EXPECT_THAT(rot, HasSubstr("absolute_rotational_error.rmse 0.989036 deg\n"));
  EXPECT_THAT(rot, HasSubstr("absolute_rotational_error.max 2.024871 deg\n"));
  const auto json = nlohmann::json::parse(
      RunCommand(kAte, {gt, est, "--preset", "evo", "--pose-relation", "rot", "--json"}));
  EXPECT_EQ(json["ate"]["pairs"], 2174);
  EXPECT_EQ(json["ate"]["pose_relation"], "rot");
  EXPECT_TRUE(eval::testing::MatchesPrinted(json["ate"]["rmse_deg"], 0.989036, 6));
  // the TUM default is untouched by the options' existence
  EXPECT_THAT(RunCommand(kAte, {gt, est, "--preset", "tum"}),
              HasSubstr("compared_pose_pairs 2223 pairs\n"));

  const std::string rpe = RunCommand(kRpe, {gt, est, "--preset", "evo"});
  EXPECT_THAT(rpe, HasSubstr("compared_pose_pairs 2173 pairs\n"));
  EXPECT_THAT(rpe, HasSubstr("translational_error.rmse 0.003490 m\n"));
  EXPECT_THAT(rpe, HasSubstr("rotational_error.rmse 0.280519 deg\n"));
}

TEST(RpeCommand, Kitti00TenMetresMatchesEvoRpe) {
  const std::string kitti = testing::SharedKittiDir();
  if (kitti.empty())
    GTEST_SKIP() << "no ../shared/eval_ref/kitti (not in the repository: CC BY-NC-SA)";
  const std::string gt = kitti + "/KITTI_00_gt.txt";
  const std::string est = kitti + "/KITTI_00_ORB.txt";
  const std::string text = RunCommand(
      kRpe,
      {gt, est, "--format", "kitti", "--preset", "evo", "--delta", "10", "--delta-unit", "m"});
  EXPECT_THAT(text, HasSubstr("compared_pose_pairs 353 pairs\n"));
  EXPECT_THAT(text, HasSubstr("translational_error.rmse 0.226261 m\n"));
}

// `line` as the scripts print it: "NAME VALUE UNIT" with VALUE in "%f"
std::string PrintedLine(const std::string& name, double value, const std::string& unit) {
  char number[64];
  std::snprintf(number, sizeof(number), "%f", value);
  return name + " " + number + " " + unit + "\n";
}

TEST(AteCommand, KittiFilesOfTheEvoPairsMatchEvoApe) {
  // the fr2/desk pairs that evo associates (t_max_diff 0.01 s) as KITTI files, paired by index
  const std::string dir = testing::EvalRefDir();
  const auto [gt_matched, est_matched] =
      testing::AssociateLikeEvo(io::ReadTumTrajectory(dir + "/tum/fr2_desk_groundtruth.txt"),
                                io::ReadTumTrajectory(dir + "/tum/fr2_desk_ORB.txt"),
                                0.01);
  const std::string gt = TempFile("gt_kitti.txt", testing::KittiText(gt_matched));
  const std::string est = TempFile("est_kitti.txt", testing::KittiText(est_matched));
  const nlohmann::json expected = testing::LoadFr2DeskExpected();
  const nlohmann::json& se3 = expected["evo_t_max_diff_0.01_ape_align_se3"];
  const std::string text = RunCommand(kAte, {gt, est, "--format", "kitti"});
  EXPECT_THAT(text,
              HasSubstr("compared_pose_pairs " + std::to_string(se3["n"].get<int>()) + " pairs\n"));
  EXPECT_THAT(text, HasSubstr(PrintedLine("absolute_translational_error.rmse", se3["rmse"], "m")));
  EXPECT_THAT(RunCommand(kAte, {gt, est, "--format", "kitti", "--no-align"}),
              HasSubstr(PrintedLine("absolute_translational_error.rmse",
                                    expected["evo_t_max_diff_0.01_ape_not_aligned"]["rmse"],
                                    "m")));
  // a KITTI file read as TUM is a clear error
  EXPECT_THAT(ErrorOf(kAte, {gt, est}), HasSubstr(gt + ":1: expected 8 columns"));
}

}  // namespace
}  // namespace rgbdlab::eval
