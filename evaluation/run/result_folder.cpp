#include "evaluation/run/result_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"
#include "evaluation/evaluate/covariance_csv.hpp"
#include "evaluation/evaluate/frames_csv.hpp"
#include "evaluation/evaluate/loops_csv.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

// RESULT/covariance.csv of the EKF's records
std::string CovarianceCsv(const std::vector<slam::FusionRecord>& records) {
  std::vector<eval::CovarianceRow> rows;
  rows.reserve(records.size());
  for (const slam::FusionRecord& r : records) {
    eval::CovarianceRow row;
    row.stamp_ns = r.stamp_ns;
    row.state = r.state;
    row.variance = r.covariance.diagonal();
    row.pose_covariance = r.covariance.topLeftCorner<6, 6>();
    row.nis_odometry = r.step.odometry.nis;
    row.nis_visual = r.step.visual.nis;
    row.nis_accelerometer = r.step.accelerometer.nis;
    rows.push_back(row);
  }
  return eval::FormatCovarianceCsv(rows);
}

// the elimination's records as dynamic.csv's rows, with their masks
std::vector<eval::DynamicRow> DynamicRows(const std::vector<slam::DynamicRecord>& records) {
  std::vector<eval::DynamicRow> rows;
  rows.reserve(records.size());
  for (const slam::DynamicRecord& r : records) {
    eval::DynamicRow row;
    row.stamp_ns = r.stamp_ns;
    row.dropped = r.dropped;
    row.masked_pixels = r.masked_pixels;
    row.detector_ms = r.detector_ms;
    for (const slam::DetectionBox& b : r.boxes) {
      row.boxes.push_back({b.x, b.y, b.width, b.height, b.score});
    }
    if (r.masked_pixels > 0) row.mask = r.mask;
    rows.push_back(std::move(row));
  }
  return rows;
}

// dynamic.csv and a 16-bit PNG (1 = masked) of each frame with masked pixels
void WriteDynamicFiles(const StagedFolder& folder,
                       const std::vector<slam::DynamicRecord>& records) {
  const std::vector<eval::DynamicRow> rows = DynamicRows(records);
  io::WriteFileAtomic(folder.File("dynamic.csv"), FormatDynamicCsv(rows));
  fs::create_directories(folder.File("dynamic_masks"));
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].mask.empty()) continue;
    LabelImage mask;
    mask.width = records[i].mask_width;
    mask.height = records[i].mask_height;
    mask.ids.assign(rows[i].mask.begin(), rows[i].mask.end());
    io::WriteFileAtomic(folder.File(DynamicMaskPath(rows[i].stamp_ns)), io::EncodeLabelPng(mask));
  }
}

}  // namespace

StagedFolder::StagedFolder(std::string path, io::OutputKind kind)
    : path_(std::move(path)), kind_(kind) {
  while (path_.size() > 1 && path_.back() == '/') path_.pop_back();
  io::CheckOutputFolder(path_, kind_);
  io::RemoveStaleStaging(path_);
  staging_ = path_ + ".partial" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec) throw std::runtime_error(staging_ + ": cannot create folder: " + ec.message());
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

std::string StagedFolder::File(const std::string& name) const {
  return (fs::path(staging_) / name).string();
}

void StagedFolder::Commit() {
  io::WriteOutputMarker(staging_, kind_);
  std::error_code ec;
  const std::string old = path_ + ".old" + std::to_string(::getpid());
  const bool had_old = fs::exists(path_);
  if (had_old) {
    fs::rename(path_, old, ec);
    if (ec) throw std::runtime_error(path_ + ": cannot move the old result aside: " + ec.message());
  }
  fs::rename(staging_, path_, ec);
  if (ec) {
    std::error_code ignored;
    if (had_old) fs::rename(old, path_, ignored);
    throw std::runtime_error(path_ + ": cannot move the new result into place: " + ec.message());
  }
  if (had_old) fs::remove_all(old, ec);
  committed_ = true;
}

std::string FramesCsv(const std::vector<slam::FrameStats>& frames) {
  std::string text = std::string(eval::kFramesCsvHeader) + "\n";
  char line[256];
  for (const slam::FrameStats& f : frames) {
    std::snprintf(line,
                  sizeof(line),
                  "%s,%s,%.9g,%d,%d,%d,%.3f,%d\n",
                  io::FormatNsAsSeconds(f.stamp_ns).c_str(),
                  slam::ToString(f.decision),
                  f.fitness,
                  f.iterations,
                  f.points_in,
                  f.points_used,
                  f.time_ms,
                  f.loop_closures);
    text += line;
  }
  return text;
}

