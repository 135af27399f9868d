#include "evaluation/run/simulator_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/config_io.hpp"
#include "core/io/ply_io.hpp"
#include "evaluation/run/preview.hpp"
#include "sim/robot/speed_stats.hpp"
#include "sim/simulator.hpp"

namespace rgbdlab::eval {
namespace {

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

SimulatedDatasetWriter::SimulatedDatasetWriter(std::string path,
                                               const sim::Simulator& simulator,
                                               int preview_frames)
    : simulator_(simulator),
      writer_(std::move(path), simulator.calibration()),
      preview_indices_(PreviewIndices(simulator.expected_frames(), preview_frames)) {}

void SimulatedDatasetWriter::Write(const Frame& frame) {
  writer_.Write(frame);
  if (std::find(preview_indices_.begin(), preview_indices_.end(), frames_) !=
      preview_indices_.end()) {
    preview_.push_back(frame);
  }
  ++frames_;
}

void SimulatedDatasetWriter::Finish(const std::string& scenario_path, double wall_time_s) {
  if (frames_ == 0) throw std::runtime_error(scenario_path + ": the scenario produced no frames");

  // the static surface for map scoring, with the object id of every triangle
  std::vector<std::uint16_t> ids;
  const scenes::TriangleMesh surface = scenes::StaticSurfaceWorld(simulator_.scene(), &ids);
  io::PlyMesh ply;
  ply.vertices = surface.vertices;
  ply.triangles = surface.triangles;
  ply.face_ids = ids;
  io::WritePlyMesh(writer_.staging_path() + "/scene.ply", ply);

  // the files that describe the run
  const sim::ScenarioConfig& scenario = simulator_.config();
  writer_.WriteFile("objects.yaml", ObjectsYaml(simulator_.scene()));
  writer_.WriteFile("scenario.yaml",
                    "# " + scenario_path + " with every default filled in\n" + SaveYaml(scenario));
  nlohmann::ordered_json meta;
  meta["rgbdlab_version"] = RGBDLAB_VERSION;
  meta["scenario"] = scenario_path;
  meta["seed"] = scenario.seed;
  meta["frames"] = frames_;
  meta["duration_s"] = NsToSeconds(simulator_.FrameTimeNs(static_cast<int>(frames_ - 1)));
  meta["wall_time_s"] = wall_time_s;
  meta["speed"] =
      SpeedJson(sim::ComputeSpeedStats(simulator_.body_speeds(), MaxLinearMps(scenario)));
  writer_.WriteFile("meta.json", meta.dump(2) + "\n");
  if (!preview_.empty()) WritePreview(writer_.staging_path() + "/preview.png", preview_);
  writer_.Finish();
}

std::optional<SensorFrame> SimulatorSource::Next() {
  std::optional<Frame> frame = simulator_.Next();
  if (!frame) return std::nullopt;
  dataset_.Write(*frame);
  return dataset_.Recorded(std::move(frame->sensors));
}

std::size_t SimulatorSource::size_hint() const {
  return static_cast<std::size_t>(std::max(simulator_.expected_frames(), 0));
}

}  // namespace rgbdlab::eval
