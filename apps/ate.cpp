// rgbdlab ate: absolute trajectory error as the TUM benchmark's evaluate_ate.py computes it.

#include "evaluation/metrics/ate.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/metrics/metrics_json.hpp"

namespace rgbdlab::apps {

namespace {

const std::vector<OptionSpec> kAteOptions = {
    {"--max-diff",
     "",
     true,
     false,
     "max |t_gt - (t_est + offset)| of a pair, exclusive [s] (0.02)"},
    {"--offset", "", true, false, "time offset added to the estimate's stamps [s] (0)"},
    {"--scale",
     "",
     false,
     false,
     "align with scale, Sim(3) (evaluate_ate_scale.py); default SE(3)"},
    {"--no-align", "", false, false, "compare positions as they are, without alignment"},
    {"--format", "", true, false, "trajectory file format: tum (default) or kitti"},
    {"--json", "", false, false, "print {\"ate\": {...}} as in metrics.json"},
};

constexpr const char* kAteDescription =
    "Absolute trajectory error of ESTIMATE against GROUNDTRUTH, computed exactly as the TUM RGB-D\n"
    "benchmark's evaluate_ate.py: stamps are paired greedily by increasing difference (below\n"
    "--max-diff, each stamp used once), the matched estimate positions are aligned to the truth\n"
    "with Horn's closed form, and the translational errors of the aligned positions are reported\n"
    "in metres (std is the population std). TUM files hold 'timestamp tx ty tz qx qy qz qw' per\n"
    "line; KITTI files hold 12 numbers (3x4 [R|t]) per line and pose i is stamped i seconds.\n"
    "The text output is that of evaluate_ate.py --verbose.";

Trajectory ReadTrajectory(const std::string& path, const std::string& format) {
  if (format == "tum") return io::ReadTumTrajectory(path);
  if (format == "kitti") return io::ReadKittiTrajectory(path);
  throw std::invalid_argument("--format '" + format + "': expected tum or kitti");
}

}  // namespace

int AteMain(const CommandArgs& argv) {
  const auto args = ParseArgs(argv, kAteOptions, 2, 2);
  if (!args) {
    std::fputs(
        FormatHelp(
            "rgbdlab ate GROUNDTRUTH.txt ESTIMATE.txt [options]", kAteDescription, kAteOptions)
            .c_str(),
        stdout);
    return 0;
  }
  eval::AteConfig config;
  config.max_difference_s = args->GetDouble("--max-diff", config.max_difference_s);
  config.offset_s = args->GetDouble("--offset", config.offset_s);
  if (args->Has("--scale") && args->Has("--no-align")) {
    throw std::invalid_argument("--scale and --no-align exclude each other");
  }
  if (args->Has("--scale")) config.alignment = "sim3";
  if (args->Has("--no-align")) config.alignment = "none";
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const std::string format = args->Get("--format").value_or("tum");

  const Trajectory gt = ReadTrajectory(args->positionals[0], format);
  const Trajectory est = ReadTrajectory(args->positionals[1], format);
  const eval::AteResult ate = eval::ComputeAte(gt, est, config);
  if (!ate.ok()) throw std::runtime_error(ate.message);

  if (args->Has("--json")) {
    const nlohmann::json out = {{"ate", eval::AteToJson(ate)}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  const eval::ErrorStats& e = ate.error_m;
  std::printf("compared_pose_pairs %d pairs\n", e.n);
  std::printf("absolute_translational_error.rmse %f m\n", e.rmse);
  std::printf("absolute_translational_error.mean %f m\n", e.mean);
  std::printf("absolute_translational_error.median %f m\n", e.median);
  std::printf("absolute_translational_error.std %f m\n", e.std);
  std::printf("absolute_translational_error.min %f m\n", e.min);
  std::printf("absolute_translational_error.max %f m\n", e.max);
  if (config.alignment == "sim3") std::printf("alignment_scale %f\n", ate.scale);
  return 0;
}

}  // namespace rgbdlab::apps
