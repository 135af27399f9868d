#pragma once

/// Every constant of the emulated Microsoft Kinect v1 in one place: `KinectConfig{}` is the
/// device, `KinectConfig::Noiseless()` is exact geometry for tests.
///
/// Sources:
///  - [Burrus] N. Burrus, Kinect calibration (depth and RGB intrinsics, depth-to-RGB offset,
///    raw-disparity-to-depth law), as used by paper 002 (shared/papers/002_*.txt).
///  - [Nguyen] C. V. Nguyen, S. Izadi, D. Lovell, "Modeling Kinect Sensor Noise for Improved 3D
///    Reconstruction and Tracking", 3DIMPVT 2012: axial and lateral noise, incidence limits.
///  - [Khoshelham] K. Khoshelham, S. O. Elberink, "Accuracy and Resolution of Kinect Depth Data",
///    Sensors 2012: 7.5 cm projector baseline, 1/8 px disparity step, 9x9 correlation window.
///  - [OpenNI] OpenNI / libfreenect: 11-bit raw disparity, depth in whole millimetres.

#include <optional>
#include <string>

#include "core/kinect_disparity.hpp"
#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::sim {

/// The device's disparity measurement grid: depth is measured as an 11-bit raw disparity, one raw
/// step being 1/8 px, and reported in whole millimetres.
struct KinectQuantisationConfig {
  bool enabled = true;  ///< Snap depth to the raw-disparity grid and to whole millimetres.
  /// Step of 1/Z per raw disparity unit [1/m] ([OpenNI]: 1/8 px over f*b). @pre > 0.
  double step_inv_m = KinectDisparityLaw{}.step_inv_m;
  /// 1/Z at raw disparity 0 [1/m]; 1/Z = offset_inv_m - raw * step_inv_m ([Burrus]). @pre > 0.
  double offset_inv_m = KinectDisparityLaw{}.offset_inv_m;
  /// Raw value that means "no measurement" (2^11 - 1); valid raws are [0, raw_invalid). @pre > 0.
  int raw_invalid = KinectDisparityLaw{}.raw_invalid;
  bool round_to_mm = true;  ///< Report whole millimetres ([OpenNI] depth maps are uint16 mm).

  /// The law with these constants (core/kinect_disparity.hpp).
  KinectDisparityLaw law() const { return {step_inv_m, offset_inv_m, raw_invalid}; }

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(step_inv_m));
    a->Visit(RGBDLAB_NVP(offset_inv_m));
    a->Visit(RGBDLAB_NVP(raw_invalid));
    a->Visit(RGBDLAB_NVP(round_to_mm));
  }
};

/// Random errors of depth [Nguyen] and of the RGB sensor. Depth noise is added in disparity
/// (1/Z) space, so that quantised values stay on the raw grid.
struct KinectNoiseConfig {
  bool axial = true;  ///< Axial (along z) noise, sigma_z(z, theta) of [Nguyen] eq. (1)-(2).
  /// sigma_z = a + b (z - z0)^2 [+ c / sqrt(z) * theta^2 / (pi/2 - theta)^2 beyond theta_0].
  double axial_a_m = 0.0012;         ///< a [m] ([Nguyen]). @pre >= 0.
  double axial_b_per_m = 0.0019;     ///< b [1/m] ([Nguyen]). @pre >= 0.
  double axial_z0_m = 0.4;           ///< z0 [m] ([Nguyen]). @pre >= 0.
  double axial_c_m = 0.0001;         ///< c [m^1.5] of the angle term ([Nguyen]). @pre >= 0.
  double axial_angle_from_deg = 60;  ///< theta_0: angle term only beyond [deg]. @pre in [0, 90].
  /// [Nguyen] measured sigma_z on the device's output, quantisation included: when quantising,
  /// add only the remainder sqrt(sigma_d^2 - step^2 / 12) in 1/Z so that the output has sigma_z.
  bool axial_sigma_includes_quantisation = true;
  bool lateral = true;  ///< Lateral (in-image) noise, sigma_L(theta) of [Nguyen] eq. (3).
  /// sigma_L = a + b theta / (pi/2 - theta) [px], theta in radians.
  double lateral_a_px = 0.8;    ///< a [px] ([Nguyen]). @pre >= 0.
  double lateral_b_px = 0.035;  ///< b [px] ([Nguyen]). @pre >= 0.
  double rgb_sigma = 2.0;       ///< RGB sensor noise, per channel [8-bit levels]. @pre >= 0.

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(axial));
    a->Visit(RGBDLAB_NVP(axial_a_m));
    a->Visit(RGBDLAB_NVP(axial_b_per_m));
    a->Visit(RGBDLAB_NVP(axial_z0_m));
    a->Visit(RGBDLAB_NVP(axial_c_m));
    a->Visit(RGBDLAB_NVP(axial_angle_from_deg));
    a->Visit(RGBDLAB_NVP(axial_sigma_includes_quantisation));
    a->Visit(RGBDLAB_NVP(lateral));
    a->Visit(RGBDLAB_NVP(lateral_a_px));
    a->Visit(RGBDLAB_NVP(lateral_b_px));
    a->Visit(RGBDLAB_NVP(rgb_sigma));
  }
};

