#include "core/io/dataset.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/output_folder.hpp"
#include "core/io/trajectory_io.hpp"
#include "core/time.hpp"

namespace rgbdlab::io {

namespace fs = std::filesystem;

DatasetCalibration DatasetCalibration::TumDefault() {
  DatasetCalibration c;
  c.rgb_intrinsics = {640, 480, 525.0, 525.0, 319.5, 239.5};
  c.ir_intrinsics = c.rgb_intrinsics;
  c.depth_registered = true;
  return c;
}

std::optional<std::string> DatasetCalibration::Validate() const {
  if (auto e = ir_intrinsics.Validate()) return "ir_intrinsics: " + *e;
  if (auto e = rgb_intrinsics.Validate()) return "rgb_intrinsics: " + *e;
  if (!(depth_scale > 0.0)) return "DatasetCalibration::depth_scale must be > 0";
  if (!(baseline_m > 0.0)) return "DatasetCalibration::baseline_m must be > 0";
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// writer

std::string CalibrationYaml(const DatasetCalibration& calibration) {
  return "%YAML:1.0\n---\n# rgbdlab dataset calibration (INTERFACE.md)\n" + SaveYaml(calibration);
}

namespace {

// the calibration that calibration.yaml's YAML gives (yaml-cpp ignores the %YAML:1.0 line: a
// directive it does not know)
DatasetCalibration ReadCalibration(const YAML::Node& yaml, const std::string& where) {
  DatasetCalibration calibration;
  ReadConfig(yaml, where, &calibration);
  return calibration;
}

}  // namespace

DatasetCalibration LoadDatasetCalibration(const std::string& path) {
  return ReadCalibration(LoadYamlFile(path), path);
}

DatasetWriter::DatasetWriter(std::string path, DatasetCalibration calibration, bool with_truth)
    : path_(std::move(path)),
      calibration_(std::move(calibration)),
      recorded_calibration_(ReadCalibration(
          ParseYaml(CalibrationYaml(calibration_), "calibration.yaml"), "calibration.yaml")),
      with_truth_(with_truth) {
  if (path_.empty()) throw std::invalid_argument("dataset path is empty");
  while (path_.size() > 1 && path_.back() == '/') path_.pop_back();
  CheckOutputFolder(path_, OutputKind::kDataset);
  RemoveStaleStaging(path_);
  staging_ = path_ + ".partial" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  for (const char* sub : {"rgb", "depth", "truth/depth", "truth/labels"}) {
    if (!with_truth_ && std::string(sub).rfind("truth", 0) == 0) continue;
    fs::create_directories(fs::path(staging_) / sub, ec);
    if (ec) throw std::runtime_error(staging_ + ": cannot create folder: " + ec.message());
  }
  truth_camera_.parent_frame = truth_base_.parent_frame = "world";
  odometry_.parent_frame = "odom";
  localizer_.parent_frame = "map";
}

DatasetWriter::~DatasetWriter() {
  if (!finished_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void DatasetWriter::WriteFile(const std::string& relative_path, const std::string& bytes) {
  WriteFileAtomic((fs::path(staging_) / relative_path).string(), bytes);
}

void DatasetWriter::WriteFile(const std::string& relative_path,
                              const std::vector<unsigned char>& bytes) {
  WriteFileAtomic((fs::path(staging_) / relative_path).string(), bytes);
}

void DatasetWriter::Write(const Frame& frame) {
  const std::string stamp = FormatNsAsSeconds(frame.sensors.stamp_ns);
  const std::string rgb_file = "rgb/" + stamp + ".png";
  const std::string depth_file = "depth/" + stamp + ".png";
  WriteFile(rgb_file, EncodeRgbPng(frame.sensors.rgb));
  WriteFile(depth_file, EncodeDepthPng(frame.sensors.depth, calibration_.depth_scale));
  if (!frame.truth.depth.empty()) {
    WriteFile("truth/depth/" + stamp + ".png",
              EncodeDepthPng(frame.truth.depth, calibration_.depth_scale));
  }
  if (!frame.truth.labels.ids.empty()) {
    WriteFile("truth/labels/" + stamp + ".png", EncodeLabelPng(frame.truth.labels));
  }
  rgb_lines_.push_back(stamp + " " + rgb_file);
  depth_lines_.push_back(stamp + " " + depth_file);
  truth_camera_.Append(frame.sensors.stamp_ns, frame.truth.T_world_camera);
  truth_base_.Append(frame.sensors.stamp_ns, frame.truth.T_world_body);
  if (frame.sensors.T_odom_body)
    odometry_.Append(frame.sensors.stamp_ns, *frame.sensors.T_odom_body);
  if (frame.sensors.T_map_body_localizer) {
    localizer_.Append(frame.sensors.stamp_ns, *frame.sensors.T_map_body_localizer);
  }
  if (frame.sensors.accel_camera_mps2) {
    accelerometer_.Append(frame.sensors.stamp_ns, *frame.sensors.accel_camera_mps2);
  }
}

SensorFrame DatasetWriter::Recorded(SensorFrame frame) const {
  frame.intrinsics = recorded_calibration_.depth_intrinsics();
  frame.T_body_camera = recorded_calibration_.T_base_camera;
  frame.depth = QuantizeDepth(std::move(frame.depth), calibration_.depth_scale);
  if (frame.T_odom_body) frame.T_odom_body = RecordedTumPose(*frame.T_odom_body);
  if (frame.T_map_body_localizer) {
    frame.T_map_body_localizer = RecordedTumPose(*frame.T_map_body_localizer);
  }
  if (frame.accel_camera_mps2) {
    frame.accel_camera_mps2 = RecordedAccelerometer(*frame.accel_camera_mps2);
  }
  return frame;
}

void DatasetWriter::Finish() {
  auto list = [](const std::string& what, const std::vector<std::string>& lines) {
    std::string text = "# " + what + " images\n# generated by rgbdlab\n# timestamp filename\n";
    for (const auto& l : lines) text += l + "\n";
    return text;
  };
  WriteFile("rgb.txt", list("color", rgb_lines_));
  WriteFile("depth.txt", list("depth", depth_lines_));
  if (with_truth_) {
    WriteFile(
        "groundtruth.txt",
        FormatTumTrajectory(truth_camera_, "true pose of the depth camera in the world frame"));
    WriteFile("groundtruth_base.txt",
              FormatTumTrajectory(truth_base_, "true pose of the robot base in the world frame"));
  }
  if (!odometry_.empty()) {
    WriteFile("odometry.txt", FormatTumTrajectory(odometry_, "robot base from wheel odometry"));
  }
  if (!localizer_.empty()) {
    WriteFile("localizer.txt", FormatTumTrajectory(localizer_, "robot base from the localizer"));
  }
  if (!accelerometer_.empty()) {
    WriteFile("accelerometer.txt",
              FormatAccelerometer(accelerometer_,
                                  "Kinect accelerometer [m/s^2], axes of the depth camera "
                                  "(x right, y down, z forward)"));
  }
  WriteFile("calibration.yaml", CalibrationYaml(calibration_));
  WriteOutputMarker(staging_, OutputKind::kDataset);

  // swap the staging folder into place; an old dataset is removed only once the new one is whole
  std::error_code ec;
  const std::string old = path_ + ".old" + std::to_string(::getpid());
  const bool had_old = fs::exists(path_);
  if (had_old) {
    fs::rename(path_, old, ec);
    if (ec)
      throw std::runtime_error(path_ + ": cannot move the existing dataset aside: " + ec.message());
  }
  fs::rename(staging_, path_, ec);
  if (ec) {
    if (had_old) fs::rename(old, path_, ec);
    throw std::runtime_error(path_ + ": cannot move the new dataset into place");
  }
  if (had_old) fs::remove_all(old, ec);
  finished_ = true;
}

// ---------------------------------------------------------------------------------------------
// reader

std::vector<ImageEntry> ReadImageList(const std::string& path) {
  const std::string text = ReadTextFile(path);
  std::vector<ImageEntry> entries;
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::string stamp, file, extra;
    fields >> stamp >> file;
    ImageEntry entry;
    if (file.empty() || (fields >> extra) || !ParseSecondsToNs(stamp, &entry.stamp_ns)) {
      throw std::invalid_argument(path + ":" + std::to_string(number) +
                                  ": expected 'timestamp filename'");
    }
    entry.file = file;
    entries.push_back(entry);
  }
  return entries;
}

long NearestWithin(const std::vector<TimestampNs>& stamps, TimestampNs t_ns, TimestampNs max_ns) {
  const std::optional<NearestStamp> nearest = NearestInTime(stamps, t_ns);
  if (!nearest || nearest->difference_ns > max_ns) return -1;
  return static_cast<long>(nearest->index);
}

DatasetReader::DatasetReader(std::string folder) : folder_(std::move(folder)) {
  const fs::path root(folder_);
  if (!fs::is_directory(root)) throw std::runtime_error(folder_ + ": not a dataset folder");
  depth_ = ReadImageList((root / "depth.txt").string());
  if (fs::exists(root / "rgb.txt")) {
    rgb_ = ReadImageList((root / "rgb.txt").string());
  } else {
    warnings_.push_back((root / "rgb.txt").string() +
                        ": no such file; the frames have no colour, and neither has the map");
  }
  for (const ImageEntry& e : rgb_) rgb_stamps_.push_back(e.stamp_ns);
  if (depth_.empty()) throw std::invalid_argument((root / "depth.txt").string() + ": no images");
  const fs::path calibration = root / "calibration.yaml";
  calibration_ = DatasetCalibration::TumDefault();
  if (fs::exists(calibration)) {
    calibration_ = LoadDatasetCalibration(calibration.string());
  } else {
    default_calibration_ = true;
    warnings_.push_back(calibration.string() +
                        ": no such file; using TUM RGB-D's default calibration (640x480, fx fy "
                        "525, cx 319.5, cy 239.5, 5000 per m, registered depth)");
  }
  if (fs::exists(root / "odometry.txt"))
    odometry_ = ReadTumTrajectory((root / "odometry.txt").string());
  if (fs::exists(root / "localizer.txt")) {
    localizer_ = ReadTumTrajectory((root / "localizer.txt").string());
  }
  if (fs::exists(root / "accelerometer.txt")) {
    accelerometer_ = ReadAccelerometer((root / "accelerometer.txt").string());
  }
}

std::optional<SensorFrame> DatasetReader::Next() {
  if (next_ >= depth_.size()) return std::nullopt;
  const ImageEntry& d = depth_[next_];
  const fs::path root(folder_);
  SensorFrame frame;
  frame.index = next_++;
  frame.stamp_ns = d.stamp_ns;
  frame.intrinsics = calibration_.depth_intrinsics();
  frame.T_body_camera = calibration_.T_base_camera;
  frame.depth = ReadDepthPng((root / d.file).string(), calibration_.depth_scale);
  if (frame.depth.width != frame.intrinsics.width ||
      frame.depth.height != frame.intrinsics.height) {
    const std::string size =
        std::to_string(frame.depth.width) + "x" + std::to_string(frame.depth.height);
    if (default_calibration_) {
      throw std::runtime_error((root / d.file).string() + ": is " + size +
                               ", but TUM's default calibration (no calibration.yaml) is for "
                               "640x480; add calibration.yaml");
    }
    throw std::runtime_error(
        (root / d.file).string() + ": is " + size + ", but calibration.yaml says " +
        std::to_string(frame.intrinsics.width) + "x" + std::to_string(frame.intrinsics.height));
  }
  if (!rgb_.empty()) {
    if (const long i = NearestWithin(rgb_stamps_, d.stamp_ns, kMaxAssociationNs); i >= 0) {
      frame.rgb = ReadRgbPng((root / rgb_[i].file).string());
    }
  }
  if (const long i = NearestWithin(odometry_.stamps_ns, d.stamp_ns, kMaxAssociationNs); i >= 0) {
    frame.T_odom_body = odometry_.T_parent_body[i];
  }
  if (const long i = NearestWithin(localizer_.stamps_ns, d.stamp_ns, kMaxAssociationNs); i >= 0) {
    frame.T_map_body_localizer = localizer_.T_parent_body[i];
  }
  if (const long i = NearestWithin(accelerometer_.stamps_ns, d.stamp_ns, kMaxAssociationNs);
      i >= 0) {
    frame.accel_camera_mps2 = accelerometer_.accel_mps2[i];
  }
  return frame;
}

}  // namespace rgbdlab::io
