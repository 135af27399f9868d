#include "core/io/trajectory_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {

bool ParseSecondsToNs(const std::string& text, TimestampNs* out) {
  // the number as its significant digits and a power of ten: value = digits * 10^exponent
  size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) negative = text[i++] == '-';
  std::string digits;
  long exponent = 0;
  bool any_digit = false;
  for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
    any_digit = true;
    if (!digits.empty() || text[i] != '0') digits += text[i];
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      any_digit = true;
      if (!digits.empty() || text[i] != '0') digits += text[i];
      --exponent;
    }
  }
  if (!any_digit) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exponent_negative = false;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) exponent_negative = text[i++] == '-';
    long written = 0;
    bool any_exponent_digit = false;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      any_exponent_digit = true;
      if (written < 100'000) written = written * 10 + (text[i] - '0');
    }
    if (!any_exponent_digit) return false;
    exponent += exponent_negative ? -written : written;
  }
  if (i != text.size()) return false;

  // nanoseconds = digits * 10^(exponent + 9), rounded to the nearest (halves away from zero)
  const long shift = exponent + 9;
  std::string whole = digits;
  bool round_up = false;
  if (shift >= 0) {
    if (!digits.empty()) whole.append(static_cast<size_t>(std::min(shift, 40L)), '0');
  } else {
    const long drop = -shift;
    if (drop >= static_cast<long>(digits.size())) {
      round_up = drop == static_cast<long>(digits.size()) && digits[0] >= '5';
      whole.clear();
    } else {
      round_up = digits[digits.size() - drop] >= '5';
      whole.resize(digits.size() - drop);
    }
  }
  if (whole.size() > 19) return false;  // beyond int64 nanoseconds (292 years)
  unsigned long long ns = 0;
  for (const char c : whole) ns = ns * 10 + static_cast<unsigned long long>(c - '0');
  if (round_up) ++ns;
  if (ns > static_cast<unsigned long long>(std::numeric_limits<TimestampNs>::max())) return false;
  *out = negative ? -static_cast<TimestampNs>(ns) : static_cast<TimestampNs>(ns);
  return true;
}

std::string FormatNsAsSeconds(TimestampNs ns) {
  const bool negative = ns < 0;
  const std::uint64_t abs_ns = negative ? static_cast<std::uint64_t>(-ns) : ns;
  char buffer[48];
  std::snprintf(buffer,
                sizeof(buffer),
                "%s%llu.%09llu",
                negative ? "-" : "",
                static_cast<unsigned long long>(abs_ns / 1'000'000'000),
                static_cast<unsigned long long>(abs_ns % 1'000'000'000));
  return buffer;
}

namespace {

[[noreturn]] void FailAt(const std::string& path, int line, const std::string& what) {
  throw std::invalid_argument(path + ":" + std::to_string(line) + ": " + what);
}

// splits a line on whitespace (and commas, which some tools write)
std::vector<std::string> Fields(const std::string& line) {
  std::string cleaned = line;
  for (char& c : cleaned) {
    if (c == ',' || c == '\t' || c == '\r') c = ' ';
  }
  std::vector<std::string> fields;
  std::istringstream in(cleaned);
  for (std::string f; in >> f;) fields.push_back(f);
  return fields;
}

double ParseFinite(const std::string& text, const std::string& path, int line) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') FailAt(path, line, "'" + text + "' is not a number");
  if (!std::isfinite(value)) FailAt(path, line, "non-finite value '" + text + "'");
  return value;
}

// " tx ty tz qx qy qz qw" of a TUM line: 9 decimals, qw >= 0
std::string TumPoseText(const Pose& T) {
  Eigen::Quaterniond q(T.linear());
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::Vector3d t = T.translation();
  char buffer[256];
  std::snprintf(buffer,
                sizeof(buffer),
                " %.9f %.9f %.9f %.9f %.9f %.9f %.9f",
                t.x(),
                t.y(),
                t.z(),
                q.x(),
                q.y(),
                q.z(),
                q.w());
  return buffer;
}

// the pose of a TUM line's numbers tx ty tz qx qy qz qw (the quaternion normalised)
Pose TumPose(const double v[7]) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return pose;
}

template <typename OnLine>
void ForEachDataLine(const std::string& path, OnLine on_line) {
  const std::string text = ReadTextFile(path);
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    on_line(Fields(line), number);
  }
}

}  // namespace

Trajectory ReadTumTrajectory(const std::string& path) {
  Trajectory trajectory;
  ForEachDataLine(path, [&](const std::vector<std::string>& f, int line) {
    if (f.size() != 8) {
      FailAt(
          path,
          line,
          "expected 8 columns 'timestamp tx ty tz qx qy qz qw', got " + std::to_string(f.size()));
    }
    TimestampNs stamp_ns = 0;
    if (!ParseSecondsToNs(f[0], &stamp_ns)) {
      FailAt(path, line, "timestamp '" + f[0] + "' is not a number of seconds");
    }
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = ParseFinite(f[i + 1], path, line);
    if (Eigen::Vector4d(v[3], v[4], v[5], v[6]).norm() < 1e-6) {
      FailAt(path, line, "quaternion has zero length");
    }
    if (!trajectory.empty() && stamp_ns < trajectory.stamps_ns.back()) {
      FailAt(path,
             line,
             "timestamps must not decrease (" + f[0] + " after " +
                 FormatNsAsSeconds(trajectory.stamps_ns.back()) + ")");
    }
    trajectory.Append(stamp_ns, TumPose(v));
  });
  if (trajectory.empty()) throw std::invalid_argument(path + ": no poses in trajectory file");
  return trajectory;
}

Trajectory ReadKittiTrajectory(const std::string& path) {
  Trajectory trajectory;
  ForEachDataLine(path, [&](const std::vector<std::string>& f, int line) {
    if (f.size() != 12) {
      FailAt(path, line, "expected 12 numbers (3x4 row-major), got " + std::to_string(f.size()));
    }
    Eigen::Matrix<double, 3, 4> m;
    for (int i = 0; i < 12; ++i) m(i / 4, i % 4) = ParseFinite(f[i], path, line);
    Pose pose = Pose::Identity();
    // re-orthonormalise the rotation, which KITTI prints with 6 to 9 digits
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.leftCols<3>(),
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    pose.linear() = svd.matrixU() * svd.matrixV().transpose();
    pose.translation() = m.col(3);
    trajectory.Append(static_cast<TimestampNs>(trajectory.size()) * 1'000'000'000, pose);
  });
  if (trajectory.empty()) throw std::invalid_argument(path + ": no poses in trajectory file");
  return trajectory;
}

std::string FormatTumTrajectory(const Trajectory& trajectory, const std::string& header) {
  std::string out;
  if (!header.empty()) out += "# " + header + "\n";
  out += "# timestamp tx ty tz qx qy qz qw\n";
  for (size_t i = 0; i < trajectory.size(); ++i) {
    out += FormatNsAsSeconds(trajectory.stamps_ns[i]) + TumPoseText(trajectory.T_parent_body[i]) +
           "\n";
  }
  return out;
}

Pose RecordedTumPose(const Pose& T) {
  const std::string text = TumPoseText(T);
  double v[7];
  const char* at = text.c_str();
  for (double& value : v) {
    char* end = nullptr;
    value = std::strtod(at, &end);
    at = end;
  }
  return TumPose(v);
}

void WriteTumTrajectory(const std::string& path,
                        const Trajectory& trajectory,
                        const std::string& header) {
  WriteFileAtomic(path, FormatTumTrajectory(trajectory, header));
}

}  // namespace rgbdlab::io
