#include "core/io/accelerometer_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/io/file_io.hpp"
#include "core/io/trajectory_io.hpp"

namespace rgbdlab::io {

namespace {

[[noreturn]] void FailAt(const std::string& path, int line, const std::string& what) {
  throw std::invalid_argument(path + ":" + std::to_string(line) + ": " + what);
}

// " ax ay az" of an accelerometer.txt line
std::string AccelText(const Eigen::Vector3d& a) {
  char buffer[128];
  std::snprintf(buffer, sizeof(buffer), " %.4f %.4f %.4f", a.x(), a.y(), a.z());
  return buffer;
}

}  // namespace

AccelerometerSamples ReadAccelerometer(const std::string& path) {
  const std::string text = ReadTextFile(path);
  AccelerometerSamples samples;
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    for (char& c : line) {
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    }
    const size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string field; fields >> field;) f.push_back(field);
    if (f.size() != 4) {
      FailAt(
          path, number, "expected 4 columns 'timestamp ax ay az', got " + std::to_string(f.size()));
    }
    TimestampNs stamp_ns = 0;
    if (!ParseSecondsToNs(f[0], &stamp_ns)) {
      FailAt(path, number, "timestamp '" + f[0] + "' is not a decimal number of seconds");
    }
    Eigen::Vector3d a;
    for (int i = 0; i < 3; ++i) {
      const std::string& field = f[static_cast<size_t>(i) + 1];
      char* end = nullptr;
      a[i] = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0')
        FailAt(path, number, "'" + field + "' is not a number");
      if (!std::isfinite(a[i])) FailAt(path, number, "non-finite value '" + field + "'");
    }
    if (!samples.empty() && stamp_ns < samples.stamps_ns.back()) {
      FailAt(path,
             number,
             "timestamps must not decrease (" + f[0] + " after " +
                 FormatNsAsSeconds(samples.stamps_ns.back()) + ")");
    }
    samples.Append(stamp_ns, a);
  }
  return samples;
}

std::string FormatAccelerometer(const AccelerometerSamples& samples, const std::string& header) {
  std::string out = "# accelerometer data\n";
  if (!header.empty()) out += "# " + header + "\n";
  out += "# timestamp ax ay az\n";
  for (size_t i = 0; i < samples.size(); ++i) {
    out += FormatNsAsSeconds(samples.stamps_ns[i]) + AccelText(samples.accel_mps2[i]) + "\n";
  }
  return out;
}

Eigen::Vector3d RecordedAccelerometer(const Eigen::Vector3d& accel_mps2) {
  const std::string text = AccelText(accel_mps2);
  Eigen::Vector3d a;
  const char* at = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    a[i] = std::strtod(at, &end);
    at = end;
  }
  return a;
}

}  // namespace rgbdlab::io
