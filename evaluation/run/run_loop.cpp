#include "evaluation/run/run_loop.hpp"

#include <stdexcept>

#include "evaluation/run/result_folder.hpp"

namespace rgbdlab::eval {
namespace {

// the frames.csv row of a frame that arrived while the pipeline was busy
slam::FrameStats DroppedFrame(const SensorFrame& frame) {
  slam::FrameStats stats;
  stats.index = frame.index;
  stats.stamp_ns = frame.stamp_ns;
  stats.decision = slam::FrameDecision::kDropped;
  return stats;
}

}  // namespace

const char* ToString(Clock clock) {
  return clock == Clock::kModelled ? "modelled" : "wall";
}

Clock ParseClock(const std::string& text, const std::string& where) {
  if (text == "wall") return Clock::kWall;
  if (text == "modelled") return Clock::kModelled;
  throw std::invalid_argument(where + ": expected wall or modelled, got '" + text + "'");
}

std::optional<std::string> RunOptions::Validate() const {
  if (!(slowdown > 0.0)) return "RunOptions::slowdown must be > 0";
  if (auto e = clock_model.Validate()) return "RunOptions::clock_model: " + *e;
  return std::nullopt;
}

RunResult RunPipeline(io::FrameSource& source,
                      slam::Pipeline& pipeline,
                      const RunOptions& options) {
  if (const auto error = options.Validate()) throw std::invalid_argument(*error);
  const long expected = static_cast<long>(source.size_hint());

  // each frame, unless it arrives while the pipeline is busy, goes to the pipeline
  RunResult result;
  result.clock = options.clock;
  if (options.clock == Clock::kModelled) result.clock_model = options.clock_model.name;
  if (options.progress) options.progress(0, expected);
  std::optional<TimestampNs> busy_until_ns;
  while (auto frame = source.Next()) {
    const TimestampNs arrival_ns = frame->stamp_ns;
    if (options.realtime && busy_until_ns && arrival_ns < *busy_until_ns) {
      result.frames.push_back(DroppedFrame(*frame));
    } else {
      slam::FrameStats stats = pipeline.Process(*frame);
      if (options.clock == Clock::kModelled) {
        stats.time_ms = ModelledFrameMs(options.clock_model, stats.work);
      }
      stats.time_ms *= options.slowdown;
      busy_until_ns = arrival_ns + static_cast<TimestampNs>(stats.time_ms * 1e6);
      result.frames.push_back(stats);
    }
    if (options.progress) options.progress(static_cast<long>(result.frames.size()), expected);
  }

  // the trajectory and map of the whole run
  result.estimate = pipeline.Finish();
  return result;
}

Evaluation EvaluateRun(const std::string& dataset_dir,
                       const RunResult& run,
                       const EvaluateConfig& config) {
  ResultContents contents = ResultAsWritten(run.estimate, run.frames);
  contents.clock = ToString(run.clock);
  contents.clock_model = run.clock_model;
  return Evaluate(dataset_dir, contents, config);
}

}  // namespace rgbdlab::eval
