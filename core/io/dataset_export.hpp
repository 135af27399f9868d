#pragma once

/// `rgbdlab export`: a dataset folder in the layouts other SLAM systems read.
/// - tum: a plain TUM RGB-D sequence (rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt and
///   accelerometer.txt where the dataset has them, calibration.yaml), without rgbdlab's truth;
/// - orbslam2: the same plus associations.txt (ORB-SLAM2's rgbd_tum pairs) and orbslam2.yaml
///   (its TUM-style settings: Camera.fx/fy/cx/cy, Camera.bf, ThDepth, DepthMapFactor, ...);
/// - rtabmap: rgb_sync/ and depth_sync/ (one pair per depth image, both named by the depth
///   image's stamp, as RTAB-Map's RGB-D dataset tools pair sorted files), groundtruth.txt and
///   rtabmap_camera.yaml (a CameraModel calibration with camera_matrix, projection_matrix and
///   local_transform, the camera's pose on the base);
/// - fakenect: the dump that libfreenect's emulator replays as a Kinect (core/io/fakenect_dump).
/// Images are hard-linked where the file system allows, else copied: the bytes are the dataset's.

#include <string>
#include <vector>

#include "core/io/dataset.hpp"

namespace rgbdlab::io {

/// The layouts `rgbdlab export --to` writes.
enum class ExportFormat { kTum, kOrbSlam2, kRtabMap, kFakenect };

/// "tum", "orbslam2", "rtabmap" or "fakenect" to the format. @throws std::invalid_argument for
/// another name.
ExportFormat ParseExportFormat(const std::string& name);

/// One depth image of a dataset with the RGB image paired to it.
struct ImagePair {
  ImageEntry rgb;
  ImageEntry depth;
};

/// Each depth image of `dataset_folder` with the RGB image nearest in time (within 0.02 s, as
/// DatasetReader pairs them); depth images without one are left out.
/// @throws std::exception naming the file when depth.txt or rgb.txt is missing or malformed.
std::vector<ImagePair> PairImages(const std::string& dataset_folder);

/// ORB-SLAM2's associations.txt: "t_rgb rgb_file t_depth depth_file" per pair.
std::string AssociationsText(const std::vector<ImagePair>& pairs);

/// ORB-SLAM2's settings for the cameras of `calibration` (depth registered to RGB) at `fps`:
/// %YAML:1.0, the RGB intrinsics without distortion, Camera.bf = baseline_m * fx, ThDepth 40
/// (3 m at the Kinect's 7.5 cm), DepthMapFactor = depth_scale, and ORB-SLAM2's TUM1.yaml values
/// for the ORB extractor and the viewer.
std::string OrbSlam2SettingsYaml(const DatasetCalibration& calibration, double fps);

/// RTAB-Map's CameraModel calibration named `camera_name` for the registered depth's camera, with
/// local_transform = T_base_camera (3x4).
std::string RtabMapCalibrationYaml(const DatasetCalibration& calibration,
                                   const std::string& camera_name);

/// Writes the files of `format` for the dataset at `dataset_folder` into `folder` (which exists
/// and is empty: the command's staging folder).
/// @throws std::invalid_argument naming the file when the dataset lacks what the format needs
///         (depth registered to RGB for orbslam2 and rtabmap; RGB images);
///         std::exception naming the path when a file cannot be read or written.
void ExportDataset(const std::string& dataset_folder,
                   ExportFormat format,
                   const std::string& folder);

}  // namespace rgbdlab::io
