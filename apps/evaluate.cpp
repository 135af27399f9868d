// rgbdlab evaluate: scores a result folder against a dataset folder and writes metrics.json.

#include "evaluation/evaluate/evaluate.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/io/file_io.hpp"
#include "core/io/output_folder.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "metrics file to write (default RESULT/metrics.json)"},
    {"--tau", "", true, false, "map score threshold tau [m] (default 0.05)"},
    {"--alignment", "", true, false, "ATE alignment: se3 (default), sim3 or none"},
    {"--map-frame",
     "",
     true,
     false,
     "frame of map.ply: auto (default), world, or map (moved by the ATE alignment)"},
    {"--max-truth-frames",
     "",
     true,
     false,
     "most truth frames used to mark the observed surface (default 120; every k-th)"},
    {"--spacing", "", true, false, "spacing of the samples on scene.ply [m] (default 0.01)"},
};

constexpr const char* kDescription =
    "Scores RESULT (trajectory.txt, map.ply, frames.csv) against DATASET and writes the\n"
    "metrics.json of INTERFACE.md: ate and rpe (delta 1 s) of trajectory.txt against\n"
    "groundtruth.txt; map precision, recall, F-score and accuracy at tau against scene.ply over\n"
    "the surface that the true camera observed (truth/depth of every k-th frame at its true\n"
    "pose); integrity = map recall; decision shares and time per frame from frames.csv. A map in\n"
    "the SLAM map frame (auto: trajectory.txt starts at the identity and groundtruth.txt does\n"
    "not, or RESULT/result.json says {\"map_frame\": \"map\"}) is moved into the world with the\n"
    "ATE alignment. Map points off the static surface and near a dynamic object's truth pixels\n"
    "count as ghost points. overlap: the share of each processed frame's truth-depth pixels\n"
    "that the previous processed frame also saw (true poses). RESULT/map_error.ply: the map\n"
    "points in the world frame with their distance to scene.ply (float x y z distance, at most\n"
    "200000 points). A dataset without scene.ply (a real TUM sequence) gets trajectory\n"
    "metrics only; the map fields and integrity are null, and without truth/ overlap is too.\n"
    "loop_closures (from RESULT/loops.csv, null without it): accepted and rejected rows, and\n"
    "false = accepted ones whose estimate is more than 10 cm or 5 deg from the relative pose of\n"
    "groundtruth.txt at the two keyframes' stamps (null when the truth has no pose there).\n"
    "Any value that cannot be computed is null.";

// "0.05 m" or "null" for the summary line
std::string Number(double value, const char* format) {
  if (!std::isfinite(value)) return "null";
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// the output rule for a file: -o is a new path or a metrics.json that evaluate wrote (a JSON
// object with "ate" and "rpe"), and lies neither in the dataset nor on the result's own files
void CheckMetricsOutput(const std::string& output,
                        const std::string& dataset,
                        const std::string& result) {
  namespace fs = std::filesystem;
  if (io::IsSameOrInside(output, dataset)) {
    throw std::invalid_argument("-o " + output + ": lies inside the input dataset " + dataset +
                                "; write metrics elsewhere");
  }
  if (io::IsSameOrInside(output, result) &&
      fs::path(output).lexically_normal().filename() != "metrics.json") {
    throw std::invalid_argument("-o " + output + ": lies inside the input result " + result +
                                ", where only metrics.json may be written");
  }
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  if (fs::is_directory(output, ec)) {
    throw std::invalid_argument("-o " + output + ": is a folder, expected a metrics file");
  }
  bool ours = false;
  try {
    const auto json = nlohmann::json::parse(io::ReadTextFile(output));
    ours = json.is_object() && json.contains("ate") && json.contains("rpe");
  } catch (const std::exception&) {
  }
  if (!ours) {
    throw std::invalid_argument("-o " + output +
                                ": exists and is not a metrics.json that evaluate wrote; "
                                "choose a new path or remove it");
  }
}

}  // namespace

int EvaluateMain(const CommandArgs& argv) {
  const std::string synopsis = "rgbdlab evaluate DATASET RESULT [-o METRICS.json] [--tau 0.05]";
  const auto args = ParseArgs(argv, kOptions, 2, 2);
  if (!args) {
    std::printf("%s", FormatHelp(synopsis, kDescription, kOptions).c_str());
    return 0;
  }
  const std::string& dataset = args->positionals[0];
  const std::string& result = args->positionals[1];
  const std::string output =
      args->Get("-o").value_or((std::filesystem::path(result) / "metrics.json").string());
  CheckMetricsOutput(output, dataset, result);

  eval::EvaluateConfig config;
  config.tau_m = args->GetDouble("--tau", config.tau_m);
  config.ate.alignment = args->Get("--alignment").value_or(config.ate.alignment);
  config.map_frame = args->Get("--map-frame").value_or(config.map_frame);
  config.max_truth_frames =
      args->GetCount("--max-truth-frames", config.max_truth_frames, 1, 100'000);
  config.sample_spacing_m = args->GetDouble("--spacing", config.sample_spacing_m);

  const eval::Evaluation evaluation = eval::EvaluateFolders(dataset, result, config);
  eval::WriteEvaluationFiles(
      output, (std::filesystem::path(result) / "map_error.ply").string(), evaluation);
  std::printf("evaluate: ATE rmse %s m (%d pairs), RPE %s m / %s deg, ",
              Number(evaluation.ate.error_m.rmse, "%.4f").c_str(),
              evaluation.ate.pairs(),
              Number(evaluation.rpe.trans_m.rmse, "%.4f").c_str(),
              Number(evaluation.rpe.rot_deg.rmse, "%.3f").c_str());
  if (evaluation.map) {
    std::printf("map P %s R %s F %s at %.3f m (%d points, %s frame); wrote %s\n",
                Number(evaluation.map->precision, "%.3f").c_str(),
                Number(evaluation.map->recall, "%.3f").c_str(),
                Number(evaluation.map->fscore, "%.3f").c_str(),
                config.tau_m,
                evaluation.map->points,
                evaluation.map_frame.c_str(),
                output.c_str());
  } else {
    std::printf("map not scored (%s); wrote %s\n", evaluation.map_message.c_str(), output.c_str());
  }
  return 0;
}

}  // namespace rgbdlab::apps