/// Effects of the block-matching correlation window at depth discontinuities [Khoshelham]: a
/// pixel whose window mostly sees another surface (or no pattern) fails to match (a hole); one
/// whose window straddles two surfaces may report a depth between them (a mixed pixel).
struct KinectEdgeConfig {
  bool enabled = true;
  int window_px = 9;  ///< Side of the correlation window [px] ([Khoshelham]). @pre odd, >= 3.
  /// Disparity difference that separates two surfaces [px of disparity f*b/Z]. @pre > 0.
  double jump_disparity_px = 1.0;
  /// A pixel needs this fraction of its window on its own surface, else it is a hole. @pre [0, 1].
  double min_support = 0.6;
  /// Below this fraction (and >= min_support) the pixel may be mixed. @pre [min_support, 1].
  double mixed_support = 0.7;
  /// Chance that such a pixel reports the window's mean disparity. @pre in [0, 1].
  double mixed_probability = 0.5;

  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(window_px));
    a->Visit(RGBDLAB_NVP(jump_disparity_px));
    a->Visit(RGBDLAB_NVP(min_support));
    a->Visit(RGBDLAB_NVP(mixed_support));
    a->Visit(RGBDLAB_NVP(mixed_probability));
  }
};

/// The Kinect v1. Frames: the Kinect frame is the IR camera's optical frame (z forward, x right,
/// y down); the projector sits at +x, the RGB camera at `T_ir_rgb`.
struct KinectConfig {
  /// IR (depth) camera, 640x480 ([Burrus], paper 002). @pre valid.
  CameraIntrinsics ir_intrinsics{
      .width = 640, .height = 480, .fx = 594.21, .fy = 591.04, .cx = 339.31, .cy = 242.74};
  /// RGB camera, 640x480 ([Burrus]). @pre valid.
  CameraIntrinsics rgb_intrinsics{
      .width = 640, .height = 480, .fx = 529.22, .fy = 525.56, .cx = 328.94, .cy = 267.48};
  /// Pose of the RGB camera in the IR frame: Burrus's depth-to-RGB offset (19.99, -0.74,
  /// -10.92) mm, rotation neglected (< 1 deg). @pre finite.
  Pose T_ir_rgb = Pose(Eigen::Translation3d(0.01999, -0.00074, -0.01092));
  /// Depth re-projected into the RGB camera (nearest surface wins), as TUM RGB-D records it.
  bool register_depth = true;
  double frame_rate_hz = 30.0;  ///< Depth and RGB frame rate [Hz] (device). @pre > 0.
  double min_depth_m = 0.5;     ///< Nearer returns are dropped [m] (device). @pre > 0.
  double max_depth_m = 8.0;     ///< Farther returns are dropped [m] (device). @pre > min_depth_m.
  /// IR projector offset along +x of the IR camera [m] ([Khoshelham]). @pre > 0.
  double projector_baseline_m = 0.075;
  bool projector_shadow = true;  ///< No depth where the projector cannot see the surface.
  /// No return beyond this incidence angle [deg] ([Nguyen]: none past about 82). @pre (0, 90].
  double max_incidence_deg = 82.0;
  KinectQuantisationConfig quantisation;
  KinectNoiseConfig noise;
  KinectEdgeConfig edges;

  /// Exact geometry: no noise, quantisation, edge effects, shadow or grazing dropout; range and
  /// registration as the device.
  static KinectConfig Noiseless();

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(ir_intrinsics));
    a->Visit(RGBDLAB_NVP(rgb_intrinsics));
    a->Visit(RGBDLAB_NVP(T_ir_rgb));
    a->Visit(RGBDLAB_NVP(register_depth));
    a->Visit(RGBDLAB_NVP(frame_rate_hz));
    a->Visit(RGBDLAB_NVP(min_depth_m));
    a->Visit(RGBDLAB_NVP(max_depth_m));
    a->Visit(RGBDLAB_NVP(projector_baseline_m));
    a->Visit(RGBDLAB_NVP(projector_shadow));
    a->Visit(RGBDLAB_NVP(max_incidence_deg));
    a->Visit(RGBDLAB_NVP(quantisation));
    a->Visit(RGBDLAB_NVP(noise));
    a->Visit(RGBDLAB_NVP(edges));
  }
};

}  // namespace rgbdlab::sim
