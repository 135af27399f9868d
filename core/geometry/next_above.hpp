#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace rgbdlab::geometry {

/// The next double above x, for x >= 0 (x itself when infinite or NaN): a search that keeps
/// candidates strictly below it accepts a point at exactly x. std::nextafter, without its libm
/// call, which cost as much as a short nearest-neighbour query.
inline double NextAbove(double x) {
  if (!(x >= 0.0) || std::isinf(x)) return x;
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) + 1);
}

}  // namespace rgbdlab::geometry
