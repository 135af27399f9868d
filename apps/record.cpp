// rgbdlab record: writes what a live (or fakenect-replayed) Kinect v1 sees as a dataset folder.

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/progress.hpp"
#include "core/io/dataset.hpp"
#include "core/io/freenect_source.hpp"
#include "core/io/output_folder.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"--device", "", true, false, "the device: freenect (a Kinect v1 through libfreenect)"},
    {"-o", "--output", true, false, "dataset folder to write (required; replaced only on success)"},
    {"--frames", "", true, false, "frames to record (default: until the stream ends)"},
};

constexpr const char* kDescription =
    "Records a Kinect v1 through libfreenect into a dataset folder (INTERFACE.md, without the\n"
    "truth files): each frame's raw 11-bit disparity converted to depth with the Kinect's\n"
    "disparity law (whole millimetres, in the IR camera: calibration.yaml says depth_registered\n"
    "false), the RGB image after it, and accelerometer.txt; stamps are the host's clock.\n"
    "Without a Kinect, fakenect (Debian libfreenect-bin) replays a dump folder instead:\n"
    "  fakenect DUMP rgbdlab record --device freenect -o DATASET\n"
    "(`rgbdlab export DATASET --to fakenect -o DUMP` writes one from a simulated dataset).";

}  // namespace

int RecordMain(const CommandArgs& argv) {
  const auto args = ParseArgs(argv, kOptions, 0, 0);
  if (!args) {
    std::printf(
        "%s",
        FormatHelp(
            "rgbdlab record --device freenect -o DATASET [--frames N]", kDescription, kOptions)
            .c_str());
    return 0;
  }
  const std::string device = args->Get("--device").value_or("");
  if (device != "freenect") {
    throw std::invalid_argument("--device '" + device + "': expected freenect");
  }
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o DATASET is required (see --help)");
  const long frames = args->GetCount("--frames", 0, 0, 100'000'000);
  io::CheckOutputFolder(*output, io::OutputKind::kDataset);

  io::FreenectSource source(0, frames);
  io::DatasetWriter writer(*output, io::FreenectSource::Calibration(), /*with_truth=*/false);
  Progress progress("record: frames", frames);
  while (auto sensors = source.Next()) {
    Frame frame;
    frame.sensors = std::move(*sensors);
    writer.Write(frame);
    progress.Update(static_cast<long>(writer.frames_written()));
  }
  progress.Finish();
  if (writer.frames_written() == 0) throw std::runtime_error("--device freenect: no frame arrived");
  const nlohmann::json meta = {{"rgbdlab_version", RGBDLAB_VERSION},
                               {"source", device},
                               {"frames", writer.frames_written()},
                               {"wall_time_s", progress.elapsed_s()}};
  writer.WriteFile("meta.json", meta.dump(2) + "\n");
  writer.Finish();
  std::printf("record: wrote %zu frames to %s\n", writer.frames_written(), output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
