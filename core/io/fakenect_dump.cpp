#include "core/io/fakenect_dump.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <libfreenect.h>

#include "core/io/accelerometer_io.hpp"
#include "core/io/dataset_export.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/kinect_disparity.hpp"

namespace rgbdlab::io {

namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kGravityMps2 = 9.80665;  // libfreenect's conversion of counts

// the raw disparity whose reported depth is `z_m` (whole millimetres), or -1 when none is
long RawOfDepth(const KinectDisparityLaw& law, double z_m) {
  if (z_m == 0.0) return law.raw_invalid;
  const long mm = std::lround(z_m * 1000.0);
  const long guess = RawDisparityOf(law, 1.0 / z_m);
  for (const long raw : {guess, guess - 1, guess + 1, guess - 2, guess + 2}) {
    if (raw < 0 || raw >= law.raw_invalid) continue;
    if (std::lround(DepthOfRawDisparity(law, raw, true) * 1000.0) == mm) return raw;
  }
  return -1;
}

std::string Bytes(const std::string& header, const void* data, size_t size) {
  std::string out = header;
  out.append(static_cast<const char*>(data), size);
  return out;
}

// the depth PGM: fakenect copies the bytes after the header line into the 11-bit buffer
std::string DepthPgm(const DepthImage& depth, const fs::path& file) {
  const KinectDisparityLaw law;
  std::vector<unsigned char> bytes;
  bytes.reserve(depth.depth_m.size() * 2);
  for (size_t i = 0; i < depth.depth_m.size(); ++i) {
    const long raw = RawOfDepth(law, depth.depth_m[i]);
    if (raw < 0) {
      throw std::invalid_argument(
          file.string() + ": pixel (" + std::to_string(i % kWidth) + ", " +
          std::to_string(i / kWidth) + ") has depth " + std::to_string(depth.depth_m[i]) +
          " m, which no raw Kinect disparity gives (only datasets simulated with the sensor's "
          "quantisation become dumps)");
    }
    bytes.push_back(static_cast<unsigned char>(raw & 0xff));  // little-endian, as the device
    bytes.push_back(static_cast<unsigned char>(raw >> 8));
  }
  return Bytes("P5 640 480 65535\n", bytes.data(), bytes.size());
}

std::string TiltDump(const Eigen::Vector3d& accel_mps2) {
  freenect_raw_tilt_state state;
  std::memset(&state, 0, sizeof(state));
  auto counts = [](double a) {
    return static_cast<int16_t>(std::lround(a / kGravityMps2 * FREENECT_COUNTS_PER_G));
  };
  state.accelerometer_x = counts(accel_mps2.x());
  state.accelerometer_y = counts(accel_mps2.y());
  state.accelerometer_z = counts(accel_mps2.z());
  state.tilt_status = TILT_STATUS_STOPPED;
  return Bytes("", &state, sizeof(state));
}

}  // namespace

void WriteFakenectDump(const std::string& dataset_folder, const std::string& folder) {
  const fs::path dataset(dataset_folder);
  const fs::path out(folder);
  const fs::path calibration_file = dataset / "calibration.yaml";
  const DatasetCalibration calibration = fs::exists(calibration_file)
                                             ? LoadDatasetCalibration(calibration_file.string())
                                             : DatasetCalibration::TumDefault();
  if (calibration.depth_registered) {
    throw std::invalid_argument(calibration_file.string() +
                                ": depth_registered is true, but a Kinect's raw disparity is in "
                                "the IR camera (simulate with --set sensor.register_depth=false)");
  }
  AccelerometerSamples accelerometer;
  if (fs::exists(dataset / "accelerometer.txt")) {
    accelerometer = ReadAccelerometer((dataset / "accelerometer.txt").string());
  }
  std::string index;
  long n = 0;
  for (const ImagePair& pair : PairImages(dataset_folder)) {
    const DepthImage depth =
        ReadDepthPng((dataset / pair.depth.file).string(), calibration.depth_scale);
    const RgbImage rgb = ReadRgbPng((dataset / pair.rgb.file).string());
    if (depth.width != kWidth || depth.height != kHeight || rgb.width != kWidth ||
        rgb.height != kHeight) {
      throw std::invalid_argument((dataset / pair.depth.file).string() +
                                  ": a fakenect dump holds 640x480 images only");
    }
    char stem[64];
    std::snprintf(stem, sizeof(stem), "-%.6f-%ld-", NsToSeconds(pair.depth.stamp_ns), n++);
    const long a = NearestWithin(accelerometer.stamps_ns, pair.depth.stamp_ns, kMaxAssociationNs);
    if (a >= 0) {
      const std::string name = std::string("a") + stem + ".dump";
      WriteFileAtomic((out / name).string(), TiltDump(accelerometer.accel_mps2[a]));
      index += name + "\n";
    }
    const std::string d = std::string("d") + stem + ".pgm";
    WriteFileAtomic((out / d).string(), DepthPgm(depth, dataset / pair.depth.file));
    const std::string r = std::string("r") + stem + ".ppm";
    WriteFileAtomic((out / r).string(), Bytes("P6 640 480 255\n", rgb.rgb.data(), rgb.rgb.size()));
    index += d + "\n" + r + "\n";
  }
  WriteFileAtomic((out / "INDEX.txt").string(), index);
}

}  // namespace rgbdlab::io
