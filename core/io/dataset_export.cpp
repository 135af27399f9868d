#include "core/io/dataset_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "core/io/fakenect_dump.hpp"
#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"

namespace rgbdlab::io {

namespace fs = std::filesystem;

ExportFormat ParseExportFormat(const std::string& name) {
  if (name == "tum") return ExportFormat::kTum;
  if (name == "orbslam2") return ExportFormat::kOrbSlam2;
  if (name == "rtabmap") return ExportFormat::kRtabMap;
  if (name == "fakenect") return ExportFormat::kFakenect;
  throw std::invalid_argument("--to " + name + ": expected tum, orbslam2, rtabmap or fakenect");
}

namespace {

// the shortest text that reads back as `value` ("529.22", "0.075", "640")
std::string Number(double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof(buffer), value).ptr;
  std::string text(buffer, end);
  // FileStorage reads a number without '.' or 'e' as an integer; keep reals real
  if (text.find_first_of(".e") == std::string::npos && std::isfinite(value)) text += ".0";
  return text;
}

std::string NumberList(const std::vector<double>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : " ") + Number(values[i]);
  return text + " ]";
}

// a FileStorage matrix node (rows, cols, data), as RTAB-Map's CameraModel reads it
std::string Matrix(const std::string& key, int rows, int cols, const std::vector<double>& data) {
  return key + ":\n   rows: " + std::to_string(rows) + "\n   cols: " + std::to_string(cols) +
         "\n   data: " + NumberList(data) + "\n";
}

// links `from` to `to`, or copies it where links cannot be made (another file system)
void LinkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::create_hard_link(from, to, ec);
  if (!ec) return;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error(from.string() + ": cannot copy to " + to.string());
}

// copies the dataset's file `name` into the export when it exists
void CopyIfPresent(const fs::path& dataset, const fs::path& out, const std::string& name) {
  if (fs::exists(dataset / name)) LinkOrCopy(dataset / name, out / name);
}

// frames per second from the median interval of the depth stamps (30 when there is one image)
double FramesPerSecond(const std::vector<ImagePair>& pairs) {
  std::vector<TimestampNs> intervals;
  for (size_t i = 1; i < pairs.size(); ++i) {
    intervals.push_back(pairs[i].depth.stamp_ns - pairs[i - 1].depth.stamp_ns);
  }
  if (intervals.empty()) return 30.0;
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
  const TimestampNs median = intervals[intervals.size() / 2];
  return median > 0 ? std::round(1e9 / static_cast<double>(median) * 1000.0) / 1000.0 : 30.0;
}

// an image list's file, refused when it would lead out of the folder it is copied into
fs::path InsideFolder(const fs::path& list, const ImageEntry& entry) {
  const fs::path file(entry.file);
  if (file.is_absolute() || std::find(file.begin(), file.end(), "..") != file.end()) {
    throw std::invalid_argument(list.string() + ": image '" + entry.file +
                                "' lies outside the dataset folder; an export copies only "
                                "relative paths inside it");
  }
  return file;
}

// the TUM folder: images, lists, the trajectories and samples TUM sequences carry, calibration
void WriteTum(const fs::path& dataset, const fs::path& out) {
  for (const char* list : {"rgb.txt", "depth.txt"}) {
    for (const ImageEntry& e : ReadImageList((dataset / list).string())) {
      const fs::path file = InsideFolder(dataset / list, e);
      LinkOrCopy(dataset / file, out / file);
    }
    LinkOrCopy(dataset / list, out / list);
  }
  for (const char* name : {"groundtruth.txt", "accelerometer.txt", "calibration.yaml"}) {
    CopyIfPresent(dataset, out, name);
  }
}

void RequireRegistered(const DatasetCalibration& calibration,
                       const fs::path& dataset,
                       const char* format) {
  if (!calibration.depth_registered) {
    throw std::invalid_argument((dataset / "calibration.yaml").string() +
                                ": depth_registered is false, but " + format +
                                " needs depth registered to the RGB camera (simulate with "
                                "--set sensor.register_depth=true)");
  }
}

}  // namespace

std::vector<ImagePair> PairImages(const std::string& dataset_folder) {
  const fs::path root(dataset_folder);
  const std::vector<ImageEntry> depth = ReadImageList((root / "depth.txt").string());
  const std::vector<ImageEntry> rgb = ReadImageList((root / "rgb.txt").string());
  std::vector<TimestampNs> rgb_stamps;
  for (const ImageEntry& e : rgb) rgb_stamps.push_back(e.stamp_ns);
  std::vector<ImagePair> pairs;
  for (const ImageEntry& d : depth) {
    const long i = NearestWithin(rgb_stamps, d.stamp_ns, kMaxAssociationNs);
    if (i >= 0) pairs.push_back({rgb[static_cast<size_t>(i)], d});
  }
  return pairs;
}

std::string AssociationsText(const std::vector<ImagePair>& pairs) {
  std::string text;
  for (const ImagePair& p : pairs) {
    text += FormatNsAsSeconds(p.rgb.stamp_ns) + " " + p.rgb.file + " " +
            FormatNsAsSeconds(p.depth.stamp_ns) + " " + p.depth.file + "\n";
  }
  return text;
}

