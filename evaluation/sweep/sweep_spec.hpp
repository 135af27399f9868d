#pragma once

/// A parameter study: scenarios x pipelines x matrix x seeds, read from one YAML file and expanded
/// into points, each of which is one `rgbdlab run` process.
///
/// ```yaml
/// name: corridor_speeds              # optional; default: the file's stem
/// scenarios: [../../scenes/scenarios/corridor_3dlm.yaml]   # relative to this file
/// pipelines: [../../slam/configs/3dlm_icp.yaml]
/// matrix:                            # cartesian product, first key outermost, in file order
///   robot.max_linear_mps: [0.1, 0.2]         # scenario key (bare, or with a "scenario." prefix)
///   pipeline.mapper_3dlm.icp.max_iterations: [50, 500]   # pipeline key ("pipeline." prefix)
///   realtime: [false, true]                  # the run's --realtime flag
///   clock: [wall, modelled]                  # the run's --clock
/// seeds: [1, 2, 3]                   # optional; innermost loop; passed as the scenario's seed
/// set: [sensor.acquisition_hz=2]     # fixed overrides, same key rules as the matrix
/// realtime: false                    # --realtime for every run (unless the matrix sweeps it)
/// clock: modelled                    # --clock for every run: wall (default) or modelled
/// clock_model: ../clock_models/paper000_laptop.yaml   # --clock-model, relative to this file
/// timeout_s: 1800                    # wall-clock limit of each run
/// ```

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace rgbdlab::eval {

/// One swept key with its values, as YAML flow text (`0.1`, `true`, `[1, 2]`, `abc`).
struct MatrixAxis {
  std::string key;                  ///< Dotted key as written in the file.
  std::vector<std::string> values;  ///< In file order. @pre non-empty.
};

/// The parsed sweep file. Scenario and pipeline paths are absolute (the loader resolves relative
/// ones against the sweep file's folder).
struct SweepSpec {
  std::string name;                    ///< Study name; default: the file's stem.
  std::string source_path;             ///< The sweep file it was read from ("" if from text).
  std::vector<std::string> scenarios;  ///< Scenario YAML paths. @pre non-empty.
  std::vector<std::string> pipelines;  ///< Pipeline YAML paths. @pre non-empty.
  std::vector<MatrixAxis> matrix;      ///< Swept keys, in file order.
  std::vector<long long> seeds;        ///< Scenario seeds; empty = the scenario's own seed.
  std::vector<std::string> fixed;      ///< `key=value` overrides applied to every run.
  bool realtime = false;               ///< --realtime for every run, unless swept.
  std::string clock = "wall";          ///< --clock for every run, unless swept: wall or modelled.
  std::string clock_model;             ///< --clock-model (absolute), unless swept; "" for none.
  double timeout_s = 1800.0;           ///< Wall-clock limit of one run [s]. @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
};

/// Where an override goes.
enum class OverrideTarget { kScenario, kPipeline, kRealtime, kClock, kClockModel };

/// Classifies a dotted key: `pipeline.x` -> (kPipeline, "x"), `scenario.x` -> (kScenario, "x"),
/// `realtime` -> (kRealtime, "realtime"), `clock` -> (kClock, "clock"), `clock_model` ->
/// (kClockModel, "clock_model"), anything else -> (kScenario, key).
std::pair<OverrideTarget, std::string> ClassifyKey(const std::string& key);

/// One run of the study.
struct SweepPoint {
  int index = 0;                  ///< Position in the expansion, from 0.
  std::string run_id;             ///< Stable folder name: zero-padded index and a readable slug.
  std::string scenario;           ///< Scenario path.
  std::string pipeline;           ///< Pipeline path.
  std::optional<long long> seed;  ///< The seed override, if the sweep lists seeds.
  /// The matrix values of this point, one per MatrixAxis, in order (key, value text).
  std::vector<std::pair<std::string, std::string>> params;
  std::vector<std::string> scenario_overrides;  ///< `key=value` for the run's --set.
  std::vector<std::string> pipeline_overrides;  ///< `key=value` for the run's --pipeline-set.
  bool realtime = false;                        ///< The run's --realtime flag.
  std::string clock = "wall";                   ///< The run's --clock.
  std::string clock_model;                      ///< The run's --clock-model; "" for none.
  double timeout_s = 0.0;                       ///< Wall-clock limit [s].
  /// The earlier point with the same scenario and scenario overrides, which simulates the very
  /// dataset that this point needs (its index; std::nullopt for the first such point).
  std::optional<int> same_dataset_as;
};

/// Reads a sweep file; relative scenario and pipeline paths are resolved against its folder.
/// @throws std::exception naming the file and key for unknown keys, wrong types or missing lists.
SweepSpec LoadSweepSpec(const std::string& path);

/// Parses sweep YAML text; `where` names it in errors, `base_dir` resolves relative paths.
/// @throws std::exception as LoadSweepSpec.
SweepSpec ParseSweepSpec(const std::string& text,
                         const std::string& where,
                         const std::string& base_dir);

/// The number of points ExpandSweep() returns.
long long CountPoints(const SweepSpec& spec);

/// Expands the spec: scenarios (outermost), pipelines, matrix axes in file order, seeds
/// (innermost). Fixed overrides come first in each point's lists, then the matrix values, then
/// the seed, so a swept value wins over a fixed one. Points that differ only in the pipeline
/// side name the first of them in same_dataset_as. @throws std::exception if spec is invalid.
std::vector<SweepPoint> ExpandSweep(const SweepSpec& spec);

/// The argument list of `PROGRAM run SCENARIO -c PIPELINE -o OUTPUT_DIR [--realtime]
/// [--clock modelled --clock-model FILE] [--set k=v]... [--pipeline-set k=v]... [--reuse-dataset
/// DATASET]` for one point; argv[0] is `program`, and --reuse-dataset comes when `reuse_dataset` is
/// not empty.
std::vector<std::string> RunCommandLine(const SweepPoint& point,
                                        const std::string& program,
                                        const std::string& output_dir,
                                        const std::string& reuse_dataset = "");

}  // namespace rgbdlab::eval
