#include "core/types.hpp"

#include <cmath>
#include <string>

namespace rgbdlab {
namespace {

// Most pixels an image may have (4096 x 4096, 27 times a Kinect's 640 x 480): an image size is
// checked against it before any image, ray buffer or cloud of that size is allocated.
constexpr long long kMaxImagePixels = 4096LL * 4096LL;

}  // namespace

TimestampNs SecondsToNs(double seconds) {
  return std::llround(seconds * 1e9);
}

std::optional<std::string> CameraIntrinsics::Validate() const {
  if (width < 1 || height < 1) return "CameraIntrinsics::width and height must be >= 1";
  if (static_cast<long long>(width) * height > kMaxImagePixels) {
    return "CameraIntrinsics::width x height " + std::to_string(width) + "x" +
           std::to_string(height) + " is more than the limit of " +
           std::to_string(kMaxImagePixels) + " pixels (4096x4096)";
  }
  if (!(fx > 0.0) || !(fy > 0.0)) return "CameraIntrinsics::fx and fy must be > 0";
  if (!std::isfinite(cx) || !std::isfinite(cy)) return "CameraIntrinsics::cx and cy must be finite";
  return std::nullopt;
}

}  // namespace rgbdlab
