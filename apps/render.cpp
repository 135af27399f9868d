// rgbdlab render: the perspective picture of a scored map beside the true scene, drawn without a
// display (Mesa's surfaceless EGL), for reports.

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/output_folder.hpp"
#include "core/io/ply_io.hpp"
#include "evaluation/render/map_picture.hpp"

namespace rgbdlab::apps {

namespace {

namespace fs = std::filesystem;

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "PNG file to write (required)"},
    {"--clip-cm", "", true, false, "error at the top of the colour scale [cm] (10)"},
    {"--width", "", true, false, "width of each of the two pictures [px] (800)"},
    {"--height", "", true, false, "height of each of the two pictures [px] (600)"},
    {"--cut-below-top",
     "",
     true,
     false,
     "draw nothing higher than the scene's top minus this, the ceiling [m] (0.4)"},
};

constexpr const char* kDescription =
    "Draws MAP_ERROR.ply (RESULT/map_error.ply, written by `rgbdlab evaluate`: the map's points\n"
    "and their distance to the true surface) in the colours of the report's top views (viridis\n"
    "from 0 to --clip-cm) beside SCENE.ply (DATASET/scene.ply, the true surface, shaded grey),\n"
    "both seen in perspective from above one corner of the scene with the ceiling cut away, over\n"
    "a colour bar. Drawn off-screen by Mesa's software OpenGL on the surfaceless EGL platform, so\n"
    "no display is needed; the same files give the same bytes.";

// the output rule for a picture: a new path or a PNG file, never an input or a folder
void CheckPictureOutput(const std::string& output, const std::vector<std::string>& inputs) {
  if (fs::path(output).extension() != ".png") {
    throw std::invalid_argument("-o " + output + ": expected a .png file name");
  }
  for (const auto& input : inputs) {
    if (io::IsSameOrInside(output, input)) {
      throw std::invalid_argument("-o " + output + ": is the input " + input);
    }
  }
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  if (!fs::is_regular_file(output, ec)) {
    throw std::invalid_argument("-o " + output + ": exists and is not a file");
  }
  const std::string head = io::ReadTextFile(output).substr(0, 8);
  if (head != "\x89PNG\r\n\x1a\n") {
    throw std::invalid_argument("-o " + output + ": exists and is not a PNG; not replaced");
  }
}

}  // namespace

int RenderMain(const CommandArgs& argv) {
  const std::string synopsis =
      "rgbdlab render MAP_ERROR.ply SCENE.ply -o PICTURE.png [--clip-cm 10] [--width 800] "
      "[--height 600] [--cut-below-top 0.4]";
  const auto args = ParseArgs(argv, kOptions, 2, 2);
  if (!args) {
    std::printf("%s", FormatHelp(synopsis, kDescription, kOptions).c_str());
    return 0;
  }
  const auto output = args->Get("-o");
  if (!output) throw std::invalid_argument("-o PICTURE.png is required (see --help)");
  const std::string& map_path = args->positionals[0];
  const std::string& scene_path = args->positionals[1];
  CheckPictureOutput(*output, {map_path, scene_path});

  render::MapPictureConfig config;
  config.clip_error_cm = args->GetDouble("--clip-cm", config.clip_error_cm);
  config.panel_width_px = args->GetCount("--width", config.panel_width_px, 64, 4096);
  config.panel_height_px = args->GetCount("--height", config.panel_height_px, 64, 4096);
  config.cut_below_top_m = args->GetDouble("--cut-below-top", config.cut_below_top_m);
  if (auto error = config.Validate()) throw std::invalid_argument(*error);

  const io::PlyMesh map = io::ReadPly(map_path);
  if (map.distances.size() != map.vertices.size()) {
    throw std::invalid_argument(map_path +
                                ": no vertex property 'distance' (expected map_error.ply)");
  }
  const io::PlyMesh scene = io::ReadPly(scene_path);
  if (scene.triangles.empty()) throw std::invalid_argument(scene_path + ": no faces");
  const RgbImage picture = render::MapBesideScene(map, scene, config);
  const std::vector<unsigned char> png = io::EncodeRgbPng(picture);
  io::WriteFileAtomic(*output, png);
  std::printf("%s: %d x %d, %zu map points beside %zu scene triangles\n",
              output->c_str(),
              picture.width,
              picture.height,
              map.vertices.size(),
              scene.triangles.size());
  return 0;
}

}  // namespace rgbdlab::apps
