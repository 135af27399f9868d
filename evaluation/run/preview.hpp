#pragma once

/// A contact sheet of a few frames for people to look at: per row RGB | depth | object labels.

#include <string>
#include <vector>

#include "core/types.hpp"

namespace rgbdlab::eval {

/// Writes `frames` as a PNG contact sheet at `path` (each image scaled to half size). Depth is
/// coloured from near (0.5 m) to far (max_depth_m), black where there is no measurement.
void WritePreview(const std::string& path,
                  const std::vector<Frame>& frames,
                  double max_depth_m = 8.0);

}  // namespace rgbdlab::eval
