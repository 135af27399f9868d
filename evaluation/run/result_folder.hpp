#pragma once

/// The result folder of INTERFACE.md (trajectory.txt, map.ply, frames.csv, pipeline.yaml; loops.csv
/// and map.bt with a back end), written beside its destination and moved into place at the end,
/// and the same result in memory as evaluation reads those files back (ResultAsWritten).
/// Used by `rgbdlab slam` and `rgbdlab run`.

#include <string>
#include <vector>

#include "core/io/output_folder.hpp"
#include "evaluation/evaluate/evaluate.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace rgbdlab::eval {

/// A folder written beside its destination and moved into place by Commit(), so a failed run
/// leaves an older result untouched (as io::DatasetWriter does for datasets). It follows the
/// output rule (io::CheckOutputFolder): the destination is a new path or a folder of `kind` that
/// rgbdlab wrote, and the committed folder carries the marker of `kind`.
class StagedFolder {
 public:
  /// Refuses a destination that the output rule refuses, removes the staging folders that killed
  /// runs left beside it (io::RemoveStaleStaging), then creates its own.
  /// @throws std::invalid_argument naming the path if the output rule refuses it;
  ///         std::exception if the staging folder cannot be created.
  explicit StagedFolder(std::string path, io::OutputKind kind = io::OutputKind::kResult);
  ~StagedFolder();  ///< Removes the staging folder unless Commit() ran.
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  /// Path of `name` inside the staging folder.
  std::string File(const std::string& name) const;
  /// Writes the marker, then swaps the staging folder into place; an old folder goes only once
  /// the new one is there.
  /// @throws std::exception naming the path if a rename fails.
  void Commit();

  const std::string& path() const { return path_; }
  const std::string& staging_path() const { return staging_; }

 private:
  std::string path_;
  io::OutputKind kind_;
  std::string staging_;
  bool committed_ = false;
};

/// RESULT/frames.csv: the header and one row per input frame (INTERFACE.md).
std::string FramesCsv(const std::vector<slam::FrameStats>& frames);

/// RESULT/loops.csv: one row per loop closure the back end tried (INTERFACE.md): the two
/// keyframes' stamps and frame indices, the estimate T_from_to (the newer camera in the older's;
/// TUM order t, q), the fit, accepted or rejected, and why.
std::string LoopsCsv(const std::vector<slam::LoopRecord>& loops);

/// One line: how many frames got which decision, and the mean time per frame.
std::string FramesSummary(const std::vector<slam::FrameStats>& frames);

/// Writes trajectory.txt, map.ply, frames.csv, pipeline.yaml (and with a back end loops.csv and
/// map.bt, OctoMap's binary occupancy octree) into `folder` (not committed). `config_path` names
/// the config file in pipeline.yaml's header comment.
void WriteResultFiles(const StagedFolder& folder,
                      const slam::Estimate& estimate,
                      const std::vector<slam::FrameStats>& frames,
                      const slam::PipelineConfig& config,
                      const std::string& config_path);

/// What Evaluate() reads back from the files WriteResultFiles() writes for `estimate` and
/// `frames`, without writing them: the poses rounded as trajectory.txt prints them
/// (io::RecordedTumPose), the map points as map.ply's floats, and the rows of frames.csv,
/// loops.csv and covariance.csv as they parse back from their text (fitness, times, loop estimates
/// and covariances rounded as printed). So Evaluate(dataset, ResultAsWritten(...)) gives the
/// metrics.json and map_error.ply bytes that EvaluateFolders() gives on the written folder.
ResultContents ResultAsWritten(const slam::Estimate& estimate,
                               const std::vector<slam::FrameStats>& frames);

}  // namespace rgbdlab::eval
