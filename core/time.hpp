#pragma once

/// Lookups by time over sorted stamps: the one nearest-in-time search that the dataset reader
/// (pairing depth with rgb, odometry, localizer and accelerometer samples) and the evaluation
/// (pairing an estimate's stamps with the truth) share.

#include <cstddef>
#include <optional>
#include <vector>

#include "core/types.hpp"

namespace rgbdlab {

/// A stamp found by NearestInTime().
struct NearestStamp {
  size_t index = 0;               ///< Its index in the searched stamps.
  TimestampNs difference_ns = 0;  ///< |its stamp - the stamp looked up| [ns].
};

/// The stamp of `stamps_ns` nearest to `stamp_ns` (of two equally near, the later one);
/// std::nullopt when `stamps_ns` is empty. Callers apply their own window to difference_ns.
/// @pre stamps_ns is sorted in increasing order.
std::optional<NearestStamp> NearestInTime(const std::vector<TimestampNs>& stamps_ns,
                                          TimestampNs stamp_ns);

}  // namespace rgbdlab
