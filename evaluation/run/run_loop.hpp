#pragma once

/// The run loop as a library: frames from a FrameSource (the simulator, a dataset folder, later a
/// live device) through a SLAM pipeline, with the real-time rule of `rgbdlab run --realtime`, and
/// the result in memory. EvaluateRun() scores that result against a dataset's truth without
/// writing it (evaluation/run/result_folder.hpp writes it).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/io/frame_source.hpp"
#include "evaluation/evaluate/evaluate.hpp"
#include "evaluation/run/clock_model.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::eval {

/// How long the pipeline is busy with a frame, for the real-time rule.
enum class Clock {
  /// The wall time Pipeline::Process measured (FrameStats::time_ms), times RunOptions::slowdown:
  /// which frames are dropped depends on the machine and its load.
  kWall,
  /// The frame's counted work priced by RunOptions::clock_model (ModelledFrameMs), times
  /// slowdown: the same frames are dropped on any machine.
  kModelled,
};

/// "wall" or "modelled".
const char* ToString(Clock clock);
/// The clock named "wall" or "modelled". @throws std::invalid_argument naming `where` otherwise.
Clock ParseClock(const std::string& text, const std::string& where);

/// Parameters of RunPipeline().
struct RunOptions {
  /// Replay the sensor clock in virtual time (nothing sleeps): frame i arrives at its stamp; the
  /// pipeline is busy from a frame's arrival for that frame's time (see `clock`); a frame that
  /// arrives while it is busy is not processed and is recorded as `dropped`. False: every frame
  /// is processed.
  bool realtime = false;
  Clock clock = Clock::kWall;  ///< What a frame's time is (FrameStats::time_ms reports it).
  ClockModel clock_model;      ///< The unit costs of Clock::kModelled.
  /// Every measured frame time is multiplied by this before the real-time rule is applied, and
  /// FrameStats::time_ms reports the product (the emulated computer's time) [1]. @pre > 0.
  double slowdown = 1.0;
  /// Called before the first frame (done = 0) and after each input frame, with the input frames
  /// done so far and FrameSource::size_hint() (0 when unknown); may be empty.
  std::function<void(long done, long expected)> progress;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
};

/// What RunPipeline() returns: the rows of frames.csv and the pipeline's estimate.
struct RunResult {
  std::vector<slam::FrameStats> frames;  ///< One per input frame, dropped ones included.
  slam::Estimate estimate;               ///< Pipeline::Finish() after the last frame.
  Clock clock = Clock::kWall;            ///< The clock the frames' time_ms are on.
  std::string clock_model;               ///< Its model's name with Clock::kModelled, else "".
};

/// Feeds every frame of `source` to `pipeline` (except those the real-time rule drops), then
/// finishes the pipeline. An empty source gives no frames and the estimate of no input.
/// @throws std::exception for invalid options, or what the source or the pipeline throws.
RunResult RunPipeline(io::FrameSource& source, slam::Pipeline& pipeline, const RunOptions& options);

/// Scores `run` against the truth of `dataset_dir` in memory: Evaluate() on ResultAsWritten(), so
/// the metrics are those EvaluateFolders() gives once the result folder is written.
Evaluation EvaluateRun(const std::string& dataset_dir,
                       const RunResult& run,
                       const EvaluateConfig& config = {});

}  // namespace rgbdlab::eval
