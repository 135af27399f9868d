#pragma once

#include <string>

#include "core/types.hpp"

namespace rgbdlab::io {

/// Reads a TUM trajectory: `timestamp tx ty tz qx qy qz qw` per line, seconds and metres, lines
/// starting with '#' and blank lines ignored. Timestamps are parsed from their text to the nearest
/// nanosecond (ParseSecondsToNs).
/// @throws std::exception naming the file and line for a missing file, a line without 8 numbers,
///         a non-finite value, a zero quaternion or timestamps that go backwards.
Trajectory ReadTumTrajectory(const std::string& path);

/// Reads a KITTI trajectory: 12 numbers per line (3x4 row-major [R|t]); pose i is stamped i
/// seconds, as KITTI's poses carry no time. @throws std::exception naming file and line.
Trajectory ReadKittiTrajectory(const std::string& path);

/// Returns the text of a TUM trajectory (nanosecond stamps printed as seconds with 9 decimals,
/// trimmed to 6 where exact; quaternions with qw >= 0).
std::string FormatTumTrajectory(const Trajectory& trajectory, const std::string& header = "");

/// The pose as a TUM trajectory file holds it: what ReadTumTrajectory returns for the line that
/// FormatTumTrajectory writes (9 decimals, the quaternion normalised again).
Pose RecordedTumPose(const Pose& T);

/// Writes a TUM trajectory atomically (temporary file, then rename).
void WriteTumTrajectory(const std::string& path,
                        const Trajectory& trajectory,
                        const std::string& header = "");

/// Parses a number of seconds to the nearest nanosecond (halves away from zero), from its decimal
/// text without going through a double: "1305031102.175304", "12", "-0.5", and what the TUM and
/// KITTI tools also read: any number of decimals ("0.30000000000000004" from Python) and exponent
/// notation ("1.305031102175304e+09", numpy's %.18e).
/// @return false if the text is not a number or lies beyond int64 nanoseconds (+-292 years).
bool ParseSecondsToNs(const std::string& text, TimestampNs* out);

/// Formats nanoseconds as decimal seconds with 9 decimals, exact and of one width for stamps of
/// one magnitude ("1305031102.175304000", "0.033333333"): every stamp rgbdlab writes.
std::string FormatNsAsSeconds(TimestampNs ns);

}  // namespace rgbdlab::io
