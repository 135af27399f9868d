#include "evaluation/evaluate/dynamic_csv.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/csv_fields.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;
using csv::Fail;

// "x y width height score;..." of one row
std::vector<ScoredBox> ParseBoxes(const std::string& text, const std::string& where, int line) {
  std::vector<ScoredBox> boxes;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ';')) {
    std::istringstream in(item);
    ScoredBox b;
    std::string rest;
    if (!(in >> b.x >> b.y >> b.width >> b.height >> b.score) || (in >> rest) || b.width < 0 ||
        b.height < 0) {
      Fail(where, line, "box \"" + item + "\" is not \"x y width height score\"");
    }
    boxes.push_back(b);
  }
  return boxes;
}

// the true box of each dynamic object with at least kMinPersonPixels pixels
std::vector<ScoredBox> TrueBoxes(const LabelImage& labels, const std::vector<int>& dynamic_ids) {
  std::map<int, std::array<int, 5>> extent;  // id -> u0, v0, u1, v1, count
  for (size_t i = 0; i < labels.ids.size(); ++i) {
    const int id = labels.ids[i];
    if (id == 0 || std::find(dynamic_ids.begin(), dynamic_ids.end(), id) == dynamic_ids.end()) {
      continue;
    }
    const int u = static_cast<int>(i % labels.width), v = static_cast<int>(i / labels.width);
    auto [it, added] = extent.try_emplace(id, std::array<int, 5>{u, v, u, v, 0});
    auto& e = it->second;
    e[0] = std::min(e[0], u), e[1] = std::min(e[1], v);
    e[2] = std::max(e[2], u), e[3] = std::max(e[3], v), ++e[4];
  }
  std::vector<ScoredBox> boxes;
  for (const auto& [id, e] : extent) {
    if (e[4] >= kMinPersonPixels)
      boxes.push_back({e[0], e[1], e[2] - e[0] + 1, e[3] - e[1] + 1, 1});
  }
  return boxes;
}

}  // namespace

std::string FormatDynamicCsv(const std::vector<DynamicRow>& rows) {
  std::string text = std::string(kDynamicCsvHeader) + "\n";
  char field[160];
  for (const DynamicRow& r : rows) {
    std::snprintf(field,
                  sizeof(field),
                  "%s,%d,%d,%.3f,",
                  io::FormatNsAsSeconds(r.stamp_ns).c_str(),
                  r.dropped ? 1 : 0,
                  r.masked_pixels,
                  r.detector_ms);
    text += field;
    for (size_t i = 0; i < r.boxes.size(); ++i) {
      const ScoredBox& b = r.boxes[i];
      std::snprintf(field,
                    sizeof(field),
                    "%s%d %d %d %d %.6g",
                    i ? ";" : "",
                    b.x,
                    b.y,
                    b.width,
                    b.height,
                    b.score);
      text += field;
    }
    text += "\n";
  }
  return text;
}

std::string DynamicMaskPath(TimestampNs stamp_ns) {
  return "dynamic_masks/" + io::FormatNsAsSeconds(stamp_ns) + ".png";
}

std::vector<DynamicRow> ParseDynamicCsv(const std::string& csv_text, const std::string& where) {
  std::vector<DynamicRow> rows;
  bool header_seen = false;
  csv::ForEachLine(csv_text, [&](int line, const std::string& text) {
    if (!header_seen) {
      if (text != kDynamicCsvHeader) {
        Fail(where, line, std::string("expected the header \"") + kDynamicCsvHeader + "\"");
      }
      header_seen = true;
      return;
    }
    const std::vector<std::string> fields = csv::SplitRecord(text, 5, where, line);
    DynamicRow row;
    if (!io::ParseSecondsToNs(fields[0], &row.stamp_ns)) {
      Fail(where, line, "timestamp \"" + fields[0] + "\" is not a decimal number of seconds");
    }
    if (fields[1] != "0" && fields[1] != "1") Fail(where, line, "dropped must be 0 or 1");
    row.dropped = fields[1] == "1";
    row.masked_pixels = csv::ParseInt(fields[2], "masked_pixels", where, line);
    row.detector_ms = csv::ParseDouble(fields[3], "detector_ms", where, line);
    row.boxes = ParseBoxes(fields[4], where, line);
    rows.push_back(std::move(row));
  });
  if (!header_seen) throw std::runtime_error(where + ": empty, expected a header");
  return rows;
}

