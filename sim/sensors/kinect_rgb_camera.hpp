#pragma once

/// Step 3 of a Kinect capture: the rgb camera. Each pixel's colour is its surface's albedo
/// (texture, at the level of the pixel's footprint, or material colour) times Lambertian light,
/// 255 (ambient + (1 - ambient) max(0, n.l)) with the normal turned towards the camera, plus
/// sensor noise of `rgb_sigma` levels per channel; and the noise-free depth and object id of every
/// rgb pixel (the truth of a registered capture).
///
/// Its config part: KinectConfig::rgb_intrinsics, T_ir_rgb (the camera's pose) and
/// KinectNoiseConfig::rgb_sigma; the light is the scene's (light_dir_world, ambient).

#include <cstdint>

#include <tbb/task_arena.h>

#include "core/types.hpp"
#include "sim/sensors/kinect_config.hpp"

namespace rgbdlab::sim {
class WorldSnapshot;
}  // namespace rgbdlab::sim

namespace rgbdlab::sim::kinect {

/// The rgb sensor's noise of one image row: `sigma` times three approximately normal draws per
/// pixel, one per channel, interleaved as the row's bytes (3 * width floats into `noise`). Pixel u
/// draws word u of the RowRng of `row_seed`, and channel c sums its 7-bit fields at bits 21 c,
/// 21 c + 7 and 21 c + 14 (Irwin-Hall, n = 3, scaled to unit variance: mean 3 * 127 / 2, variance
/// 3 * (128^2 - 1) / 12). `words`: `width` of scratch.
void RgbRowNoise(
    std::uint64_t row_seed, float sigma, int width, std::uint64_t* words, float* noise);

/// 8-bit levels of `n` floats, clamped to [0, 255] and rounded half up.
void ToBytes(const float* in, int n, std::uint8_t* out);

/// Casts the rgb rays seen from `T_world_rgb` into `world`: the colour image into `*rgb` (sized
/// here), and the depth along each ray [m] (0 = nothing hit) and object id (0 = nothing) into
/// `z_out` and `ids_out` (rgb_intrinsics.width * height each). `rgb_seed` seeds a generator per
/// image row.
void CastRgbRays(const KinectConfig& config,
                 const WorldSnapshot& world,
                 const Pose& T_world_rgb,
                 std::uint64_t rgb_seed,
                 tbb::task_arena& arena,
                 RgbImage* rgb,
                 float* z_out,
                 std::uint16_t* ids_out);

}  // namespace rgbdlab::sim::kinect
