#pragma once

/// The report's perspective picture of a reconstructed map beside the true scene: the map's
/// points coloured by their distance to the true surface (`map_error.ply`, the colours of the
/// report's top views: viridis from 0 to the clip distance), and the scene's surface
/// (`scene.ply`) shaded grey, both seen from the same corner above the room, with the ceiling
/// and the two walls nearest the eye cut away, and a colour bar under them.

#include <string>

#include "core/io/ply_io.hpp"
#include "core/types.hpp"
#include "evaluation/render/headless_gl.hpp"

namespace rgbdlab::render {

/// Parameters of MapBesideScene().
struct MapPictureConfig {
  double clip_error_cm = 10.0;   ///< Error at the top of the colour scale [cm] (the report's
                                 ///< MAP_ERROR_CLIP_CM). @pre > 0.
  int panel_width_px = 800;      ///< Width of each of the two pictures. @pre in [64, 4096].
  int panel_height_px = 600;     ///< @pre in [64, 4096].
  double fov_y_deg = 45.0;       ///< @pre in (1, 170).
  double cut_below_top_m = 0.4;  ///< Everything higher than the scene's top minus this is not
                                 ///< drawn (the ceiling), nor what lies within this of the
                                 ///< scene's -x and -y ends (the walls nearest the eye) [m].
                                 ///< @pre >= 0.
  float point_size_px = 2.0f;    ///< @pre in [1, 64].

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
};

/// Colour of a map point `distance_m` from the true surface: viridis over [0, clip_m].
std::array<std::uint8_t, 3> ErrorColor(double distance_m, double clip_m);

/// The view from above one corner of `box` that sees all of it: eye beyond the corner at -x, -y,
/// raised, looking at the box centre.
View OverviewOf(const Eigen::Vector3f& box_min,
                const Eigen::Vector3f& box_max,
                int width_px,
                int height_px,
                double fov_y_deg);

/// The picture: the map in error colours (left) beside the scene (right), over a colour bar.
/// `map_error` holds the points and their `distances`; `scene` the true surface's triangles.
/// @throws std::invalid_argument if the config is invalid, the map has no distances, or the
///         scene has no triangles; std::runtime_error if no headless OpenGL is available.
RgbImage MapBesideScene(const io::PlyMesh& map_error,
                        const io::PlyMesh& scene,
                        const MapPictureConfig& config = {});

}  // namespace rgbdlab::render
