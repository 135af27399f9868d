// rgbdlab run: simulate + slam + evaluate in one process (eval::RunInFolder). Simulated frames
// stream straight into the pipeline while the dataset folder is written beside the result.

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "core/config_io.hpp"
#include "evaluation/run/result_folder.hpp"
#include "evaluation/run/run_folder.hpp"
#include "sim/scenario.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"-c", "--config", true, false, "pipeline config (required), e.g. slam/configs/3dlm_icp.yaml"},
    {"-o", "--output", true, false, "run folder to write (required): dataset/ and result/"},
    {"--realtime",
     "",
     false,
     false,
     "replay the sensor clock: frames that arrive while the pipeline is busy are dropped"},
    {"--clock",
     "",
     true,
     false,
     "what a frame's time is: wall (measured, default) or modelled (its counted work priced by "
     "--clock-model: the same drops on any machine)"},
    {"--clock-model",
     "",
     true,
     false,
     "unit costs of the modelled clock: `rgbdlab calibrate -o FILE`, or a preset such as "
     "evaluation/clock_models/paper000_laptop.yaml"},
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
    "  run.json   how the run was made: scenario, pipeline, overrides, realtime, slowdown,\n"
    "             clock\n"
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
    "multiplies every frame time by K before that rule is applied, and frames.csv and the\n"
    "timing metrics report the multiplied times (the emulated computer's).\n"
    "--clock wall (the default) times each frame by the wall clock, so which frames are\n"
    "dropped depends on the machine and its load. --clock modelled --clock-model FILE charges\n"
    "each frame the work it did (depth pixels, points through each filter, neighbour searches,\n"
    "pairs tried over all ICP iterations, ORB keypoints and descriptor comparisons, RANSAC\n"
    "tests, map points, loop candidates: counted, not timed) at FILE's unit costs, so the same\n"
    "run drops the same frames and gives the same tables on any machine; result/ then holds\n"
    "clock_model.yaml, and metrics.json's timing says which clock and model were used.\n"
    "`rgbdlab calibrate -o FILE` fits the unit costs of this machine; evaluation/clock_models/\n"
    "holds presets of the papers' computers. The real-time factor in metrics.json is sensor\n"
    "time over the time the whole input needs (dropped frames at the mean processed time).";

}  // namespace

int RunMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab run SCENARIO.yaml -c PIPELINE.yaml -o RUN [--realtime] [--clock wall|modelled "
      "--clock-model FILE] [--slowdown K] "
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
  eval::RunFolderSpec spec;
  spec.config_path = *config_path;
  spec.run.realtime = args->Has("--realtime");
  spec.run.slowdown = args->GetDouble("--slowdown", 1.0);
  if (!(spec.run.slowdown > 0.0)) {
    throw std::invalid_argument("--slowdown " + *args->Get("--slowdown") + ": expected K > 0");
  }
  spec.run.clock = eval::ParseClock(args->Get("--clock").value_or("wall"), "--clock");
  if (const auto model = args->Get("--clock-model")) {
    if (spec.run.clock != eval::Clock::kModelled) {
      throw std::invalid_argument("--clock-model " + *model + ": needs --clock modelled");
    }
    spec.run.clock_model = eval::LoadClockModel(*model);
  } else if (spec.run.clock == eval::Clock::kModelled) {
    throw std::invalid_argument("--clock modelled needs --clock-model FILE (see --help)");
  }
  spec.evaluate.tau_m = args->GetDouble("--tau", spec.evaluate.tau_m);
  if (const auto error = spec.evaluate.Validate()) throw std::invalid_argument(*error);
  spec.threads = static_cast<int>(args->GetInt("--threads", 0));

  // load both configs with their overrides before anything runs
  spec.scenario_overrides = args->GetAll("--set");
  spec.pipeline_overrides = args->GetAll("--pipeline-set");
  std::vector<std::string> overrides = spec.scenario_overrides;
  if (args->Has("--frames")) overrides.push_back("frames=" + *args->Get("--frames"));
  if (args->Has("--seed")) overrides.push_back("seed=" + *args->Get("--seed"));
  spec.scenario_path = args->positionals[0];
  const sim::ScenarioConfig scenario = sim::LoadScenario(spec.scenario_path, overrides);
  const auto config = LoadYaml<slam::PipelineConfig>(*config_path, spec.pipeline_overrides);

  // the dataset: another run's, when --reuse-dataset names the one this scenario makes
  spec.reuse_dataset = args->Get("--reuse-dataset");
  if (spec.reuse_dataset) {
    if (const auto why_not = eval::WhyNotSameDataset(*spec.reuse_dataset, scenario)) {
      std::printf("run: simulating, as %s\n", why_not->c_str());
      spec.reuse_dataset.reset();
    }
  }

  // run, write and score
  std::optional<Progress> progress;
  spec.run.progress = [&](long done, long expected) {
    if (!progress) progress.emplace("run: frames", expected);
    progress->Update(done);
  };
  const eval::RunFolderResult run = eval::RunInFolder(scenario, config, spec, *output);
  if (progress) progress->Finish();

  // one line for people
  std::printf("run: %s; ATE rmse %.4f m; integrity %s; wrote %s\n",
              eval::FramesSummary(run.run.frames).c_str(),
              run.evaluation.ate.error_m.rmse,
              run.evaluation.map ? std::to_string(run.evaluation.map->recall).c_str() : "null",
              output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