std::vector<DynamicRow> ReadDynamicResult(const std::string& result_dir) {
  const std::string where = (fs::path(result_dir) / "dynamic.csv").string();
  std::vector<DynamicRow> rows = ParseDynamicCsv(io::ReadTextFile(where), where);
  for (DynamicRow& row : rows) {
    if (row.masked_pixels == 0) continue;
    const std::string mask_path = (fs::path(result_dir) / DynamicMaskPath(row.stamp_ns)).string();
    if (!fs::is_regular_file(mask_path)) throw std::runtime_error(mask_path + ": no such file");
    const LabelImage mask = io::ReadLabelPng(mask_path);
    row.mask.assign(mask.ids.begin(), mask.ids.end());
  }
  return rows;
}

DynamicStats ScoreDynamic(const std::string& dataset_dir,
                          const std::vector<DynamicRow>& rows,
                          const std::vector<int>& dynamic_ids) {
  // the label image of each depth stamp
  const std::string list = (fs::path(dataset_dir) / "depth.txt").string();
  std::map<TimestampNs, std::string> labels_of;
  for (const io::ImageEntry& e : io::ReadImageList(list)) {
    labels_of[e.stamp_ns] =
        (fs::path(dataset_dir) / "truth/labels" / fs::path(e.file).filename()).string();
  }
  const auto is_dynamic = [&](int id) {
    return id != 0 && std::find(dynamic_ids.begin(), dynamic_ids.end(), id) != dynamic_ids.end();
  };
  DynamicStats stats;
  std::vector<DetectionFrame> frames;
  long long static_total = 0, dynamic_total = 0;
  double ms_total = 0.0;
  for (const DynamicRow& row : rows) {
    const auto it = labels_of.find(row.stamp_ns);
    if (it == labels_of.end()) {
      throw std::runtime_error(list + ": no depth image at " + io::FormatNsAsSeconds(row.stamp_ns) +
                               " of dynamic.csv");
    }
    if (!fs::is_regular_file(it->second)) throw std::runtime_error(it->second + ": no such file");
    const LabelImage labels = io::ReadLabelPng(it->second);
    if (!row.mask.empty() && row.mask.size() != labels.ids.size()) {
      throw std::runtime_error(it->second + ": size differs from the mask of dynamic.csv");
    }
    frames.push_back({row.boxes, TrueBoxes(labels, dynamic_ids)});
    ms_total += row.detector_ms;
    stats.frames_dropped += row.dropped ? 1 : 0;
    // pixels: static ones masked, dynamic ones that went on to the mapper
    for (size_t i = 0; i < labels.ids.size(); ++i) {
      const int id = labels.ids[i];
      if (id == 0) continue;
      const bool masked = !row.mask.empty() && row.mask[i] != 0;
      if (is_dynamic(id)) {
        ++dynamic_total;
        stats.dynamic_pixels_mapped += !row.dropped && !masked ? 1 : 0;
      } else {
        ++static_total;
        stats.static_pixels_masked += masked ? 1 : 0;
      }
    }
  }
  stats.detection = DetectionStatsOf(frames, 0.5);
  if (!rows.empty()) stats.detector_ms_mean = ms_total / static_cast<double>(rows.size());
  if (static_total > 0) {
    stats.static_pixels_masked_share = double(stats.static_pixels_masked) / double(static_total);
  }
  if (dynamic_total > 0) {
    stats.dynamic_pixels_mapped_share = double(stats.dynamic_pixels_mapped) / double(dynamic_total);
  }
  return stats;
}

}  // namespace rgbdlab::eval
