#include "slam/filters/pass_through.hpp"

#include <cmath>
#include <stdexcept>

namespace rgbdlab::slam {

std::optional<std::string> PassThroughConfig::Validate() const {
  if (axis != "x" && axis != "y" && axis != "z") {
    return "PassThroughConfig::axis must be \"x\", \"y\" or \"z\", got \"" + axis + "\"";
  }
  if (!std::isfinite(min_m)) return "PassThroughConfig::min_m must be finite";
  if (!(max_m >= min_m)) return "PassThroughConfig::max_m must be >= min_m";
  return std::nullopt;
}

PointCloud PassThrough(const PointCloud& cloud, const PassThroughConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const int axis = config.axis[0] - 'x';
  PointCloud out;
  out.reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) {
    if (!p.allFinite()) continue;
    if (p[axis] >= config.min_m && p[axis] <= config.max_m) out.push_back(p);
  }
  return out;
}

}  // namespace rgbdlab::slam
