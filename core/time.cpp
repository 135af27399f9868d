#include "core/time.hpp"

#include <algorithm>
#include <cstdlib>

namespace rgbdlab {

std::optional<NearestStamp> NearestInTime(const std::vector<TimestampNs>& stamps_ns,
                                          TimestampNs stamp_ns) {
  if (stamps_ns.empty()) return std::nullopt;
  // the first stamp not before stamp_ns and the one before it are the only candidates
  const auto after = std::lower_bound(stamps_ns.begin(), stamps_ns.end(), stamp_ns);
  std::optional<NearestStamp> best;
  for (const auto c : {after, after == stamps_ns.begin() ? after : after - 1}) {
    if (c == stamps_ns.end()) continue;
    const TimestampNs difference_ns = std::llabs(*c - stamp_ns);
    if (!best || difference_ns < best->difference_ns) {
      best = NearestStamp{static_cast<size_t>(c - stamps_ns.begin()), difference_ns};
    }
  }
  return best;
}

}  // namespace rgbdlab
