#pragma once

/// The simulator as a FrameSource, and the dataset folder (INTERFACE.md) it writes while it runs:
/// the frames through io::DatasetWriter, then scene.ply, objects.yaml, scenario.yaml, meta.json
/// and preview.png. Used by `rgbdlab simulate` and `rgbdlab run`.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/dataset.hpp"
#include "core/io/frame_source.hpp"
#include "core/types.hpp"

namespace rgbdlab::sim {
class Simulator;
}  // namespace rgbdlab::sim

namespace rgbdlab::eval {

/// A dataset folder being written from `simulator`'s frames; it replaces `path` in Finish() only.
class SimulatedDatasetWriter {
 public:
  /// `preview_frames` frames spread over the run go to preview.png (0 = no preview).
  /// @throws std::exception if the staging folder cannot be created.
  SimulatedDatasetWriter(std::string path, const sim::Simulator& simulator, int preview_frames);

  /// Writes the frame's images and poses; keeps a copy when it is a preview frame.
  void Write(const Frame& frame);

  /// The frame as a reader of this dataset will get it (io::DatasetWriter::Recorded).
  SensorFrame Recorded(SensorFrame frame) const { return writer_.Recorded(std::move(frame)); }

  /// Writes the files that describe the run and moves the folder into place.
  /// @throws std::exception if no frame was written or a file cannot be written.
  void Finish(const std::string& scenario_path, double wall_time_s);

  long frames() const { return frames_; }
  const std::string& path() const { return writer_.path(); }

 private:
  const sim::Simulator& simulator_;
  io::DatasetWriter writer_;
  std::vector<long> preview_indices_;
  std::vector<Frame> preview_;
  long frames_ = 0;
};

/// The simulator as a FrameSource: each kept frame is simulated, written to `dataset`, and
/// returned as a reader of that dataset will get it (SimulatedDatasetWriter::Recorded: depth on
/// the PNG's grid, poses as the TUM files print them), so that a pipeline fed from here gives
/// byte for byte what it gives on the dataset folder. The dataset is finished by its owner.
class SimulatorSource final : public io::FrameSource {
 public:
  /// Both are borrowed and must outlive the source; `dataset` must be writing `simulator`'s run.
  SimulatorSource(sim::Simulator& simulator, SimulatedDatasetWriter& dataset)
      : simulator_(simulator), dataset_(dataset) {}

  std::optional<SensorFrame> Next() override;
  /// The frames the scenario will emit, or 0 when only the rig knows (Simulator::expected_frames).
  std::size_t size_hint() const override;

 private:
  sim::Simulator& simulator_;
  SimulatedDatasetWriter& dataset_;
};

}  // namespace rgbdlab::eval
