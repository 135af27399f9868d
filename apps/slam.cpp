// rgbdlab slam: runs a SLAM pipeline over a dataset folder (eval::RunPipeline) and writes a result
// folder.

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/freenect_source.hpp"
#include "core/io/output_folder.hpp"
#include "evaluation/run/result_folder.hpp"
#include "evaluation/run/run_loop.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"-c", "--config", true, false, "pipeline config (required), e.g. slam/configs/3dlm_icp.yaml"},
    {"-o", "--output", true, false, "result folder to write (required; replaced only on success)"},
    {"--set",
     "",
     true,
     true,
     "override a config key, e.g. --set mapper_3dlm.icp.max_iterations=50"},
    {"--source",
     "",
     true,
     false,
     "where frames come from: a DATASET folder (the positional), or freenect (a Kinect v1)"},
    {"--frames", "", true, false, "with --source freenect: frames to process (default: all)"},
};

// a device by its name, else a dataset folder (its fallbacks printed as warnings)
std::unique_ptr<io::FrameSource> OpenSource(const std::string& name, const Args& args) {
  if (name == "freenect") {
    return std::make_unique<io::FreenectSource>(0, args.GetCount("--frames", 0, 0, 100'000'000));
  }
  auto reader = std::make_unique<io::DatasetReader>(name);
  for (const std::string& warning : reader->warnings()) {
    std::fprintf(stderr, "rgbdlab slam: warning: %s\n", warning.c_str());
  }
  return reader;
}

}  // namespace

int SlamMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab slam DATASET|--source freenect -c PIPELINE.yaml -o RESULT [--set key=value]...";
  const auto args = ParseArgs(argv, kOptions, 0, 1);
  if (!args) {
    std::printf(
        "%s",
        FormatHelp(synopsis,
                   "Runs the SLAM pipeline that PIPELINE.yaml names (type: rgbd_icp, paper 000's\n"
                   "feature-guided frame-to-frame ICP; or 3dlm, paper 001's localised mapper)\n"
                   "over a dataset folder (simulated or a real TUM RGB-D sequence). Truth files\n"
                   "are never read. Writes RESULT/ (INTERFACE.md), replacing it only on success:\n"
                   "  trajectory.txt  TUM poses of the depth camera in the map frame, one per\n"
                   "                  processed frame\n"
                   "  map.ply         binary PLY, x y z + red green blue, map frame\n"
                   "  frames.csv      timestamp,decision,fitness,iterations,points_in,\n"
                   "                  points_used,time_ms: one row per input frame\n"
                   "  pipeline.yaml   the config with every default filled in\n"
                   "  loops.csv       the loop closures tried (with a back end)\n"
                   "  map.bt          OctoMap occupancy octree, map frame (with a back end)\n"
                   "Configs: slam/configs/{rgbd_icp,rgbd_slam}_{raw,random,bionic}.yaml\n"
                   "(paper 000 without and with the pose-graph back end), 3dlm_icp.yaml and\n"
                   "3dlm_sacia_icp.yaml (paper 001); --set backend.enabled=true puts the back\n"
                   "end over 3DLM's clouds too. Unknown keys are errors.",
                   kOptions)
            .c_str());
    return 0;
  }
  const auto config_path = args->Get("-c");
  if (!config_path) throw std::invalid_argument("-c PIPELINE.yaml is required (see --help)");
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o RESULT is required (see --help)");
  // the frame source: a dataset folder, or a device
  const std::string source_name =
      args->Get("--source").value_or(args->positionals.empty() ? "" : args->positionals[0]);
  if (source_name.empty())
    throw std::invalid_argument("DATASET or --source is required (see --help)");
  if (args->Has("--source") && !args->positionals.empty() && args->positionals[0] != source_name) {
    throw std::invalid_argument("give DATASET or --source, not both");
  }
  const bool device = source_name == "freenect";
  io::CheckOutputFolder(*output,
                        io::OutputKind::kResult,
                        device ? std::vector<std::string>{} : std::vector{source_name},
                        {*config_path});

  // load the pipeline config with the command line's overrides, then open the source
  const auto config = LoadYaml<slam::PipelineConfig>(*config_path, args->GetAll("--set"));
  slam::Pipeline pipeline(config);
  const std::unique_ptr<io::FrameSource> source = OpenSource(source_name, *args);
  eval::StagedFolder result(*output, io::OutputKind::kResult);

  // run: every frame of the dataset through the pipeline
  std::optional<Progress> progress;
  eval::RunOptions options;
  options.progress = [&](long done, long expected) {
    if (!progress) progress.emplace("slam: frames", expected);
    progress->Update(done);
  };
  const eval::RunResult run = eval::RunPipeline(*source, pipeline, options);
  if (progress) progress->Finish();
  if (run.frames.empty()) throw std::runtime_error(source_name + ": the source gave no frames");

  // the result folder of INTERFACE.md
  eval::WriteResultFiles(result, run.estimate, run.frames, config, *config_path);
  result.Commit();
  std::printf("slam: %s; map %zu points; wrote %s\n",
              eval::FramesSummary(run.frames).c_str(),
              run.estimate.map.points.size(),
              output->c_str());
  // an empty map is no result: the folder stays for frames.csv, the exit code says it failed
  if (run.estimate.map.points.empty()) {
    throw std::runtime_error(*output +
                             "/map.ply: the map is empty, no frame added a point (see frames.csv; "
                             "check the config's voxel sizes and depth ranges)");
  }
  return 0;
}

}  // namespace rgbdlab::apps