std::string LoopsCsv(const std::vector<slam::LoopRecord>& loops) {
  std::string text = std::string(eval::kLoopsCsvHeader) + "\n";
  char line[512];
  for (const slam::LoopRecord& r : loops) {
    const Eigen::Vector3d t = r.loop.T_from_to.translation();
    const Eigen::Quaterniond q(r.loop.T_from_to.linear());
    std::string reason = r.loop.accepted ? "" : r.loop.verdict;
    std::replace(reason.begin(), reason.end(), ',', ';');
    std::snprintf(line,
                  sizeof(line),
                  "%s,%s,%llu,%llu,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%d,%.6g,%.6g,%s,%s\n",
                  io::FormatNsAsSeconds(r.from_stamp_ns).c_str(),
                  io::FormatNsAsSeconds(r.to_stamp_ns).c_str(),
                  static_cast<unsigned long long>(r.from_index),
                  static_cast<unsigned long long>(r.to_index),
                  t.x(),
                  t.y(),
                  t.z(),
                  q.x(),
                  q.y(),
                  q.z(),
                  q.w(),
                  r.loop.feature_inliers,
                  r.loop.overlap,
                  r.loop.rmse_m,
                  r.loop.accepted ? "accepted" : "rejected",
                  reason.c_str());
    text += line;
  }
  return text;
}

std::string FramesSummary(const std::vector<slam::FrameStats>& frames) {
  std::map<std::string, int> counts;
  double total_ms = 0.0;
  int timed = 0;
  for (const slam::FrameStats& f : frames) {
    ++counts[slam::ToString(f.decision)];
    if (f.time_ms >= 0.0) {
      total_ms += f.time_ms;
      ++timed;
    }
  }
  std::string text = std::to_string(frames.size()) + " frames (";
  bool first = true;
  for (const auto& [decision, count] : counts) {
    text += (first ? "" : ", ") + std::to_string(count) + " " + decision;
    first = false;
  }
  char mean[64];
  std::snprintf(mean, sizeof(mean), "), %.1f ms per frame", timed > 0 ? total_ms / timed : 0.0);
  return text + mean;
}

void WriteResultFiles(const StagedFolder& folder,
                      const slam::Estimate& estimate,
                      const std::vector<slam::FrameStats>& frames,
                      const slam::PipelineConfig& config,
                      const std::string& config_path) {
  io::WriteTumTrajectory(folder.File("trajectory.txt"),
                         estimate.trajectory,
                         "depth camera in the map frame, rgbdlab slam " + config.type);
  io::WritePlyPoints(folder.File("map.ply"), estimate.map.points, estimate.map.colors);
  io::WriteFileAtomic(folder.File("frames.csv"), FramesCsv(frames));
  if (estimate.has_backend) io::WriteFileAtomic(folder.File("loops.csv"), LoopsCsv(estimate.loops));
  if (!estimate.occupancy_bt.empty()) {
    io::WriteFileAtomic(folder.File("map.bt"), estimate.occupancy_bt);
  }
  if (!estimate.fusion.empty()) {
    io::WriteFileAtomic(folder.File("covariance.csv"), CovarianceCsv(estimate.fusion));
  }
  if (!estimate.dynamic.empty()) WriteDynamicFiles(folder, estimate.dynamic);
  io::WriteFileAtomic(folder.File("pipeline.yaml"),
                      "# " + config_path + " with every default filled in\n" + SaveYaml(config));
}

ResultContents ResultAsWritten(const slam::Estimate& estimate,
                               const std::vector<slam::FrameStats>& frames) {
  // scored as written: rounding the in-memory values as the files do keeps metrics.json's bytes
  ResultContents result;
  result.trajectory.stamps_ns = estimate.trajectory.stamps_ns;
  for (const Pose& T : estimate.trajectory.T_parent_body) {
    result.trajectory.T_parent_body.push_back(io::RecordedTumPose(T));
  }
  result.map_points.emplace();
  result.map_points->reserve(estimate.map.points.size());
  for (const Eigen::Vector3d& p : estimate.map.points)
    result.map_points->push_back(p.cast<float>());
  result.frames = ParseFramesCsv(FramesCsv(frames), "frames.csv");
  if (estimate.has_backend) result.loops = ParseLoopsCsv(LoopsCsv(estimate.loops), "loops.csv");
  if (!estimate.fusion.empty()) {
    result.covariance = ParseCovarianceCsv(CovarianceCsv(estimate.fusion), "covariance.csv");
  }
  if (!estimate.dynamic.empty()) {
    std::vector<DynamicRow> written = DynamicRows(estimate.dynamic);
    result.dynamic = ParseDynamicCsv(FormatDynamicCsv(written), "dynamic.csv");
    for (size_t i = 0; i < written.size(); ++i) (*result.dynamic)[i].mask = written[i].mask;
  }
  return result;
}

}  // namespace rgbdlab::eval
