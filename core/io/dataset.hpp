#pragma once

/// The dataset folder of INTERFACE.md: a TUM RGB-D sequence plus truth.

#include <memory>
#include <string>
#include <vector>

#include "core/io/accelerometer_io.hpp"
#include "core/io/frame_source.hpp"
#include "core/types.hpp"

namespace rgbdlab::io {

/// calibration.yaml: the cameras of a dataset.
struct DatasetCalibration {
  /// Intrinsics of the IR (depth) camera.
  CameraIntrinsics ir_intrinsics{640, 480, 594.21, 591.04, 339.31, 242.74};
  /// Intrinsics of the RGB camera.
  CameraIntrinsics rgb_intrinsics{640, 480, 529.22, 525.56, 328.94, 267.48};
  double depth_scale = 5000.0;       ///< PNG value per metre (TUM). @pre > 0.
  bool depth_registered = true;      ///< Depth PNGs re-projected into the RGB camera (TUM default).
  Pose T_rgb_ir = Pose::Identity();  ///< Takes IR-camera points into the RGB camera.
  Pose T_base_camera = Pose::Identity();  ///< Pose of the depth PNGs' camera on the body.
  /// Distance of the IR projector from the IR camera [m] (Kinect v1: 7.5 cm, Khoshelham and
  /// Elberink 2012): ORB-SLAM2's Camera.bf is this times fx. @pre > 0.
  double baseline_m = 0.075;

  /// Intrinsics of the camera that the depth PNGs are expressed in.
  const CameraIntrinsics& depth_intrinsics() const {
    return depth_registered ? rgb_intrinsics : ir_intrinsics;
  }
  /// The calibration TUM publishes for its sequences when a folder has no calibration.yaml:
  /// registered depth at fx = fy = 525, cx 319.5, cy 239.5.
  static DatasetCalibration TumDefault();

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(ir_intrinsics));
    a->Visit(RGBDLAB_NVP(rgb_intrinsics));
    a->Visit(RGBDLAB_NVP(depth_scale));
    a->Visit(RGBDLAB_NVP(depth_registered));
    a->Visit(RGBDLAB_NVP(T_rgb_ir));
    a->Visit(RGBDLAB_NVP(T_base_camera));
    a->Visit(RGBDLAB_NVP(baseline_m));
  }
};

/// The text of calibration.yaml: a `%YAML:1.0` line and a document start, so that OpenCV's
/// FileStorage (ORB-SLAM2's and RTAB-Map's reader) opens it, then DatasetCalibration's keys.
std::string CalibrationYaml(const DatasetCalibration& calibration);

/// Reads a calibration.yaml, with or without the `%YAML:1.0` line (files written before it), and
/// missing keys at their defaults. @throws std::exception naming the file and key.
DatasetCalibration LoadDatasetCalibration(const std::string& path);

/// Index of the stamp in sorted `stamps` nearest to `t_ns` (NearestInTime), or -1 when none lies
/// within `max_ns` (inclusive).
long NearestWithin(const std::vector<TimestampNs>& stamps, TimestampNs t_ns, TimestampNs max_ns);

/// How far apart DatasetReader lets a depth image and the RGB image, pose or sample paired with it
/// be [ns] (TUM's associate.py --max_difference 0.02).
inline constexpr TimestampNs kMaxAssociationNs = 20'000'000;

