#pragma once

/// A simple articulated-looking person made of boxes, cylinders and spheres, merged into one mesh.

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "scenes/scene.hpp"

namespace rgbdlab::scenes {

/// Parameters of MakeHumanoid().
struct HumanoidConfig {
  double height_m = 1.75;        ///< Standing height, sole to crown [m]. @pre in (0.3, 3].
  double stride_deg = 0.0;       ///< Legs swung apart by +-stride/2 about the hips, arms opposite
                                 ///< [deg]; 0 = standing, about 30 = mid-walk. @pre in [0, 90].
  int segments = 12;             ///< Facets around limbs and the head. @pre >= 4.
  double texture_scale_m = 0.5;  ///< Metres per texture repeat on the body parts [m]. @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(height_m));
    a->Visit(RGBDLAB_NVP(stride_deg));
    a->Visit(RGBDLAB_NVP(segments));
    a->Visit(RGBDLAB_NVP(texture_scale_m));
  }
};

/// A person standing on the object origin (soles at z = 0, centred between the feet), facing +x,
/// left along +y: feet, legs, pelvis, torso, neck, head, arms and hands. Proportions are those of
/// a 1.75 m adult scaled to `height_m`; the top of the head is at z = height_m.
/// @throws std::invalid_argument if the config is invalid.
TriangleMesh MakeHumanoid(const HumanoidConfig& config = {});

}  // namespace rgbdlab::scenes