std::string OrbSlam2SettingsYaml(const DatasetCalibration& calibration, double fps) {
  const CameraIntrinsics& k = calibration.depth_intrinsics();
  std::string y = "%YAML:1.0\n# ORB-SLAM2 RGB-D settings of an rgbdlab dataset (rgbdlab export)\n";
  y += "Camera.fx: " + Number(k.fx) + "\nCamera.fy: " + Number(k.fy) + "\n";
  y += "Camera.cx: " + Number(k.cx) + "\nCamera.cy: " + Number(k.cy) + "\n";
  y += "Camera.k1: 0.0\nCamera.k2: 0.0\nCamera.p1: 0.0\nCamera.p2: 0.0\nCamera.k3: 0.0\n";
  y += "Camera.width: " + std::to_string(k.width) + "\n";
  y += "Camera.height: " + std::to_string(k.height) + "\n";
  y += "Camera.fps: " + Number(fps) + "\n";
  y += "# IR projector baseline times fx [px m]\n";
  y += "Camera.bf: " + Number(calibration.baseline_m * k.fx) + "\n";
  y += "# colour order of the images (1: RGB, as PNGs hold them)\nCamera.RGB: 1\n";
  y += "# close/far threshold in baselines\nThDepth: 40.0\n";
  y += "# depth PNG value per metre\nDepthMapFactor: " + Number(calibration.depth_scale) + "\n";
  y += "ORBextractor.nFeatures: 1000\nORBextractor.scaleFactor: 1.2\nORBextractor.nLevels: 8\n";
  y += "ORBextractor.iniThFAST: 20\nORBextractor.minThFAST: 7\n";
  y += "Viewer.KeyFrameSize: 0.05\nViewer.KeyFrameLineWidth: 1\nViewer.GraphLineWidth: 0.9\n";
  y += "Viewer.PointSize: 2\nViewer.CameraSize: 0.08\nViewer.CameraLineWidth: 3\n";
  y += "Viewer.ViewpointX: 0\nViewer.ViewpointY: -0.7\nViewer.ViewpointZ: -1.8\n";
  y += "Viewer.ViewpointF: 500\n";
  return y;
}

std::string RtabMapCalibrationYaml(const DatasetCalibration& calibration,
                                   const std::string& camera_name) {
  const CameraIntrinsics& k = calibration.depth_intrinsics();
  const Eigen::Matrix4d T = calibration.T_base_camera.matrix();
  std::vector<double> local;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) local.push_back(T(r, c));
  }
  std::string y = "%YAML:1.0\n---\n";
  y += "camera_name: " + camera_name + "\n";
  y += "image_width: " + std::to_string(k.width) + "\n";
  y += "image_height: " + std::to_string(k.height) + "\n";
  y += Matrix("camera_matrix", 3, 3, {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1});
  y += Matrix("distortion_coefficients", 1, 5, {0, 0, 0, 0, 0});
  y += "distortion_model: plumb_bob\n";
  y += Matrix("rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  y += Matrix("projection_matrix", 3, 4, {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
  y += Matrix("local_transform", 3, 4, local);
  return y;
}

void ExportDataset(const std::string& dataset_folder,
                   ExportFormat format,
                   const std::string& folder) {
  const fs::path dataset(dataset_folder);
  const fs::path out(folder);
  if (!fs::is_directory(dataset)) {
    throw std::invalid_argument(dataset_folder + ": not a dataset folder");
  }
  const fs::path calibration_file = dataset / "calibration.yaml";
  const DatasetCalibration calibration = fs::exists(calibration_file)
                                             ? LoadDatasetCalibration(calibration_file.string())
                                             : DatasetCalibration::TumDefault();
  if (!fs::exists(dataset / "rgb.txt")) {
    throw std::invalid_argument((dataset / "rgb.txt").string() +
                                ": no such file; every export format needs the RGB images");
  }
  const std::vector<ImagePair> pairs = PairImages(dataset_folder);
  if (pairs.empty()) {
    throw std::invalid_argument((dataset / "depth.txt").string() +
                                ": no depth image has an RGB image within 0.02 s");
  }
  switch (format) {
    case ExportFormat::kTum:
      WriteTum(dataset, out);
      return;
    case ExportFormat::kOrbSlam2:
      RequireRegistered(calibration, dataset, "ORB-SLAM2");
      WriteTum(dataset, out);
      WriteFileAtomic((out / "associations.txt").string(), AssociationsText(pairs));
      WriteFileAtomic((out / "orbslam2.yaml").string(),
                      OrbSlam2SettingsYaml(calibration, FramesPerSecond(pairs)));
      return;
    case ExportFormat::kRtabMap:
      RequireRegistered(calibration, dataset, "RTAB-Map");
      for (const ImagePair& p : pairs) {
        const std::string name = FormatNsAsSeconds(p.depth.stamp_ns) + ".png";
        LinkOrCopy(dataset / p.rgb.file, out / "rgb_sync" / name);
        LinkOrCopy(dataset / p.depth.file, out / "depth_sync" / name);
      }
      CopyIfPresent(dataset, out, "groundtruth.txt");
      WriteFileAtomic((out / "rtabmap_camera.yaml").string(),
                      RtabMapCalibrationYaml(calibration, "rtabmap_camera"));
      return;
    case ExportFormat::kFakenect:
      WriteFakenectDump(dataset_folder, folder);
      return;
  }
}

}  // namespace rgbdlab::io
