#pragma once

/// PNG images in the TUM RGB-D conventions: 8-bit RGB colour, 16-bit depth with 5000 = 1 m and
/// 0 = no measurement, 16-bit object labels.

#include <string>
#include <vector>

#include "core/types.hpp"

namespace rgbdlab::io {

/// TUM's depth scale: PNG value per metre.
inline constexpr double kTumDepthScale = 5000.0;

/// Encodes images to PNG bytes (deterministic for the same pixels).
std::vector<unsigned char> EncodeRgbPng(const RgbImage& image);
std::vector<unsigned char> EncodeDepthPng(const DepthImage& image,
                                          double depth_scale = kTumDepthScale);
std::vector<unsigned char> EncodeLabelPng(const LabelImage& image);

/// The depth as a depth PNG holds it: what ReadDepthPng returns for EncodeDepthPng's bytes (each
/// value on the 1/depth_scale grid; 0 where a PNG cannot hold it: none, negative, NaN, too far).
DepthImage QuantizeDepth(DepthImage image, double depth_scale = kTumDepthScale);

/// Reads PNGs. @throws std::exception naming the path if the file is missing, truncated or of the
/// wrong kind (an 8-bit image where 16-bit depth was expected, wrong channel count).
RgbImage ReadRgbPng(const std::string& path);
DepthImage ReadDepthPng(const std::string& path, double depth_scale = kTumDepthScale);
LabelImage ReadLabelPng(const std::string& path);

}  // namespace rgbdlab::io
