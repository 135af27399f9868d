// rgbdlab run: simulate + slam + evaluate in one process. Simulated frames stream straight into
// the pipeline while the dataset folder is written beside the result.

#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/dataset_export.hpp"
#include "apps/progress.hpp"
#include "apps/result_folder.hpp"
#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "evaluation/evaluate/evaluate.hpp"
#include "sim/simulator.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::apps {
namespace {

namespace fs = std::filesystem;

const std::vector<OptionSpec> kOptions = {
    {"-c", "--config", true, false, "pipeline config (required), e.g. slam/configs/3dlm_icp.yaml"},
    {"-o", "--output", true, false, "run folder to write (required): dataset/ and result/"},
    {"--realtime",
     "",
     false,
     false,
     "replay the sensor clock: frames that arrive while the pipeline is busy are dropped"},
    {"--slowdown",
     "",
     true,
     false,
     "multiply each measured frame time by K (default 1): emulates a slower computer"},
    {"--frames", "", true, false, "number of frames to keep (default: the scenario's / rig's)"},
    {"--seed", "", true, false, "seed of every random draw (default: the scenario's)"},
    {"--set", "", true, true, "override a scenario key, e.g. --set rig.turntable.rate_dps=30"},
    {"--pipeline-set",
     "",
     true,
     true,
     "override a pipeline key, e.g. --pipeline-set rgbd_icp.icp.max_iterations=50"},
    {"--threads", "", true, false, "ray-casting threads (default: all cores; output is identical)"},
    {"--tau", "", true, false, "map score threshold tau [m] (default 0.05)"},
};

constexpr const char* kDescription =
    "Runs the scenario (as `rgbdlab simulate`), feeds every simulated frame straight to the\n"
    "pipeline (as `rgbdlab slam`, without re-reading images) and scores the result (as\n"
    "`rgbdlab evaluate`). Writes RUN/ (each part replaced only on success):\n"
    "  dataset/   the dataset folder of INTERFACE.md, as `rgbdlab simulate` writes it\n"
    "  result/    trajectory.txt, map.ply, frames.csv, pipeline.yaml and metrics.json, the one\n"
    "             place a run's metrics live, and map_error.ply (map points, world frame, with\n"
    "             their distance to the true surface)\n"
    "  run.json   how the run was made: scenario, pipeline, overrides, realtime, slowdown\n"
    "Without --realtime every frame is processed and the run is deterministic: the same\n"
    "trajectory.txt, map.ply and frames.csv bytes, except the time_ms column. With --realtime\n"
    "the sensor clock is replayed in virtual time (nothing sleeps): frame i arrives at its\n"
    "stamp; the pipeline is busy from a frame's arrival for its time_ms; a frame that arrives\n"
    "while it is busy is not processed and is recorded as `dropped` in frames.csv. --slowdown K\n"
    "multiplies every measured time by K before that rule is applied, and frames.csv and the\n"
    "timing metrics report the multiplied times (the emulated computer's).";

// the frames.csv row of a frame that arrived while the pipeline was busy
slam::FrameStats DroppedFrame(const SensorFrame& frame) {
  slam::FrameStats stats;
  stats.index = frame.index;
  stats.stamp_ns = frame.stamp_ns;
  stats.decision = slam::FrameDecision::kDropped;
  return stats;
}

nlohmann::ordered_json RunJson(const std::string& scenario_path,
                               const std::string& config_path,
                               const Args& args,
                               bool realtime,
                               double slowdown,
                               long frames,
                               double wall_s) {
  nlohmann::ordered_json j;
  j["rgbdlab_version"] = RGBDLAB_VERSION;
  j["scenario"] = scenario_path;
  j["pipeline"] = config_path;
  j["scenario_overrides"] = args.GetAll("--set");
  j["pipeline_overrides"] = args.GetAll("--pipeline-set");
  j["realtime"] = realtime;
  j["slowdown"] = slowdown;
  j["frames"] = frames;
  j["wall_s"] = wall_s;
  return j;
}

}  // namespace

int RunMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab run SCENARIO.yaml -c PIPELINE.yaml -o RUN [--realtime] [--slowdown K] "
      "[--set k=v]... [--pipeline-set k=v]...";
  const auto args = ParseArgs(argv, kOptions, 1, 1);
  if (!args) {
    std::printf("%s", FormatHelp(synopsis, kDescription, kOptions).c_str());
    return 0;
  }
  const auto config_path = args->Get("-c");
  if (!config_path) throw std::invalid_argument("-c PIPELINE.yaml is required (see --help)");
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o RUN is required (see --help)");
  const bool realtime = args->Has("--realtime");
  const double slowdown = args->GetDouble("--slowdown", 1.0);
  if (!(slowdown > 0.0)) {
    throw std::invalid_argument("--slowdown " + *args->Get("--slowdown") + ": expected K > 0");
  }
  eval::EvaluateConfig evaluate_config;
  evaluate_config.tau_m = args->GetDouble("--tau", evaluate_config.tau_m);
  if (const auto error = evaluate_config.Validate()) throw std::invalid_argument(*error);

  // load both configs with their overrides before anything runs
  std::vector<std::string> overrides = args->GetAll("--set");
  if (args->Has("--frames")) overrides.push_back("frames=" + *args->Get("--frames"));
  if (args->Has("--seed")) overrides.push_back("seed=" + *args->Get("--seed"));
  const std::string scenario_path = args->positionals[0];
  const sim::ScenarioConfig scenario = sim::LoadScenario(scenario_path, overrides);
  const auto config = LoadYaml<slam::PipelineConfig>(*config_path, args->GetAll("--pipeline-set"));
  slam::Pipeline pipeline(config);
  sim::Simulator simulator(scenario, static_cast<int>(args->GetInt("--threads", 0)));

  // the run folder: dataset/ and result/ are staged beside their final place
  std::error_code ec;
  fs::create_directories(*output, ec);
  if (ec) throw std::runtime_error(*output + ": cannot create folder: " + ec.message());
  const std::string dataset_dir = (fs::path(*output) / "dataset").string();
  SimulatedDatasetWriter dataset(dataset_dir, simulator, 4);
  StagedFolder result((fs::path(*output) / "result").string());

  // run: each frame goes to the dataset and, unless it arrives while the pipeline is busy, to
  // the pipeline
  Progress progress("run: frames", simulator.expected_frames());
  std::vector<slam::FrameStats> frames;
  std::optional<TimestampNs> busy_until_ns;
  while (auto frame = simulator.Next()) {
    dataset.Write(*frame);
    const TimestampNs arrival_ns = frame->sensors.stamp_ns;
    if (realtime && busy_until_ns && arrival_ns < *busy_until_ns) {
      frames.push_back(DroppedFrame(frame->sensors));
    } else {
      slam::FrameStats stats = pipeline.Process(frame->sensors);
      stats.time_ms *= slowdown;
      busy_until_ns = arrival_ns + static_cast<TimestampNs>(stats.time_ms * 1e6);
      frames.push_back(stats);
    }
    progress.Update(static_cast<long>(frames.size()));
  }
  progress.Finish();
  dataset.Finish(scenario_path, progress.elapsed_s());

  // the result folder, then its metrics, then both move into place
  const slam::Estimate estimate = pipeline.Finish();
  WriteResultFiles(result, estimate, frames, config, *config_path);
  const eval::Evaluation evaluation =
      eval::EvaluateFolders(dataset_dir, result.staging_path(), evaluate_config);
  eval::WriteMetricsJson(result.File("metrics.json"), evaluation);
  eval::WriteMapErrorPly(result.File("map_error.ply"), evaluation);
  result.Commit();
  io::WriteFileAtomic((fs::path(*output) / "run.json").string(),
                      RunJson(scenario_path,
                              *config_path,
                              *args,
                              realtime,
                              slowdown,
                              dataset.frames(),
                              progress.elapsed_s())
                              .dump(2) +
                          "\n");

  // one line for people
  std::printf("run: %s; ATE rmse %.4f m; integrity %s; wrote %s\n",
              FramesSummary(frames).c_str(),
              evaluation.ate.error_m.rmse,
              evaluation.map ? std::to_string(evaluation.map->recall).c_str() : "null",
              output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
