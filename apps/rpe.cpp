// rgbdlab rpe: relative pose error as the TUM benchmark's evaluate_rpe.py --fixed_delta, or with
// evo's pairing.

#include "evaluation/metrics/rpe.hpp"

#include <cmath>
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

const std::vector<OptionSpec> kRpeOptions = {
    {"--preset",
     "",
     true,
     false,
     "tum (default: evaluate_rpe.py) or evo (evo_rpe: 1 frame, evo's association and pairs)"},
    {"--delta", "", true, false, "distance between the two poses of a pair (default 1)"},
    {"--delta-unit",
     "",
     true,
     false,
     "unit of --delta: s (seconds; tum's default), f (estimate frames; evo's) or m (metres of "
     "the estimate's path)"},
    {"--max-diff",
     "",
     true,
     false,
     "evo: max stamp difference of an associated pose pair, inclusive [s] (0.01)"},
    {"--offset", "", true, false, "time offset added to the estimate's stamps [s] (0)"},
    {"--format", "", true, false, "trajectory file format: tum (default) or kitti"},
    {"--json", "", false, false, "print {\"rpe\": {...}} as in metrics.json"},
};

constexpr const char* kRpeDescription =
    "Relative pose error of ESTIMATE against GROUNDTRUTH, computed exactly as the TUM RGB-D\n"
    "benchmark's evaluate_rpe.py --fixed_delta: for each estimate pose i, j is the estimate pose\n"
    "closest to i + delta (pairs ending at the last pose are dropped, as in the script); both are\n"
    "matched to the nearest truth stamps, and a pair is dropped when a match is farther than "
    "twice\n"
    "the median truth interval. The error of a pair is E = (P_i^-1 P_j) (Q_i^-1 Q_j)^-1 with P "
    "the\n"
    "estimate and Q the truth; its translation is reported in metres and its rotation angle in\n"
    "degrees. Unlike the script, all pairs are used (no random subsampling above 10000 pairs).\n"
    "KITTI files are stamped one second per pose, so --delta 1 is one frame there.\n"
    "--delta-unit m pairs by the estimate's path length from its first pose.\n"
    "--preset evo follows evo_rpe instead: each pose of the shorter trajectory takes the nearest\n"
    "stamp of the other (at most --max-diff away), and consecutive pairs of these poses are\n"
    "taken every --delta frames, or (m) each at the first pose that has travelled --delta metres\n"
    "since the one before. Seconds are not one of evo's units.";

Trajectory ReadTrajectory(const std::string& path, const std::string& format) {
  if (format == "tum") return io::ReadTumTrajectory(path);
  if (format == "kitti") return io::ReadKittiTrajectory(path);
  throw std::invalid_argument("--format '" + format + "': expected tum or kitti");
}

// the options by their command-line names, before the config's own check
void CheckOptions(const Args& args, const eval::RpeConfig& config) {
  if (config.delta_unit != "s" && config.delta_unit != "f" && config.delta_unit != "m") {
    throw std::invalid_argument("--delta-unit " + config.delta_unit +
                                ": expected s (seconds), f (frames) or m (metres)");
  }
  if (config.pairing == "evo" && config.delta_unit == "s") {
    throw std::invalid_argument("--delta-unit s: evo pairs poses by frames (f) or metres (m)");
  }
  const std::string delta = args.Get("--delta").value_or("1");
  if (!(config.delta > 0.0) || !std::isfinite(config.delta)) {
    throw std::invalid_argument("--delta " + delta + ": expected a number > 0");
  }
  if (config.delta_unit == "f" && config.delta != std::floor(config.delta)) {
    throw std::invalid_argument("--delta " + delta +
                                ": with --delta-unit f expected a whole number of frames");
  }
  if (!(config.max_difference_s > 0.0) || !std::isfinite(config.max_difference_s)) {
    throw std::invalid_argument("--max-diff " + *args.Get("--max-diff") +
                                ": expected a number > 0");
  }
}

}  // namespace

int RpeMain(const CommandArgs& argv) {
  const auto args = ParseArgs(argv, kRpeOptions, 2, 2);
  if (!args) {
    std::fputs(
        FormatHelp(
            "rgbdlab rpe GROUNDTRUTH.txt ESTIMATE.txt [options]", kRpeDescription, kRpeOptions)
            .c_str(),
        stdout);
    return 0;
  }
  eval::RpeConfig config = eval::RpePreset(args->Get("--preset").value_or("tum"));
  config.delta = args->GetDouble("--delta", config.delta);
  config.delta_unit = args->Get("--delta-unit").value_or(config.delta_unit);
  config.offset_s = args->GetDouble("--offset", config.offset_s);
  config.max_difference_s = args->GetDouble("--max-diff", config.max_difference_s);
  CheckOptions(*args, config);
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const std::string format = args->Get("--format").value_or("tum");

  const Trajectory gt = ReadTrajectory(args->positionals[0], format);
  const Trajectory est = ReadTrajectory(args->positionals[1], format);
  const eval::RpeResult rpe = eval::ComputeRpe(gt, est, config);
  if (!rpe.ok()) throw std::runtime_error(rpe.message);

  if (args->Has("--json")) {
    const nlohmann::json out = {{"rpe", eval::RpeToJson(rpe, config)}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  const eval::ErrorStats& t = rpe.trans_m;
  const eval::ErrorStats& r = rpe.rot_deg;
  std::printf("compared_pose_pairs %d pairs\n", t.n);
  std::printf("translational_error.rmse %f m\n", t.rmse);
  std::printf("translational_error.mean %f m\n", t.mean);
  std::printf("translational_error.median %f m\n", t.median);
  std::printf("translational_error.std %f m\n", t.std);
  std::printf("translational_error.min %f m\n", t.min);
  std::printf("translational_error.max %f m\n", t.max);
  std::printf("rotational_error.rmse %f deg\n", r.rmse);
  std::printf("rotational_error.mean %f deg\n", r.mean);
  std::printf("rotational_error.median %f deg\n", r.median);
  std::printf("rotational_error.std %f deg\n", r.std);
  std::printf("rotational_error.min %f deg\n", r.min);
  std::printf("rotational_error.max %f deg\n", r.max);
  return 0;
}

}  // namespace rgbdlab::apps
