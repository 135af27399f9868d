#pragma once

/// Procedural textures (deterministic, seeded, seamlessly tiling) and texture images from files.
///
/// Feature matching on the RGB image (ORB) needs texture everywhere, so walls, floors and
/// furniture get generated patterns instead of flat colours. Every generator is a pure function
/// of its TextureSpec: the same spec gives the same bytes on every machine.
///
/// Generators (`generator:` in a scene file) and what `cells`, `color_a`, `color_b` and
/// `contrast` mean for each:
///   checkerboard  cells x cells squares of color_a and color_b
///   tiles         cells x cells floor tiles of color_a (brightness varied by contrast), grout
///                 lines of color_b, fine speckle
///   noise         fractal value noise blending color_a and color_b; cells = base frequency
///   speckle       painted-wall plaster: faint noise on color_a with `cells` x 10 small marks
///                 (dots, scuffs, short strokes) of color_b
///   poster        a random poster: background, `cells` rectangles and blobs, lines of text-like
///                 dashes, a frame; colours random from the seed
///   wood          wood grain along u, color_a light and color_b dark; cells = planks across v
///   brick         `cells` brick courses of color_a (varied) in mortar of color_b
///   door          a panelled door of color_a with bevel lines in color_b, `cells` panels and a
///                 handle; meant for `texture_fit: true`
///   carpet        dense two-colour fibre noise of color_a and color_b
/// A colour left at its default (-1, -1, -1) takes the generator's own default. In a scene file,
/// a material that gives `color` sets an unset color_a to that colour and an unset color_b to
/// half of it, so `{color: [0.2, 0.3, 0.6], texture: {generator: noise}}` is blue noise.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::scenes {

/// A texture: either a generator with parameters, or an image file.
struct TextureSpec {
  std::string generator;  ///< One of the generators above; empty when `file` is given.
  std::string file;       ///< PNG/JPEG path, relative to the scene file; empty for a generator.
  int seed = -1;          ///< Random seed; -1 = the id of the object that uses it.
  int size_px = 512;      ///< Width and height of a generated texture [px]. @pre 16..4096.
  int cells = 8;          ///< Pattern count (squares, tiles, courses, elements...). @pre >= 1.
  Eigen::Vector3d color_a{-1.0, -1.0, -1.0};  ///< Main colour, RGB in [0, 1]; -1 = default.
  Eigen::Vector3d color_b{-1.0, -1.0, -1.0};  ///< Second colour, RGB in [0, 1]; -1 = default.
  double contrast = 0.5;                      ///< Strength of the variation [0, 1].

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(generator));
    a->Visit(RGBDLAB_NVP(file));
    a->Visit(RGBDLAB_NVP(seed));
    a->Visit(RGBDLAB_NVP(size_px));
    a->Visit(RGBDLAB_NVP(cells));
    a->Visit(RGBDLAB_NVP(color_a));
    a->Visit(RGBDLAB_NVP(color_b));
    a->Visit(RGBDLAB_NVP(contrast));
  }
};

/// Names of the generators, for messages and tests.
const std::vector<std::string>& TextureGeneratorNames();

/// Generates the texture that `spec.generator` names (a seed of -1 is taken as 0).
/// @throws std::invalid_argument if the generator is unknown or the spec is invalid.
RgbImage GenerateTexture(const TextureSpec& spec);

/// Loads an 8-bit image file (PNG, JPEG, ...) as RGB.
/// @throws std::runtime_error naming the path if it is missing or not a readable image.
RgbImage LoadTextureImage(const std::string& path);

}  // namespace rgbdlab::scenes
