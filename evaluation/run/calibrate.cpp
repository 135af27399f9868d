#include "evaluation/run/calibrate.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "evaluation/run/run_loop.hpp"
#include "evaluation/run/simulator_source.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

// simulates the run's scenario into `dataset`
void SimulateDataset(const CalibrationRun& run, int threads, const std::string& dataset) {
  const sim::ScenarioConfig scenario =
      sim::LoadScenario(run.scenario, {"frames=" + std::to_string(run.frames)});
  sim::Simulator simulator(scenario, threads);
  SimulatedDatasetWriter writer(dataset, simulator, 0);
  SimulatorSource source(simulator, writer);
  while (source.Next()) {
  }
  writer.Finish(run.scenario, 0.0);
}

// every processed frame but the first of one pipeline over `dataset`, at its least time over
// `repeats` runs
std::vector<ClockSample> PipelineSamples(const std::string& pipeline_path,
                                         const std::string& dataset,
                                         int repeats) {
  const auto config = LoadYaml<slam::PipelineConfig>(pipeline_path);
  std::vector<ClockSample> samples;
  for (int r = 0; r < repeats; ++r) {
    io::DatasetReader reader(dataset);
    slam::Pipeline pipeline(config);
    const RunResult run = RunPipeline(reader, pipeline, RunOptions{});
    std::vector<ClockSample> these;
    for (const slam::FrameStats& frame : run.frames) {
      if (frame.decision == slam::FrameDecision::kDropped || frame.time_ms < 0.0) continue;
      these.push_back({frame.work, frame.time_ms});
    }
    if (!these.empty()) these.erase(these.begin());
    if (r == 0) {
      samples = std::move(these);
    } else {
      for (size_t i = 0; i < samples.size() && i < these.size(); ++i) {
        samples[i].time_ms = std::min(samples[i].time_ms, these[i].time_ms);
      }
    }
  }
  return samples;
}

}  // namespace

std::vector<CalibrationRun> ShippedCalibrationRuns(const std::string& source_dir) {
  const fs::path root(source_dir);
  const auto scenario = [&](const char* name) {
    return (root / "scenes/scenarios" / name).string();
  };
  const auto pipeline = [&](const char* name) {
    return (root / "slam/configs" / name).string();
  };
  const std::vector<std::string> paper000 = {pipeline("rgbd_icp_raw.yaml"),
                                             pipeline("rgbd_icp_random.yaml"),
                                             pipeline("rgbd_icp_bionic.yaml")};
  return {
      {scenario("lab_turntable_15.yaml"), paper000, 40},
      {scenario("lab_desk_pair.yaml"), paper000, 2},
      {scenario("corridor_3dlm.yaml"),
       {pipeline("3dlm_icp.yaml"), pipeline("3dlm_sacia_icp.yaml")},
       12},
  };
}

ClockModel Calibrate(const CalibrationSpec& spec) {
  if (spec.repeats < 1) throw std::invalid_argument("CalibrationSpec::repeats must be >= 1");
  std::error_code ec;
  fs::create_directories(spec.work_dir, ec);
  if (ec) throw std::runtime_error(spec.work_dir + ": cannot create folder: " + ec.message());
  std::vector<ClockSample> samples;
  try {
    for (size_t k = 0; k < spec.runs.size(); ++k) {
      const CalibrationRun& run = spec.runs[k];
      const std::string dataset =
          (fs::path(spec.work_dir) / ("dataset" + std::to_string(k))).string();
      SimulateDataset(run, spec.threads, dataset);
      for (const std::string& pipeline : run.pipelines) {
        const std::vector<ClockSample> these = PipelineSamples(pipeline, dataset, spec.repeats);
        samples.insert(samples.end(), these.begin(), these.end());
        if (spec.log) {
          spec.log(fs::path(run.scenario).stem().string() + " x " +
                   fs::path(pipeline).stem().string() + ": " + std::to_string(these.size()) +
                   " frames");
        }
      }
    }
  } catch (...) {
    fs::remove_all(spec.work_dir, ec);
    throw;
  }
  fs::remove_all(spec.work_dir, ec);
  return FitClockModel(samples);
}

}  // namespace rgbdlab::eval
