// rgbdlab ate: absolute trajectory error as the TUM benchmark's evaluate_ate.py computes it, or
// with evo's conventions.

#include "evaluation/metrics/ate.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/metrics/metrics_json.hpp"

namespace rgbdlab::apps {

namespace {

const std::vector<OptionSpec> kAteOptions = {
    {"--preset",
     "",
     true,
     false,
     "tum (default: evaluate_ate.py) or evo (evo_ape --align: evo's association, 0.01 s)"},
    {"--max-diff",
     "",
     true,
     false,
     "max |t_gt - (t_est + offset)| of a pair [s] (tum 0.02 exclusive, evo 0.01 inclusive)"},
    {"--offset", "", true, false, "time offset added to the estimate's stamps [s] (0)"},
    {"--scale",
     "",
     false,
     false,
     "align with scale, Sim(3) (evaluate_ate_scale.py); default SE(3)"},
    {"--no-align", "", false, false, "compare positions as they are, without alignment"},
    {"--pose-relation",
     "",
     true,
     false,
     "trans (default: position error [m]) or rot (rotation angle error [deg], evo's angle_deg)"},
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
    "The text output is that of evaluate_ate.py --verbose.\n"
    "--preset evo follows evo_ape --align instead: each pose of the shorter trajectory takes the\n"
    "nearest stamp of the other (at most 0.01 s away, a pose may be taken twice), then the same\n"
    "alignment. --pose-relation rot reports the angle of R_gt^T R_align R_est of each pair in\n"
    "degrees (evo's APE --pose_relation angle_deg).";

Trajectory ReadTrajectory(const std::string& path, const std::string& format) {
  if (format == "tum") return io::ReadTumTrajectory(path);
  if (format == "kitti") return io::ReadKittiTrajectory(path);
  throw std::invalid_argument("--format '" + format + "': expected tum or kitti");
}

// the config of the command line: a preset, then the options that change it
eval::AteConfig AteConfigOf(const Args& args) {
  eval::AteConfig config = eval::AtePreset(args.Get("--preset").value_or("tum"));
  config.max_difference_s = args.GetDouble("--max-diff", config.max_difference_s);
  config.offset_s = args.GetDouble("--offset", config.offset_s);
  if (args.Has("--scale") && args.Has("--no-align")) {
    throw std::invalid_argument("--scale and --no-align exclude each other");
  }
  if (args.Has("--scale")) config.alignment = "sim3";
  if (args.Has("--no-align")) config.alignment = "none";
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  return config;
}

void PrintStats(const eval::ErrorStats& e, const char* name, const char* unit) {
  std::printf("compared_pose_pairs %d pairs\n", e.n);
  const std::pair<const char*, double> rows[] = {{"rmse", e.rmse},
                                                 {"mean", e.mean},
                                                 {"median", e.median},
                                                 {"std", e.std},
                                                 {"min", e.min},
                                                 {"max", e.max}};
  for (const auto& [key, value] : rows) std::printf("%s.%s %f %s\n", name, key, value, unit);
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
  const eval::AteConfig config = AteConfigOf(*args);
  const std::string relation = args->Get("--pose-relation").value_or("trans");
  if (relation != "trans" && relation != "rot") {
    throw std::invalid_argument("--pose-relation '" + relation + "': expected trans or rot");
  }
  const std::string format = args->Get("--format").value_or("tum");

  const Trajectory gt = ReadTrajectory(args->positionals[0], format);
  const Trajectory est = ReadTrajectory(args->positionals[1], format);
  const eval::AteResult ate = eval::ComputeAte(gt, est, config);
  if (!ate.ok()) throw std::runtime_error(ate.message);

  if (args->Has("--json")) {
    const nlohmann::json out = {
        {"ate", relation == "rot" ? eval::AteRotationToJson(ate) : eval::AteToJson(ate)}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  if (relation == "rot") {
    PrintStats(ate.rot_error_deg, "absolute_rotational_error", "deg");
  } else {
    PrintStats(ate.error_m, "absolute_translational_error", "m");
  }
  if (config.alignment == "sim3") std::printf("alignment_scale %f\n", ate.scale);
  return 0;
}

}  // namespace rgbdlab::apps
