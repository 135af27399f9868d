#pragma once

/// `rgbdlab calibrate`: the unit costs of the modelled clock fitted on the machine at hand. Short
/// shipped runs (simulated once, each pipeline run over the dataset `repeats` times) give every
/// processed frame's work counts and wall time; FitClockModel fits the costs to them.

#include <functional>
#include <string>
#include <vector>

#include "evaluation/run/clock_model.hpp"

namespace rgbdlab::eval {

/// One calibration run: a scenario cut to `frames` frames, through each of `pipelines`.
struct CalibrationRun {
  std::string scenario;                ///< Scenario file.
  std::vector<std::string> pipelines;  ///< Pipeline files.
  int frames = 0;                      ///< Frames kept [1]. @pre >= 2.
};

/// The shipped runs, paths under `source_dir` (the checkout): lab_turntable_15 (40 frames) and
/// lab_desk_pair through paper 000's rgbd_icp_raw / random / bionic, corridor_3dlm (12 frames at
/// 2 Hz) through 3dlm_icp and 3dlm_sacia_icp: every count but loop_candidates occurs.
std::vector<CalibrationRun> ShippedCalibrationRuns(const std::string& source_dir);

/// What Calibrate() needs.
struct CalibrationSpec {
  std::vector<CalibrationRun> runs;
  std::string work_dir;  ///< Where the datasets are simulated (removed afterwards).
  /// Each pipeline runs this many times over its dataset; a frame's time is its least (the
  /// work is the same each time; the least is the least disturbed by other load) [1]. @pre >= 1.
  int repeats = 2;
  int threads = 0;  ///< Ray-casting threads of the simulation, 0 = all cores [1].
  /// Called with a line for people after each pipeline run; may be empty.
  std::function<void(const std::string&)> log;
};

/// Runs the calibration runs and fits the clock model on their frames (each pipeline run's first
/// processed frame left out: it allocates what later frames reuse).
/// @throws std::exception naming the file when a scenario or pipeline cannot be read.
ClockModel Calibrate(const CalibrationSpec& spec);

}  // namespace rgbdlab::eval
