// rgbdlab simulate: runs a scenario and writes a TUM dataset folder with full truth.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "apps/args.hpp"
#include "apps/commands.hpp"
#include "apps/preview.hpp"
#include "apps/progress.hpp"
#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/ply_io.hpp"
#include "sim/robot/speed_stats.hpp"
#include "sim/simulator.hpp"

namespace rgbdlab::apps {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"-o", "--output", true, false, "dataset folder to write (required; replaced only on success)"},
    {"--frames", "", true, false, "number of frames to keep (default: the scenario's / rig's)"},
    {"--seed", "", true, false, "seed of every random draw (default: the scenario's)"},
    {"--set", "", true, true, "override a scenario key, e.g. --set sensor.acquisition_hz=2"},
    {"--threads", "", true, false, "ray-casting threads (default: all cores; output is identical)"},
    {"--preview-frames", "", true, false, "frames in DATASET/preview.png (default 4; 0 = none)"},
};

std::string ObjectsYaml(const scenes::Scene& scene) {
  std::string text = "# object id -> name, static or dynamic (ids as in truth/labels)\nobjects:\n";
  for (const auto& o : scene.objects) {
    text += "  - {id: " + std::to_string(o.id) + ", name: \"" + o.name +
            "\", dynamic: " + (o.dynamic ? "true" : "false") + "}\n";
  }
  return text;
}

// v_max of the speed statistics: the robot's limit, or none for kinematic rigs
double MaxLinearMps(const sim::ScenarioConfig& scenario) {
  return scenario.rig.type == "robot" ? scenario.robot.max_linear_mps
                                      : std::numeric_limits<double>::quiet_NaN();
}

// 3DLM Tables 5.10 and 5.13 at the kept frames; a statistic that has no value is null
nlohmann::ordered_json SpeedJson(const sim::SpeedStats& s) {
  auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr;
  };
  nlohmann::ordered_json j;
  j["samples"] = s.samples;
  j["linear_mean_mps"] = number(s.linear_mean_mps);
  j["linear_std_mps"] = number(s.linear_std_mps);
  j["linear_above_half_max_pct"] = number(s.linear_above_half_max_pct);
  j["angular_mean_dps"] = number(s.angular_mean_dps);
  j["angular_std_dps"] = number(s.angular_std_dps);
  j["angular_above_10dps_pct"] = number(s.angular_above_10dps_pct);
  return j;
}

// frames shown in preview.png: spread over the run, or every 30th when the length is unknown
std::vector<long> PreviewIndices(long expected, int count) {
  std::vector<long> indices;
  for (int i = 0; i < count; ++i) {
    indices.push_back(
        expected > 1 ? std::lround(static_cast<double>(i) * (expected - 1) / std::max(count - 1, 1))
                     : 30L * i);
  }
  return indices;
}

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

  // load the scenario with the command line's overrides, then build the world
  std::vector<std::string> overrides = args->GetAll("--set");
  if (args->Has("--frames")) overrides.push_back("frames=" + *args->Get("--frames"));
  if (args->Has("--seed")) overrides.push_back("seed=" + *args->Get("--seed"));
  const std::string scenario_path = args->positionals[0];
  sim::ScenarioConfig scenario = sim::LoadScenario(scenario_path, overrides);
  const int threads = static_cast<int>(args->GetInt("--threads", 0));
  const int preview_frames = static_cast<int>(args->GetInt("--preview-frames", 4));
  sim::Simulator simulator(scenario, threads);
  io::DatasetWriter writer(*output, simulator.calibration());

  // run: frames stream straight into the dataset folder
  Progress progress("simulate: frames", simulator.expected_frames());
  const std::vector<long> wanted = PreviewIndices(simulator.expected_frames(), preview_frames);
  std::vector<Frame> preview;
  long done = 0;
  while (auto frame = simulator.Next()) {
    writer.Write(*frame);
    if (std::find(wanted.begin(), wanted.end(), done) != wanted.end()) {
      preview.push_back(std::move(*frame));
    }
    progress.Update(++done);
  }
  progress.Finish();
  if (done == 0) throw std::runtime_error(scenario_path + ": the scenario produced no frames");

  // the files that describe the run
  std::vector<std::uint16_t> ids;
  const scenes::TriangleMesh surface = scenes::StaticSurfaceWorld(simulator.scene(), &ids);
  io::PlyMesh ply;
  ply.vertices = surface.vertices;
  ply.triangles = surface.triangles;
  ply.face_ids = ids;
  io::WritePlyMesh(writer.staging_path() + "/scene.ply", ply);
  writer.WriteFile("objects.yaml", ObjectsYaml(simulator.scene()));
  writer.WriteFile(
      "scenario.yaml",
      "# " + scenario_path + " with every default filled in\n" + SaveYaml(simulator.config()));
  nlohmann::ordered_json meta;
  meta["rgbdlab_version"] = RGBDLAB_VERSION;
  meta["scenario"] = scenario_path;
  meta["seed"] = scenario.seed;
  meta["frames"] = done;
  meta["duration_s"] = NsToSeconds(simulator.FrameTimeNs(static_cast<int>(done - 1)));
  meta["wall_time_s"] = progress.elapsed_s();
  meta["speed"] =
      SpeedJson(sim::ComputeSpeedStats(simulator.body_speeds(), MaxLinearMps(scenario)));
  writer.WriteFile("meta.json", meta.dump(2) + "\n");
  if (!preview.empty()) WritePreview(writer.staging_path() + "/preview.png", preview);
  writer.Finish();
  std::printf("simulate: wrote %ld frames to %s\n", done, output->c_str());
  return 0;
}

}  // namespace rgbdlab::apps
