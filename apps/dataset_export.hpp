#pragma once

/// Writes a simulated dataset folder (INTERFACE.md) while a simulator runs: the frames through
/// io::DatasetWriter, then scene.ply, objects.yaml, scenario.yaml, meta.json and preview.png.
/// Shared by `rgbdlab simulate` and `rgbdlab run`.

#include <string>
#include <utility>
#include <vector>

#include "core/io/dataset.hpp"
#include "core/types.hpp"

namespace rgbdlab::sim {
class Simulator;
}  // namespace rgbdlab::sim

namespace rgbdlab::apps {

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

}  // namespace rgbdlab::apps
