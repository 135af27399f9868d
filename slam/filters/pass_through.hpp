#pragma once

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of PassThrough().
struct PassThroughConfig {
  std::string axis = "z";  ///< Coordinate that is gated: "x", "y" or "z" (3DLM Table B.1: z).
  double min_m = 0.0;      ///< Points below this are dropped [m] (3DLM Table B.1). @pre finite.
  double max_m = 6.0;      ///< Points above this are dropped [m] (3DLM Table B.1). @pre >= min_m.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(axis));
    a->Visit(RGBDLAB_NVP(min_m));
    a->Visit(RGBDLAB_NVP(max_m));
  }
};

/// Keeps the points whose `axis` coordinate lies in [min_m, max_m] (limits inclusive, as
/// pcl::PassThrough), in input order. Non-finite points are dropped.
/// @throws std::exception if the config is invalid.
PointCloud PassThrough(const PointCloud& cloud, const PassThroughConfig& config = {});

}  // namespace rgbdlab::slam
