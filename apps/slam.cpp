// rgbdlab slam: runs a SLAM pipeline over a dataset folder and writes a result
// folder.

#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::apps {
namespace {

namespace fs = std::filesystem;

const std::vector<OptionSpec> kOptions = {
    {"-c", "--config", true, false, "pipeline config (required), e.g. slam/configs/3dlm_icp.yaml"},
    {"-o", "--output", true, false, "result folder to write (required; replaced only on success)"},
    {"--set",
     "",
     true,
     true,
     "override a config key, e.g. --set mapper_3dlm.icp.max_iterations=50"},
};

// A folder written beside its destination and moved into place by Commit(), so
// a failed run leaves an older result untouched (as io::DatasetWriter does for
// datasets).
class StagedFolder {
 public:
  explicit StagedFolder(std::string path)
      : path_(std::move(path)), staging_(path_ + ".partial" + std::to_string(::getpid())) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
    fs::create_directories(staging_, ec);
    if (ec) throw std::runtime_error(staging_ + ": cannot create folder: " + ec.message());
  }
  ~StagedFolder() {
    std::error_code ec;
    if (!committed_) fs::remove_all(staging_, ec);
  }
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  std::string File(const std::string& name) const { return (fs::path(staging_) / name).string(); }

  // swaps the staging folder into place; an old result goes only once the new
  // one is there
  void Commit() {
    std::error_code ec;
    const std::string old = path_ + ".old" + std::to_string(::getpid());
    const bool had_old = fs::exists(path_);
    if (had_old) {
      fs::rename(path_, old, ec);
      if (ec)
        throw std::runtime_error(path_ + ": cannot move the old result aside: " + ec.message());
    }
    fs::rename(staging_, path_, ec);
    if (ec) {
      std::error_code ignored;
      if (had_old) fs::rename(old, path_, ignored);
      throw std::runtime_error(path_ + ": cannot move the new result into place: " + ec.message());
    }
    if (had_old) fs::remove_all(old, ec);
    committed_ = true;
  }

 private:
  std::string path_;
  std::string staging_;
  bool committed_ = false;
};

// RESULT/frames.csv: one row per input frame (INTERFACE.md)
std::string FramesCsv(const std::vector<slam::FrameStats>& frames) {
  std::string text = "timestamp,decision,fitness,iterations,points_in,points_used,time_ms\n";
  char line[256];
  for (const slam::FrameStats& f : frames) {
    std::snprintf(line,
                  sizeof(line),
                  "%s,%s,%.9g,%d,%d,%d,%.3f\n",
                  io::FormatNsAsSeconds(f.stamp_ns).c_str(),
                  slam::ToString(f.decision),
                  f.fitness,
                  f.iterations,
                  f.points_in,
                  f.points_used,
                  f.time_ms);
    text += line;
  }
  return text;
}

// one line: how many frames got which decision, and the time per frame
std::string Summary(const std::vector<slam::FrameStats>& frames) {
  std::map<std::string, int> counts;
  double total_ms = 0.0;
  for (const slam::FrameStats& f : frames) {
    ++counts[slam::ToString(f.decision)];
    total_ms += f.time_ms;
  }
  std::string text = std::to_string(frames.size()) + " frames (";
  bool first = true;
  for (const auto& [decision, count] : counts) {
    text += (first ? "" : ", ") + std::to_string(count) + " " + decision;
    first = false;
  }
  char mean[64];
  std::snprintf(mean, sizeof(mean), "), %.1f ms per frame", total_ms / frames.size());
  return text + mean;
}

}  // namespace

int SlamMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab slam DATASET -c PIPELINE.yaml -o RESULT [--set key=value]...";
  const auto args = ParseArgs(argv, kOptions, 1, 1);
  if (!args) {
    std::printf("%s",
                FormatHelp(synopsis,
                           "Runs the SLAM pipeline that PIPELINE.yaml names (type: rgbd_icp, "
                           "paper 000's\n"
                           "feature-guided frame-to-frame ICP; or 3dlm, paper 001's localised "
                           "mapper)\n"
                           "over a dataset folder (simulated or a real TUM RGB-D sequence). "
                           "Truth files\n"
                           "are never read. Writes RESULT/ (INTERFACE.md), replacing it only "
                           "on success:\n"
                           "  trajectory.txt  TUM poses of the depth camera in the map frame, "
                           "one per\n"
                           "                  processed frame\n"
                           "  map.ply         binary PLY, x y z + red green blue, map frame\n"
                           "  frames.csv      "
                           "timestamp,decision,fitness,iterations,points_in,\n"
                           "                  points_used,time_ms: one row per input frame\n"
                           "  pipeline.yaml   the config with every default filled in\n"
                           "Configs: "
                           "slam/configs/{rgbd_icp_raw,rgbd_icp_random,rgbd_icp_bionic,\n"
                           "3dlm_icp,3dlm_sacia_icp}.yaml. Unknown keys are errors.",
                           kOptions)
                    .c_str());
    return 0;
  }
  const auto config_path = args->Get("-c");
  if (!config_path) throw std::invalid_argument("-c PIPELINE.yaml is required (see --help)");
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o RESULT is required (see --help)");

  // load the pipeline config with the command line's overrides, then open the
  // dataset
  const auto config = LoadYaml<slam::PipelineConfig>(*config_path, args->GetAll("--set"));
  slam::Pipeline pipeline(config);
  io::DatasetReader reader(args->positionals[0]);
  StagedFolder result(*output);

  // run: every frame of the dataset through the pipeline
  Progress progress("slam: frames", static_cast<long>(reader.size_hint()));
  std::vector<slam::FrameStats> frames;
  while (auto frame = reader.Next()) {
    frames.push_back(pipeline.Process(*frame));
    progress.Update(static_cast<long>(frames.size()));
  }
  progress.Finish();
  if (frames.empty()) throw std::runtime_error(reader.folder() + ": the dataset has no frames");

  // the result folder of INTERFACE.md
  const slam::Estimate estimate = pipeline.Finish();
  io::WriteTumTrajectory(result.File("trajectory.txt"),
                         estimate.trajectory,
                         "depth camera in the map frame, rgbdlab slam " + config.type);
  io::WritePlyPoints(result.File("map.ply"), estimate.map.points, estimate.map.colors);
  io::WriteFileAtomic(result.File("frames.csv"), FramesCsv(frames));
  io::WriteFileAtomic(result.File("pipeline.yaml"),
                      "# " + *config_path + " with every default filled in\n" + SaveYaml(config));
  result.Commit();
  std::printf("slam: %s; map %zu points; wrote %s\n",
              Summary(frames).c_str(),
              estimate.map.points.size(),
              output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
