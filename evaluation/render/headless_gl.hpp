#pragma once

/// Perspective pictures without a display: an OpenGL context on Mesa's surfaceless EGL platform
/// (software rasteriser), drawing shaded triangles and coloured points into an off-screen buffer
/// and reading the pixels back.
///
/// The camera is a pinhole looking from `eye` at `target`, z up; geometry is in world metres.
/// Triangles are shaded on the CPU (Lambert with one light plus ambient), so the picture does not
/// depend on the GL's lighting; points keep their colour. Clip planes cut parts away, so that a
/// room is seen without its ceiling and its near walls.

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::render {

/// Where the picture is taken from.
struct View {
  Eigen::Vector3f eye{-3, -3, 3};   ///< Camera centre, world [m].
  Eigen::Vector3f target{0, 0, 0};  ///< Point at the image centre, world [m].
  float fov_y_deg = 50.0f;          ///< Vertical field of view [deg]. @pre in (1, 170).
  float near_m = 0.05f;             ///< Near plane [m]. @pre > 0.
  float far_m = 200.0f;             ///< Far plane [m]. @pre > near_m.
  int width_px = 800;               ///< @pre in [1, 8192].
  int height_px = 600;              ///< @pre in [1, 8192].

  /// Projects a world point to pixel coordinates (column, row from the top-left corner, pixel
  /// centres at +0.5): what the renderer does, for tests and overlays.
  Eigen::Vector2f Project(const Eigen::Vector3f& p_world) const;
};

/// What one picture holds.
struct Drawing {
  std::vector<Eigen::Vector3f> triangle_vertices;            ///< 3 per triangle, counter-clockwise.
  std::vector<std::array<std::uint8_t, 3>> triangle_colors;  ///< One per triangle.
  std::vector<Eigen::Vector3f> points;                       ///< World [m].
  std::vector<std::array<std::uint8_t, 3>> point_colors;     ///< One per point.
  float point_size_px = 2.0f;                                ///< @pre in [1, 64].
  /// Half-spaces that are drawn, as world planes (a, b, c, d): only where a x + b y + c z + d >= 0
  /// (at most 6; {0, 0, -1, h} drops everything above the height h, a room's ceiling).
  std::vector<Eigen::Vector4f> keep_half_spaces;
  std::array<std::uint8_t, 3> background{255, 255, 255};
  Eigen::Vector3f light_dir{0.3f, 0.5f, -1.0f};  ///< Direction the light travels.
  float ambient = 0.35f;                         ///< Share of light from everywhere.
};

/// An off-screen OpenGL context of a fixed size. Not copyable; one per thread.
class HeadlessGl {
 public:
  /// @throws std::runtime_error naming what failed (no EGL, no surfaceless platform, no context).
  HeadlessGl(int width_px, int height_px);
  ~HeadlessGl();
  HeadlessGl(const HeadlessGl&) = delete;
  HeadlessGl& operator=(const HeadlessGl&) = delete;

  /// Draws `drawing` seen from `view` (whose size must be this context's) and returns the pixels.
  /// @throws std::invalid_argument if the view's size differs or a colour list does not match.
  RgbImage Render(const Drawing& drawing, const View& view);

 private:
  struct Egl;
  std::unique_ptr<Egl> egl_;
  int width_px_;
  int height_px_;
};

}  // namespace rgbdlab::render
