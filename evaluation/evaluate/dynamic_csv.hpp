#pragma once

/// RESULT/dynamic.csv and RESULT/dynamic_masks/ (the dynamic-object elimination of the dyn_*
/// pipelines, paper 002), and their scores against the dataset's truth labels.
///
/// dynamic.csv: the header `timestamp,dropped,masked_pixels,detector_ms,boxes`, then one row per
/// frame the pipeline saw: the stamp (as frames.csv), 1 when the frame was dropped, the depth
/// pixels masked, the detector's wall time [ms], and its boxes as `x y width height score`
/// separated by `;` (empty without boxes). A frame with masked pixels has its mask in
/// dynamic_masks/<timestamp>.png (16-bit, 1 = masked, the depth image's size).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "evaluation/metrics/detection.hpp"

namespace rgbdlab::eval {

inline constexpr const char* kDynamicCsvHeader =
    "timestamp,dropped,masked_pixels,detector_ms,boxes";

/// One row of dynamic.csv, with its mask.
struct DynamicRow {
  TimestampNs stamp_ns = 0;
  bool dropped = false;
  int masked_pixels = 0;
  double detector_ms = 0.0;
  std::vector<ScoredBox> boxes;
  std::vector<std::uint8_t> mask;  ///< 1 = masked; empty when nothing was masked.
};

/// The text of dynamic.csv (masks are not in it).
std::string FormatDynamicCsv(const std::vector<DynamicRow>& rows);
/// The path of a row's mask inside the result folder: dynamic_masks/<timestamp>.png.
std::string DynamicMaskPath(TimestampNs stamp_ns);

/// The rows of dynamic.csv's text (without masks); `where` names it in errors.
/// @throws std::invalid_argument naming `where` and the line when the text is malformed.
std::vector<DynamicRow> ParseDynamicCsv(const std::string& csv_text, const std::string& where);
/// Reads RESULT/dynamic.csv and the masks of its rows with masked pixels.
/// @throws std::exception naming the file and line when one is missing or malformed.
std::vector<DynamicRow> ReadDynamicResult(const std::string& result_dir);

/// metrics.json `dynamic`.
struct DynamicStats {
  DetectionStats detection;      ///< Boxes against the people's true boxes, per frame.
  double detector_ms_mean = -1;  ///< Over the frames the detector ran on [ms].
  int frames_dropped = 0;
  /// Masked pixels that see a static object in truth/labels [px], and their share of the static
  /// pixels of the frames the stage saw.
  long long static_pixels_masked = 0;
  double static_pixels_masked_share = -1;
  /// Pixels of dynamic objects in the frames that reached the mapper, not masked [px], and their
  /// share of all dynamic pixels of the frames the stage saw.
  long long dynamic_pixels_mapped = 0;
  double dynamic_pixels_mapped_share = -1;
};

/// A person's true box needs this many pixels of its id in truth/labels [px].
inline constexpr int kMinPersonPixels = 200;

/// Scores the rows against DATASET/truth/labels (the frame of each row found by its stamp in
/// depth.txt) and the dynamic ids of objects.yaml.
/// @throws std::exception naming the file when a label image is missing or of another size.
DynamicStats ScoreDynamic(const std::string& dataset_dir,
                          const std::vector<DynamicRow>& rows,
                          const std::vector<int>& dynamic_ids);

}  // namespace rgbdlab::eval
