#include "core/types.hpp"

#include <cmath>

namespace rgbdlab {

TimestampNs SecondsToNs(double seconds) {
  return std::llround(seconds * 1e9);
}

std::optional<std::string> CameraIntrinsics::Validate() const {
  if (width < 1 || height < 1) return "CameraIntrinsics::width and height must be >= 1";
  if (!(fx > 0.0) || !(fy > 0.0)) return "CameraIntrinsics::fx and fy must be > 0";
  if (!std::isfinite(cx) || !std::isfinite(cy)) return "CameraIntrinsics::cx and cy must be finite";
  return std::nullopt;
}

}  // namespace rgbdlab
