#pragma once

/// The output rule that every command follows (INTERFACE.md, "Outputs"): `-o` may name a new path,
/// or a folder of the same kind that rgbdlab wrote before, recognised by its marker file
/// `.rgbdlab` (or, for folders written before the marker existed, by the files only that kind
/// holds). Anything else is refused with a one-line error and never replaced, and an output may
/// not be an input, lie inside one, or hold one. Writers stage beside the destination and swap
/// the whole folder in (io::DatasetWriter, eval::StagedFolder).

#include <string>
#include <vector>

namespace rgbdlab::io {

/// The kinds of folder rgbdlab writes and may replace.
enum class OutputKind {
  kDataset,  ///< `simulate` (and `run`'s RUN/dataset): depth.txt, calibration.yaml, meta.json.
  kResult,   ///< `slam` (and `run`'s RUN/result): trajectory.txt, frames.csv, pipeline.yaml.
  kReport,   ///< `report`: report.md.
  kExport,   ///< `export`: another system's layout (its marker alone tells it).
};

/// The marker file's name inside every folder rgbdlab writes.
inline constexpr const char* kOutputMarker = ".rgbdlab";

/// "dataset", "result", "report" or "export": the word the marker file holds.
const char* ToString(OutputKind kind);

/// Refuses `output` unless it is a new path, an empty folder, or a folder of `kind` that rgbdlab
/// wrote (its marker names `kind`, or it has no marker and holds the files only `kind` holds).
/// `input_folders` may be neither equal to `output`, nor inside it, nor hold it; `input_files`
/// may not be `output` (they are read before anything is written, so they may lie inside it).
/// @throws std::invalid_argument with one line naming `output` and why.
void CheckOutputFolder(const std::string& output,
                       OutputKind kind,
                       const std::vector<std::string>& input_folders = {},
                       const std::vector<std::string>& input_files = {});

/// Writes the marker file of `kind` into `folder`. @throws std::exception naming the path.
void WriteOutputMarker(const std::string& folder, OutputKind kind);

/// Cleans up after a process that was killed while writing `path`: removes its staging folders
/// (`PATH.partialPID`) and, where it died between moving the old folder aside and the new one in,
/// moves the old folder (`PATH.oldPID`) back. Only siblings of processes that no longer run are
/// touched, so a concurrent writer keeps its staging folder.
void RemoveStaleStaging(const std::string& path);

/// True when `inner` is `outer` or lies inside it (paths made absolute and normalised, symbolic
/// links resolved where they exist).
bool IsSameOrInside(const std::string& inner, const std::string& outer);

}  // namespace rgbdlab::io
