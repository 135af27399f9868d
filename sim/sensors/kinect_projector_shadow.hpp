#pragma once

/// Step 1 of a Kinect capture, second half: the IR projector's shadow, in image space.
///
/// The projector sits at +b along x of the ir camera with parallel optical axes, so the pair is
/// rectified: the projector ray to the surface point of pixel (u, v) lies in image row v, at
/// projector column u_p = u - f b / Z. A point is in shadow iff a pixel right of it (u_j > u) has
/// u_p,j <= u_p: an occluder on its projector ray, nearer the projector. One right-to-left scan
/// per row with the running minimum of u_p; the shadow behind a step from Z_fg to Z_bg is then
/// f b (1/Z_fg - 1/Z_bg) px wide. Assumption: only surfaces the ir camera sees cast shadows (an
/// occluder outside its view, or hidden from it, is ignored).
///
/// Its config part: KinectConfig::projector_shadow (on/off), projector_baseline_m and the ir
/// camera's fx.

#include "sim/sensors/kinect_config.hpp"

namespace rgbdlab::sim::kinect {

/// A surface point is shadowed when an occluder's projector column is this far left of its own
/// [px]: rounding of the hit depths must not shadow a surface lit at a steep angle.
constexpr float kShadowTolerancePx = 1e-2f;

/// f b [px m]: the projector's disparity of a point at depth Z is f b / Z px.
float ProjectorDisparityScalePxM(const KinectConfig& config);

/// Clears 1/Z (`inv_a`, `inv_b`) where the projector cannot light the surface, in two image rows
/// of `width` pixels side by side (each row's running minimum is a chain of dependent operations,
/// and two chains overlap). `z_a`, `z_b`: depth along each ray [m], 0 = nothing hit (no surface,
/// no occluder). The rows may be the same row. `scratch`: 4 * width floats.
void ShadowRowPair(float fb_px_m,
                   const float* z_a,
                   float* inv_a,
                   const float* z_b,
                   float* inv_b,
                   int width,
                   float* scratch);

}  // namespace rgbdlab::sim::kinect
