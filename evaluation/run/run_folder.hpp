#pragma once

/// The run folder of `rgbdlab run`: a scenario simulated (or a dataset it made before reused) and
/// streamed through a pipeline by RunPipeline(), then scored in memory:
///   RUN/dataset/  the dataset folder of INTERFACE.md, as `rgbdlab simulate` writes it
///   RUN/result/   the result folder (WriteResultFiles), metrics.json and map_error.ply, and
///                 clock_model.yaml (the unit costs) when the modelled clock timed the frames
///   RUN/run.json  how the run was made: scenario, pipeline, overrides, realtime, slowdown, clock
/// Each part is replaced only on success.

#include <optional>
#include <string>
#include <vector>

#include "evaluation/evaluate/evaluate.hpp"
#include "evaluation/run/run_loop.hpp"
#include "sim/scenario.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::eval {

/// How RunInFolder() makes a run folder (the options of `rgbdlab run`).
struct RunFolderSpec {
  std::string scenario_path;  ///< The scenario file: named in scenario.yaml, meta.json, run.json.
  std::string config_path;    ///< The pipeline file: named in pipeline.yaml and run.json.
  std::vector<std::string> scenario_overrides;  ///< Recorded in run.json.
  std::vector<std::string> pipeline_overrides;  ///< Recorded in run.json.
  /// A dataset this scenario made before (see WhyNotSameDataset), hard-linked as RUN/dataset
  /// instead of simulating again; std::nullopt simulates.
  std::optional<std::string> reuse_dataset;
  int threads = 0;         ///< Ray-casting threads, 0 = all cores (output is identical) [1].
  int preview_frames = 4;  ///< Frames in RUN/dataset/preview.png [1].
  RunOptions run;          ///< Real time, slowdown, progress.
  EvaluateConfig evaluate;
};

/// What RunInFolder() did.
struct RunFolderResult {
  RunResult run;          ///< The frames and the estimate.
  Evaluation evaluation;  ///< Its metrics (RUN/result/metrics.json).
  double wall_s = 0.0;    ///< Wall time of the frames' loop [s].
};

/// Makes `output` (created when missing) as the file comment says: simulates `scenario` (or links
/// `spec.reuse_dataset`), runs `config`'s pipeline over its frames as the dataset holds them, and
/// scores the result in memory (EvaluateRun).
/// @throws std::exception naming the file or folder when something cannot be read or written.
RunFolderResult RunInFolder(const sim::ScenarioConfig& scenario,
                            const slam::PipelineConfig& config,
                            const RunFolderSpec& spec,
                            const std::string& output);

/// Why `dataset` is not the dataset that `scenario` makes, or std::nullopt when it is: its
/// scenario.yaml holds the same scenario, every default filled in, and its meta.json this version
/// of rgbdlab (scene files are trusted to be unchanged in between, as within one sweep).
std::optional<std::string> WhyNotSameDataset(const std::string& dataset,
                                             const sim::ScenarioConfig& scenario);

}  // namespace rgbdlab::eval
