#include "evaluation/evaluate/evaluate.hpp"

// What an Evaluation writes: metrics.json (INTERFACE.md's field order, null for what could not be
// computed) and map_error.ply, the two replaced together.

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "evaluation/metrics/metrics_json.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

// reorders `j` so that `first` come first, in that order, then the rest
nlohmann::ordered_json Ordered(const nlohmann::json& j, std::initializer_list<const char*> first) {
  nlohmann::ordered_json out;
  for (const char* key : first) out[key] = j.contains(key) ? j.at(key) : nlohmann::json(nullptr);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!out.contains(it.key())) out[it.key()] = it.value();
  }
  return out;
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// metrics.json `dynamic`: the detector's boxes against the true ones (paper 002, Table I), what
// the elimination removed; -1 (not computed) is null
nlohmann::ordered_json DynamicToJson(const DynamicStats& d) {
  const auto value = [](double v) {
    return v < 0 ? nlohmann::json(nullptr) : NumberOrNull(v);
  };
  nlohmann::ordered_json out;
  out["frames"] = d.detection.frames;
  out["precision"] = value(d.detection.precision);
  out["recall"] = value(d.detection.recall);
  out["map_50"] = value(d.detection.average_precision);
  out["frame_accuracy"] = value(d.detection.frame_accuracy);
  out["detector_ms_mean"] = value(d.detector_ms_mean);
  out["frames_dropped"] = d.frames_dropped;
  out["static_pixels_masked"] = d.static_pixels_masked;
  out["static_pixels_masked_share"] = value(d.static_pixels_masked_share);
  out["dynamic_pixels_mapped"] = d.dynamic_pixels_mapped;
  out["dynamic_pixels_mapped_share"] = value(d.dynamic_pixels_mapped_share);
  out["truth_boxes"] = d.detection.truth_boxes;
  out["detections"] = d.detection.detections;
  out["true_positives"] = d.detection.true_positives;
  return out;
}

}  // namespace

nlohmann::ordered_json EvaluationToJson(const Evaluation& e) {
  nlohmann::ordered_json j;
  j["ate"] =
      Ordered(AteToJson(e.ate),
              {"rmse_m", "mean_m", "median_m", "std_m", "min_m", "max_m", "pairs", "alignment"});
  j["rpe"] = Ordered(RpeToJson(e.rpe, e.rpe_config),
                     {"delta", "unit", "trans_rmse_m", "rot_rmse_deg", "pairs"});

  // map: every field null when the dataset has no map truth
  const std::initializer_list<const char*> kMapFields = {
      "tau_m", "accuracy_mean_m", "accuracy_median_m", "precision", "recall", "fscore", "points"};
  if (e.map) {
    j["map"] = Ordered(MapScoreToJson(*e.map), kMapFields);
    j["integrity"] = NumberOrNull(e.map->recall);
  } else {
    j["map"] = Ordered(nlohmann::json::object(), kMapFields);
    j["integrity"] = nullptr;
  }

  const DecisionStats& d = e.decisions;
  j["decisions"] = {{"frames", d.frames},
                    {"accepted_pct", NumberOrNull(d.accepted_pct)},
                    {"rejected_pct", NumberOrNull(d.rejected_pct)},
                    {"forced_pct", NumberOrNull(d.forced_pct)},
                    {"skipped_pct", NumberOrNull(d.skipped_pct)},
                    {"dropped_pct", NumberOrNull(d.dropped_pct)}};
  const TimingStats& t = e.timing;
  j["timing"] = {{"frame_ms_mean", NumberOrNull(t.frame_ms_mean)},
                 {"frame_ms_std", NumberOrNull(t.frame_ms_std)},
                 {"frame_ms_p95", NumberOrNull(t.frame_ms_p95)},
                 {"frame_ms_max", NumberOrNull(t.frame_ms_max)},
                 {"realtime_factor", NumberOrNull(t.realtime_factor)},
                 {"clock", e.clock},
                 {"clock_model",
                  e.clock_model.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.clock_model)}};
  j["overlap"] = Ordered(OverlapToJson(e.overlap), {"mean", "min", "median", "max", "pairs"});

  // loop closures: null without loops.csv, "false" null without truth for them
  if (e.loop_closures) {
    const LoopClosureStats& l = *e.loop_closures;
    nlohmann::ordered_json loops;
    loops["accepted"] = l.accepted;
    loops["rejected"] = l.rejected;
    loops["false"] = l.false_closures ? nlohmann::json(*l.false_closures) : nlohmann::json(nullptr);
    j["loop_closures"] = loops;
  } else {
    j["loop_closures"] = nullptr;
  }

  // the EKF's consistency: null without covariance.csv, nees null without body truth
  if (e.fusion) {
    const auto mean = [](const ChiSquareMean& m) {
      nlohmann::ordered_json out;
      out["mean"] = nullptr;
      if (m.samples > 0) out["mean"] = NumberOrNull(m.mean);
      out["samples"] = m.samples;
      out["dof"] = m.dof;
      out["bounds_95"] = nullptr;
      if (m.samples > 0) out["bounds_95"] = {m.bounds.lower, m.bounds.upper};
      return out;
    };
    const FusionStats& f = *e.fusion;
    nlohmann::ordered_json fusion;
    fusion["frames"] = f.frames;
    const nlohmann::ordered_json nees = f.nees ? mean(*f.nees) : nlohmann::ordered_json();
    const nlohmann::ordered_json nis = mean(f.nis_per_dof);
    fusion["nees_mean"] = f.nees ? nees["mean"] : nlohmann::ordered_json();
    fusion["nis_mean"] = nis["mean"];
    fusion["nees_bounds"] = f.nees ? nees["bounds_95"] : nlohmann::ordered_json();
    fusion["nis_bounds"] = nis["bounds_95"];
    fusion["nees"] = nees;
    fusion["nis"] = {{"per_dof", mean(f.nis_per_dof)},
                     {"visual", mean(f.nis_visual)},
                     {"odometry", mean(f.nis_odometry)},
                     {"accelerometer", mean(f.nis_accelerometer)}};
    fusion["visual_share"] = NumberOrNull(f.visual_share);
    j["fusion"] = fusion;
  } else {
    j["fusion"] = nullptr;
  }
  j["dynamic"] = e.dynamic ? DynamicToJson(*e.dynamic) : nlohmann::ordered_json(nullptr);
  return j;
}

