#include "evaluation/run/run_folder.hpp"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "evaluation/run/result_folder.hpp"
#include "evaluation/run/simulator_source.hpp"
#include "sim/simulator.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json RunJson(const RunFolderSpec& spec, long frames, double wall_s) {
  nlohmann::ordered_json j;
  j["rgbdlab_version"] = RGBDLAB_VERSION;
  j["scenario"] = spec.scenario_path;
  j["pipeline"] = spec.config_path;
  j["scenario_overrides"] = spec.scenario_overrides;
  j["pipeline_overrides"] = spec.pipeline_overrides;
  j["realtime"] = spec.run.realtime;
  j["slowdown"] = spec.run.slowdown;
  j["clock"] = ToString(spec.run.clock);
  if (spec.run.clock == Clock::kModelled) j["clock_model"] = spec.run.clock_model.name;
  j["frames"] = frames;
  j["wall_s"] = wall_s;
  return j;
}

// `from` as `to`: its files hard-linked (copied where links cannot be made), then swapped in
void LinkDataset(const std::string& from, const std::string& to) {
  StagedFolder staged(to, io::OutputKind::kDataset);
  std::error_code ec;
  fs::copy(from,
           staged.staging_path(),
           fs::copy_options::recursive | fs::copy_options::create_hard_links,
           ec);
  if (ec) {
    fs::remove_all(staged.staging_path(), ec);
    fs::copy(from, staged.staging_path(), fs::copy_options::recursive, ec);
    if (ec)
      throw std::runtime_error(from + ": cannot copy the dataset to " + to + ": " + ec.message());
  }
  staged.Commit();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::optional<std::string> WhyNotSameDataset(const std::string& dataset,
                                             const sim::ScenarioConfig& scenario) {
  const fs::path root(dataset);
  if (!fs::exists(root / "scenario.yaml") || !fs::exists(root / "meta.json")) {
    return dataset + " is not a simulated dataset (no scenario.yaml or meta.json)";
  }
  const std::string text = io::ReadTextFile((root / "scenario.yaml").string());
  const size_t body = text.find('\n');  // after the comment line, which names the scenario file
  if (body == std::string::npos ||
      text.compare(body + 1, std::string::npos, SaveYaml(scenario)) != 0) {
    return dataset + " was made by another scenario or other overrides";
  }
  try {
    const auto meta = nlohmann::json::parse(io::ReadTextFile((root / "meta.json").string()));
    if (meta.value("rgbdlab_version", "") != RGBDLAB_VERSION) {
      return dataset + " was made by another version of rgbdlab";
    }
  } catch (const nlohmann::json::exception& e) {
    return dataset + "/meta.json: " + e.what();
  }
  return std::nullopt;
}

RunFolderResult RunInFolder(const sim::ScenarioConfig& scenario,
                            const slam::PipelineConfig& config,
                            const RunFolderSpec& spec,
                            const std::string& output) {
  if (const auto error = spec.run.Validate()) throw std::invalid_argument(*error);
  if (const auto error = spec.evaluate.Validate()) throw std::invalid_argument(*error);
  slam::Pipeline pipeline(config);
  std::optional<sim::Simulator> simulator;
  if (!spec.reuse_dataset) simulator.emplace(scenario, spec.threads);

  // the run folder: dataset/ and result/ are staged beside their final place
  std::error_code ec;
  fs::create_directories(output, ec);
  if (ec) throw std::runtime_error(output + ": cannot create folder: " + ec.message());
  const std::string dataset_dir = (fs::path(output) / "dataset").string();
  std::optional<io::DatasetReader> reused;
  std::optional<SimulatedDatasetWriter> dataset;
  std::optional<SimulatorSource> simulated;
  if (spec.reuse_dataset) {
    LinkDataset(*spec.reuse_dataset, dataset_dir);
    reused.emplace(dataset_dir);
  } else {
    dataset.emplace(dataset_dir, *simulator, spec.preview_frames);
    simulated.emplace(*simulator, *dataset);
  }
  StagedFolder result((fs::path(output) / "result").string());

  // run: each frame is simulated and written to the dataset, or read from the reused one
  RunFolderResult out;
  const auto start = std::chrono::steady_clock::now();
  io::FrameSource& source = reused ? static_cast<io::FrameSource&>(*reused) : *simulated;
  out.run = RunPipeline(source, pipeline, spec.run);
  out.wall_s = SecondsSince(start);
  if (dataset) dataset->Finish(spec.scenario_path, out.wall_s);

  // the result folder and its metrics, scored in memory, then both move into place
  WriteResultFiles(result, out.run.estimate, out.run.frames, config, spec.config_path);
  if (spec.run.clock == Clock::kModelled) {
    io::WriteFileAtomic(result.File("clock_model.yaml"), SaveYaml(spec.run.clock_model));
  }
  out.evaluation = EvaluateRun(dataset_dir, out.run, spec.evaluate);
  WriteMetricsJson(result.File("metrics.json"), out.evaluation);
  WriteMapErrorPly(result.File("map_error.ply"), out.evaluation);
  result.Commit();
  const long frames = static_cast<long>(out.run.frames.size());
  io::WriteFileAtomic((fs::path(output) / "run.json").string(),
                      RunJson(spec, frames, SecondsSince(start)).dump(2) + "\n");
  return out;
}

}  // namespace rgbdlab::eval
