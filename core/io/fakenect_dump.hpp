#pragma once

/// A dataset as a fakenect dump: the folder that libfreenect's emulator (fakenect, Debian
/// libfreenect-bin) replays in place of a Kinect v1, so that a simulated run enters through the
/// real libfreenect. INDEX.txt names one file per line in playback order; per depth image:
///   a-T-N-.dump  freenect_raw_tilt_state: the accelerometer in counts (819 per g)
///   d-T-N-.pgm   "P5 640 480 65535\n" and the raw 11-bit disparity, uint16 little-endian
///   r-T-N-.ppm   "P6 640 480 255\n" and the RGB bytes
/// with T the stamp in seconds (fakenect paces playback by it) and N the frame number (the
/// callbacks' timestamp). The raw disparity is the one whose depth (core/kinect_disparity.hpp, in
/// whole millimetres) is the dataset's depth, 2047 where it has none.

#include <string>

namespace rgbdlab::io {

/// Writes the dump of the dataset at `dataset_folder` into `folder` (existing and empty).
/// @throws std::invalid_argument naming the file when the dataset cannot be one: depth registered
///         to RGB (the device's raw disparity is in the IR camera), images other than 640x480, or
///         a depth that no raw disparity gives (a dataset without the sensor's quantisation).
void WriteFakenectDump(const std::string& dataset_folder, const std::string& folder);

}  // namespace rgbdlab::io