/// Writes a dataset folder. Everything goes to a staging folder beside `path`, which replaces
/// `path` only in Finish(): a run that fails halfway leaves an existing dataset untouched. `path`
/// follows the output rule (io::CheckOutputFolder): a new path or a dataset rgbdlab wrote.
class DatasetWriter {
 public:
  /// Removes the staging folders that killed runs left beside `path` (io::RemoveStaleStaging).
  /// @throws std::invalid_argument naming `path` if the output rule refuses it;
  ///         std::exception if the staging folder cannot be created.
  /// `with_truth` false (a recording of a real device) writes neither groundtruth.txt,
  /// groundtruth_base.txt nor truth/.
  DatasetWriter(std::string path, DatasetCalibration calibration, bool with_truth = true);
  ~DatasetWriter();  ///< Removes the staging folder unless Finish() ran.
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  /// Writes the frame's PNGs (and truth images when present) and records its poses.
  void Write(const Frame& frame);
  /// Writes a file at `relative_path` inside the dataset (scene.ply, objects.yaml, ...).
  void WriteFile(const std::string& relative_path, const std::string& bytes);
  void WriteFile(const std::string& relative_path, const std::vector<unsigned char>& bytes);
  /// The frame as DatasetReader reads it back from this folder once written: depth on the PNG's
  /// grid, odometry and localizer poses as the TUM files hold them, the accelerometer sample as
  /// accelerometer.txt holds it, intrinsics and T_body_camera
  /// as calibration.yaml holds them. `rgbdlab run` gives its pipeline these, so that it sees
  /// exactly what `rgbdlab slam` on the dataset sees. (The reader pairs each depth image with
  /// the poses nearest in time: a frame's own, as long as a frame without a pose has no
  /// neighbour with one within 20 ms, which the simulator's frames never have.)
  SensorFrame Recorded(SensorFrame frame) const;
  /// Writes the text files (rgb.txt, depth.txt, trajectories, calibration.yaml) and moves the
  /// folder into place.
  void Finish();

  const std::string& path() const { return path_; }
  const std::string& staging_path() const { return staging_; }
  std::size_t frames_written() const { return rgb_lines_.size(); }

 private:
  std::string path_;
  std::string staging_;
  DatasetCalibration calibration_;
  DatasetCalibration recorded_calibration_;  ///< As calibration.yaml gives it back.
  bool finished_ = false;
  bool with_truth_ = true;
  std::vector<std::string> rgb_lines_;
  std::vector<std::string> depth_lines_;
  Trajectory truth_camera_;
  Trajectory truth_base_;
  Trajectory odometry_;
  Trajectory localizer_;
  AccelerometerSamples accelerometer_;
};

/// One entry of rgb.txt / depth.txt.
struct ImageEntry {
  TimestampNs stamp_ns = 0;
  std::string file;  ///< Relative to the dataset folder.
};

/// Reads "timestamp filename" lines. @throws std::exception naming file and line.
std::vector<ImageEntry> ReadImageList(const std::string& path);

/// Reads a dataset folder (simulated, or a real TUM RGB-D sequence) as a stream of SensorFrames:
/// one per depth image, paired with the RGB image nearest in time (within 0.02 s, TUM's
/// associate.py) and the odometry and localizer poses and the accelerometer sample nearest in time
/// (within 0.02 s) when those files exist.
class DatasetReader final : public FrameSource {
 public:
  /// A folder without calibration.yaml is read with TUM RGB-D's default calibration, which only
  /// 640x480 depth images may use; a folder without rgb.txt gives frames without colour. Both
  /// are reported in warnings().
  /// @throws std::exception naming the file if depth.txt is missing or a list is malformed.
  explicit DatasetReader(std::string folder);

  /// One line per fallback the folder needed (no calibration.yaml, no rgb.txt), naming the file,
  /// for the command to print.
  const std::vector<std::string>& warnings() const { return warnings_; }

  std::optional<SensorFrame> Next() override;
  std::size_t size_hint() const override { return depth_.size(); }

  const DatasetCalibration& calibration() const { return calibration_; }
  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  DatasetCalibration calibration_;
  bool default_calibration_ = false;  ///< No calibration.yaml: TUM's default is in use.
  std::vector<std::string> warnings_;
  std::vector<ImageEntry> depth_;
  std::vector<ImageEntry> rgb_;
  std::vector<TimestampNs> rgb_stamps_;  ///< Of rgb_, for association.
  Trajectory odometry_;
  Trajectory localizer_;
  AccelerometerSamples accelerometer_;
  std::size_t next_ = 0;
};

}  // namespace rgbdlab::io
