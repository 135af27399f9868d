// rgbdlab export: writes a dataset in the layout another SLAM system reads.

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/io/dataset_export.hpp"
#include "core/io/output_folder.hpp"
#include "evaluation/run/result_folder.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"--to", "", true, false, "the layout: tum, orbslam2, rtabmap or fakenect (required)"},
    {"-o", "--output", true, false, "folder to write (required; replaced only on success)"},
};

constexpr const char* kDescription =
    "Writes DATASET (a folder `simulate` wrote, or a TUM RGB-D sequence) in the layout another\n"
    "system reads. Images are hard-linked where possible, else copied: the same bytes.\n"
    "  tum       rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt, accelerometer.txt (where\n"
    "            the dataset has them) and calibration.yaml: a TUM sequence without the truth\n"
    "  orbslam2  the tum files plus associations.txt and orbslam2.yaml, for ORB-SLAM2:\n"
    "            rgbd_tum ORBvoc.txt OUT/orbslam2.yaml OUT OUT/associations.txt\n"
    "  rtabmap   rgb_sync/ and depth_sync/ (one pair per depth image, named by its stamp),\n"
    "            groundtruth.txt and rtabmap_camera.yaml (camera_matrix, local_transform);\n"
    "            the depth PNGs keep TUM's 5000 per metre (RTAB-Map's depth scale factor 5)\n"
    "  fakenect  INDEX.txt and per frame the accelerometer, the raw 11-bit disparity and RGB:\n"
    "            the dump libfreenect's emulator replays as a Kinect (`fakenect OUT rgbdlab\n"
    "            record --device freenect -o DATASET`); needs depth in the IR camera\n"
    "            (simulate --set sensor.register_depth=false) on the sensor's disparity grid\n"
    "ORB-SLAM2 and RTAB-Map need depth registered to RGB (calibration.yaml depth_registered).";

}  // namespace

int ExportMain(const CommandArgs& argv) {
  const auto args = ParseArgs(argv, kOptions, 1, 1);
  if (!args) {
    std::printf("%s",
                FormatHelp("rgbdlab export DATASET --to tum|orbslam2|rtabmap|fakenect -o OUT",
                           kDescription,
                           kOptions)
                    .c_str());
    return 0;
  }
  const auto to = args->Get("--to");
  if (!to)
    throw std::invalid_argument("--to tum|orbslam2|rtabmap|fakenect is required (see --help)");
  const io::ExportFormat format = io::ParseExportFormat(*to);
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o OUT is required (see --help)");
  const std::string dataset = args->positionals[0];
  io::CheckOutputFolder(*output, io::OutputKind::kExport, {dataset});

  eval::StagedFolder staged(*output, io::OutputKind::kExport);
  io::ExportDataset(dataset, format, staged.staging_path());
  staged.Commit();
  std::printf("export: wrote %s as %s to %s\n", dataset.c_str(), to->c_str(), output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
