#include "slam/registration/icp.hpp"

#include <cmath>

namespace rgbdlab::slam {

std::optional<std::string> IcpConfig::Validate() const {
  if (!(max_correspondence_m > 0.0) || !std::isfinite(max_correspondence_m)) {
    return "IcpConfig::max_correspondence_m must be > 0 and finite";
  }
  if (max_iterations < 1) return "IcpConfig::max_iterations must be >= 1";
  if (!(transformation_epsilon >= 0.0) || !std::isfinite(transformation_epsilon)) {
    return "IcpConfig::transformation_epsilon must be >= 0 and finite";
  }
  if (!std::isfinite(euclidean_fitness_epsilon)) {
    return "IcpConfig::euclidean_fitness_epsilon must be finite";
  }
  if (!(fitness_max_distance_m >= 0.0) || !std::isfinite(fitness_max_distance_m)) {
    return "IcpConfig::fitness_max_distance_m must be >= 0 and finite";
  }
  return std::nullopt;
}

const char* ToString(IcpTermination termination) {
  switch (termination) {
    case IcpTermination::kNotRun:
      return "not_run";
    case IcpTermination::kMaxIterations:
      return "max_iterations";
    case IcpTermination::kTransformEpsilon:
      return "transform_epsilon";
    case IcpTermination::kAbsoluteMse:
      return "absolute_mse";
    case IcpTermination::kRelativeMse:
      return "relative_mse";
    case IcpTermination::kTooFewCorrespondences:
      return "too_few_correspondences";
  }
  return "unknown";
}

}  // namespace rgbdlab::slam
