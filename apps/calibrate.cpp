// rgbdlab calibrate: fits the modelled clock's unit costs on this machine (eval::Calibrate) and
// writes them as a clock model file for `rgbdlab run --clock modelled --clock-model FILE`.

#include "evaluation/run/calibrate.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/config_io.hpp"
#include "core/io/file_io.hpp"

namespace rgbdlab::apps {
namespace {

namespace fs = std::filesystem;

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "clock model file to write (required), e.g. machine.yaml"},
    {"--name", "", true, false, "the model's name in metrics.json (default: the file's stem)"},
    {"--repeats",
     "",
     true,
     false,
     "runs of each pipeline; a frame's time is its least (default 2)"},
    {"--source-dir",
     "",
     true,
     false,
     "checkout holding scenes/ and slam/configs/ (default: the one this binary was built from, "
     "else the current folder)"},
    {"--threads", "", true, false, "ray-casting threads (default: all cores)"},
};

constexpr const char* kDescription =
    "Fits the unit costs of the modelled clock (`rgbdlab run --clock modelled`) on this\n"
    "machine. Simulates short shipped runs (lab_turntable_15, 40 frames, and lab_desk_pair\n"
    "through rgbd_icp_raw / random / bionic; corridor_3dlm, 12 frames, through 3dlm_icp and\n"
    "3dlm_sacia_icp), runs each pipeline --repeats times over its dataset and takes each\n"
    "frame's least wall time, then fits time = frame_ns + sum of count x unit cost over the\n"
    "counts of each frame's work (depth pixels, filter points, neighbour searches, projective\n"
    "and searched pairs over all ICP iterations, ORB keypoints, descriptor comparisons, RANSAC\n"
    "tests, map points, loop candidates) by non-negative least squares. Writes FILE with the\n"
    "costs [ns] and the fit (frames, mean, RMS and largest residual [ms], R^2); prints the fit.\n"
    "Costs of counts the runs do not have (loop candidates) are 0. Run it on an idle machine:\n"
    "other load adds to the measured times. Takes about a minute.";

std::string DefaultSourceDir() {
#ifdef RGBDLAB_SOURCE_DIR
  if (fs::exists(fs::path(RGBDLAB_SOURCE_DIR) / "scenes")) return RGBDLAB_SOURCE_DIR;
#endif
  return ".";
}

}  // namespace

int CalibrateMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab calibrate -o MODEL.yaml [--name NAME] [--repeats N] [--source-dir DIR]";
  const auto args = ParseArgs(argv, kOptions, 0, 0);
  if (!args) {
    std::printf("%s", FormatHelp(synopsis, kDescription, kOptions).c_str());
    return 0;
  }
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o MODEL.yaml is required (see --help)");
  eval::CalibrationSpec spec;
  spec.repeats = static_cast<int>(args->GetInt("--repeats", 2));
  if (spec.repeats < 1) throw std::invalid_argument("--repeats: expected N >= 1");
  spec.threads = static_cast<int>(args->GetInt("--threads", 0));
  spec.runs = eval::ShippedCalibrationRuns(args->Get("--source-dir").value_or(DefaultSourceDir()));
  spec.work_dir =
      (fs::temp_directory_path() / ("rgbdlab_calibrate_" + std::to_string(getpid()))).string();
  spec.log = [](const std::string& line) {
    std::printf("calibrate: %s\n", line.c_str());
  };

  eval::ClockModel model = eval::Calibrate(spec);
  model.name = args->Get("--name").value_or(fs::path(*output).stem().string());
  model.fitted_to = "rgbdlab calibrate on this machine: " + std::to_string(model.fit.frames) +
                    " frames of the shipped runs, least of " + std::to_string(spec.repeats) +
                    " runs each, non-negative least squares";
  io::WriteFileAtomic(*output, SaveYaml(model));
  std::printf(
      "calibrate: %d frames, mean %.2f ms, RMS residual %.2f ms, largest %.2f ms, R^2 %.4f; "
      "wrote %s\n",
      model.fit.frames,
      model.fit.mean_ms,
      model.fit.rms_residual_ms,
      model.fit.max_residual_ms,
      model.fit.r2,
      output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
