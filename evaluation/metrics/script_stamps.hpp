#pragma once

/// Timestamps as the TUM benchmark scripts see them. The scripts read stamps with Python's float(),
/// so they compare, subtract and sort float64 seconds, and they keep trajectories in dicts keyed by
/// those floats. Reproducing their pairings digit for digit means doing the same.

#include <cstddef>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rgbdlab::eval {

/// The stamps of a trajectory as float64 seconds, deduplicated the way a Python dict keyed by
/// stamp is: of several poses whose stamps are the same float, the last one is kept.
struct ScriptStamps {
  std::vector<double> seconds;  ///< Strictly increasing.
  std::vector<size_t> index;    ///< Index into the trajectory of each kept pose.
};

/// Returns the nearest float64 to `stamp_ns` / 1e9: what float() returns for the stamp's decimal.
double ScriptSeconds(TimestampNs stamp_ns);

/// Converts and deduplicates the stamps of `trajectory`; `what` names it in errors.
/// @throws std::exception if the stamps decrease or the pose count differs from the stamp count.
ScriptStamps MakeScriptStamps(const Trajectory& trajectory, const std::string& what);

}  // namespace rgbdlab::eval
