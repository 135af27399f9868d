// rgbdlab simulate: runs a scenario and writes a TUM dataset folder with full truth.

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "core/io/output_folder.hpp"
#include "evaluation/run/simulator_source.hpp"
#include "sim/simulator.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "dataset folder to write (required; replaced only on success)"},
    {"--frames", "", true, false, "number of frames to keep (default: the scenario's / rig's)"},
    {"--seed", "", true, false, "seed of every random draw (default: the scenario's)"},
    {"--set", "", true, true, "override a scenario key, e.g. --set sensor.acquisition_hz=2"},
    {"--threads", "", true, false, "ray-casting threads (default: all cores; output is identical)"},
    {"--preview-frames",
     "",
     true,
     false,
     "frames in DATASET/preview.png (default 4; 0 = none; at most 1000)"},
};

}  // namespace

int SimulateMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab simulate SCENARIO.yaml -o DATASET [--frames N] [--seed S] [--set key=value]...";
  const auto args = ParseArgs(argv, kOptions, 1, 1);
  if (!args) {
    std::printf(
        "%s",
        FormatHelp(synopsis,
                   "Runs the scenario (scene, rig or robot, Kinect v1 emulator) and writes\n"
                   "the dataset folder of INTERFACE.md: TUM rgb/ depth/ lists, groundtruth,\n"
                   "odometry and localizer poses, truth depth and labels, scene.ply,\n"
                   "objects.yaml, the filled-in scenario.yaml, meta.json and preview.png.",
                   kOptions)
            .c_str());
    return 0;
  }
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o DATASET is required (see --help)");
  const std::string scenario_path = args->positionals[0];
  io::CheckOutputFolder(*output, io::OutputKind::kDataset, {}, {scenario_path});
  const int threads = args->GetCount("--threads", 0, 0, 4096);
  const int preview_frames = args->GetCount("--preview-frames", 4, 0, 1000);

  // load the scenario with the command line's overrides, then build the world
  std::vector<std::string> overrides = args->GetAll("--set");
  if (args->Has("--frames")) overrides.push_back("frames=" + *args->Get("--frames"));
  if (args->Has("--seed")) overrides.push_back("seed=" + *args->Get("--seed"));
  sim::ScenarioConfig scenario = sim::LoadScenario(scenario_path, overrides);
  sim::Simulator simulator(scenario, threads);
  eval::SimulatedDatasetWriter writer(*output, simulator, preview_frames);

  // run: frames stream straight into the dataset folder
  Progress progress("simulate: frames", simulator.expected_frames());
  while (auto frame = simulator.Next()) {
    writer.Write(*frame);
    progress.Update(writer.frames());
  }
  progress.Finish();

  // the files that describe the run, then the folder moves into place
  writer.Finish(scenario_path, progress.elapsed_s());
  const long done = writer.frames();
  std::printf("simulate: wrote %ld frames to %s\n", done, output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
