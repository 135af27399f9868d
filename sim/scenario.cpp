#include "sim/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "core/config_io.hpp"

namespace rgbdlab::sim {

namespace fs = std::filesystem;

std::optional<std::string> SensorSetup::Validate() const {
  if (auto e = kinect.Validate()) return e;
  if (auto e = accelerometer.Validate()) return "sensor.accelerometer: " + *e;
  if (!(acquisition_hz > 0.0)) return "sensor.acquisition_hz must be > 0";
  const double ratio = kinect.frame_rate_hz / acquisition_hz;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
    return "sensor.acquisition_hz must divide the sensor's frame_rate_hz (" +
           std::to_string(kinect.frame_rate_hz) + ")";
  }
  return std::nullopt;
}

std::optional<std::string> DatasetSetup::Validate() const {
  if (!(start_time >= 0.0 && start_time < 1e10)) {
    return "dataset.start_time must be a number of seconds in [0, 1e10)";
  }
  return std::nullopt;
}

TimestampNs DatasetSetup::start_ns() const {
  return std::llround(start_time * 1e6) * 1000;
}

std::optional<std::string> ScenarioConfig::Validate() const {
  if (scene.empty()) return "scenario key 'scene' is required (path of a scene YAML file)";
  if (frames < 0) return "ScenarioConfig::frames must be >= 0";
  if (auto e = sensor.Validate()) return e;
  if (auto e = dataset.Validate()) return e;
  if (auto e = rig.Validate()) return "rig: " + *e;
  if (rig.type == "robot") {
    if (auto e = robot.Validate()) return "robot: " + *e;
  }
  return std::nullopt;
}

ScenarioConfig LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  ScenarioConfig config = LoadYaml<ScenarioConfig>(path, overrides);
  const fs::path base = fs::absolute(path).parent_path();
  auto resolve = [&](std::string* p, const char* key) {
    if (p->empty()) return;
    const fs::path resolved = fs::path(*p).is_absolute() ? fs::path(*p) : base / *p;
    if (!fs::exists(resolved)) {
      throw std::invalid_argument(path + ": key '" + key +
                                  "': file not found: " + resolved.string());
    }
    *p = fs::weakly_canonical(resolved).string();
  };
  resolve(&config.scene, "scene");
  resolve(&config.rig.file, "rig.file");
  return config;
}

}  // namespace rgbdlab::sim
