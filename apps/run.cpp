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
#include "core/io/dataset.hpp"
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
    {"--reuse-dataset",
     "",
     true,
     false,
     "a dataset this scenario made before (another run's RUN/dataset): hard-linked, not simulated "
     "again"},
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
    "The pipeline sees each frame as the dataset holds it (depth on the PNG's 1/5000 m grid,\n"
    "poses as the TUM files print them), so its result is byte for byte what `rgbdlab slam`\n"
    "gives on RUN/dataset. --reuse-dataset DATASET takes DATASET (its files hard-linked)\n"
    "when its scenario.yaml and rgbdlab version are this run's, and says why and simulates\n"
    "otherwise; either way result/ holds the same bytes, only the time differs (the version\n"
    "is the release number: a dataset of another build of it is taken too).\n"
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

// why `dataset` is not the dataset that `scenario` makes, or std::nullopt when it is: its
// scenario.yaml holds the same scenario, every default filled in, and its meta.json this version
// of rgbdlab (scene files are trusted to be unchanged in between, as within one sweep)
std::optional<std::string> WhyNotSameDataset(const std::string& dataset,
                                             const sim::ScenarioConfig& scenario) {
  const fs::path root(dataset);
  if (!fs::exists(root / "scenario.yaml") || !fs::exists(root / "meta.json")) {
    return dataset + " is not a simulated dataset (no scenario.yaml or meta.json)";
  }
  const std::string text = io::ReadTextFile((root / "scenario.yaml").string());
  const size_t body = text.find('\n');  // after the comment line, which names the scenario file
  if (body == std::string::npos ||
      text.compare(body + 1, std::string::npos, SaveYaml(scenario)) != 0) {
    return dataset + " was made by another scenario or other overrides";
  }
  try {
    const auto meta = nlohmann::json::parse(io::ReadTextFile((root / "meta.json").string()));
    if (meta.value("rgbdlab_version", "") != RGBDLAB_VERSION) {
      return dataset + " was made by another version of rgbdlab";
    }
  } catch (const nlohmann::json::exception& e) {
    return dataset + "/meta.json: " + e.what();
  }
  return std::nullopt;
}

// `from` as `to`: its files hard-linked (copied where links cannot be made), then swapped in
void LinkDataset(const std::string& from, const std::string& to) {
  StagedFolder staged(to);
  std::error_code ec;
  fs::copy(from,
           staged.staging_path(),
           fs::copy_options::recursive | fs::copy_options::create_hard_links,
           ec);
  if (ec) {
    fs::remove_all(staged.staging_path(), ec);
    fs::copy(from, staged.staging_path(), fs::copy_options::recursive, ec);
    if (ec)
      throw std::runtime_error(from + ": cannot copy the dataset to " + to + ": " + ec.message());
  }
  staged.Commit();
}

}  // namespace

int RunMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab run SCENARIO.yaml -c PIPELINE.yaml -o RUN [--realtime] [--slowdown K] "
      "[--set k=v]... [--pipeline-set k=v]... [--reuse-dataset DATASET]";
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

  // the dataset: another run's, when --reuse-dataset names the one this scenario makes, or
  // simulated while the pipeline runs
  std::optional<std::string> reuse_from = args->Get("--reuse-dataset");
  if (reuse_from) {
    if (const auto why_not = WhyNotSameDataset(*reuse_from, scenario)) {
      std::printf("run: simulating, as %s\n", why_not->c_str());
      reuse_from.reset();
    }
  }
  std::optional<sim::Simulator> simulator;
  if (!reuse_from) simulator.emplace(scenario, static_cast<int>(args->GetInt("--threads", 0)));

  // the run folder: dataset/ and result/ are staged beside their final place
  std::error_code ec;
  fs::create_directories(*output, ec);
  if (ec) throw std::runtime_error(*output + ": cannot create folder: " + ec.message());
  const std::string dataset_dir = (fs::path(*output) / "dataset").string();
  std::optional<io::DatasetReader> reused;
  std::optional<SimulatedDatasetWriter> dataset;
  if (reuse_from) {
    LinkDataset(*reuse_from, dataset_dir);
    reused.emplace(dataset_dir);
  } else {
    dataset.emplace(dataset_dir, *simulator, 4);
  }
  StagedFolder result((fs::path(*output) / "result").string());

  // run: each frame is simulated and written to the dataset, or read from the reused one, and
  // unless it arrives while the pipeline is busy, goes to the pipeline as the dataset holds it
  auto next_frame = [&]() -> std::optional<SensorFrame> {
    if (reused) return reused->Next();
    auto frame = simulator->Next();
    if (!frame) return std::nullopt;
    dataset->Write(*frame);
    return dataset->Recorded(std::move(frame->sensors));
  };
  Progress progress("run: frames",
                    reused ? static_cast<long>(reused->size_hint()) : simulator->expected_frames());
  std::vector<slam::FrameStats> frames;
  std::optional<TimestampNs> busy_until_ns;
  while (auto frame = next_frame()) {
    const TimestampNs arrival_ns = frame->stamp_ns;
    if (realtime && busy_until_ns && arrival_ns < *busy_until_ns) {
      frames.push_back(DroppedFrame(*frame));
    } else {
      slam::FrameStats stats = pipeline.Process(*frame);
      stats.time_ms *= slowdown;
      busy_until_ns = arrival_ns + static_cast<TimestampNs>(stats.time_ms * 1e6);
      frames.push_back(stats);
    }
    progress.Update(static_cast<long>(frames.size()));
  }
  progress.Finish();
  if (dataset) dataset->Finish(scenario_path, progress.elapsed_s());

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
                              static_cast<long>(frames.size()),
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