void WriteMetricsJson(const std::string& path, const Evaluation& evaluation) {
  io::WriteFileAtomic(path, EvaluationToJson(evaluation).dump(2) + "\n");
}

std::optional<std::vector<unsigned char>> MapErrorPly(const Evaluation& evaluation,
                                                      size_t max_points) {
  if (max_points < 1) throw std::invalid_argument("WriteMapErrorPly: max_points must be >= 1");
  const PointCloud& points = evaluation.map_points_world;
  if (!evaluation.map || evaluation.map->distances_m.size() != points.size()) return std::nullopt;
  const std::vector<float>& distances = evaluation.map->distances_m;

  // every point, or max_points of them evenly spread over map.ply's order
  const size_t n = points.size();
  const size_t kept = std::min(n, max_points);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\n"
      "comment rgbdlab map_error: map points in the world frame and their distance to the true "
      "surface [m]\n"
      "element vertex " +
      std::to_string(kept) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty float distance\n"
      "end_header\n";
  static_assert(std::endian::native == std::endian::little, "PLY is written little-endian");
  std::vector<unsigned char> bytes(header.begin(), header.end());
  bytes.resize(header.size() + kept * 4 * sizeof(float));
  unsigned char* out = bytes.data() + header.size();
  for (size_t k = 0; k < kept; ++k) {
    const size_t i = static_cast<size_t>(static_cast<std::uint64_t>(k) * n / kept);
    const float record[4] = {static_cast<float>(points[i].x()),
                             static_cast<float>(points[i].y()),
                             static_cast<float>(points[i].z()),
                             distances[i]};
    std::memcpy(out + k * sizeof(record), record, sizeof(record));
  }
  return bytes;
}

bool WriteMapErrorPly(const std::string& path, const Evaluation& evaluation, size_t max_points) {
  const auto bytes = MapErrorPly(evaluation, max_points);
  if (!bytes) {
    std::error_code ec;
    fs::remove(path, ec);
    return false;
  }
  io::WriteFileAtomic(path, *bytes);
  return true;
}

void WriteEvaluationFiles(const std::string& metrics_path,
                          const std::string& map_error_path,
                          const Evaluation& evaluation) {
  const std::string metrics = EvaluationToJson(evaluation).dump(2) + "\n";
  const auto ply = MapErrorPly(evaluation);
  const std::string ply_bytes = ply ? std::string(ply->begin(), ply->end()) : std::string();
  io::ReplaceFilesTogether(
      {{metrics_path, metrics, true}, {map_error_path, ply_bytes, ply.has_value()}});
}

}  // namespace rgbdlab::eval
