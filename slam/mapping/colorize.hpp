#pragma once

#include <vector>

#include "core/types.hpp"
#include "slam/mapping/voxel_map.hpp"

namespace rgbdlab::slam {

/// The colour of each camera-frame point, read from the frame's RGB image at the pixel that the
/// point projects to (through frame.intrinsics, nearest pixel). Needs the RGB image registered to
/// the depth image (same size); returns an empty vector otherwise. Points that project outside
/// the image or lie behind the camera get mid grey. Filtered points (centroids, smoothed points)
/// thus get the colour of the pixel they now fall on.
std::vector<Rgb8> ColorsFromImage(const PointCloud& points_camera, const SensorFrame& frame);

}  // namespace rgbdlab::slam
