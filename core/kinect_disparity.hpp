#pragma once

/// The Kinect v1's raw disparity: each depth pixel is an 11-bit value on a grid of 1/8 px of
/// disparity, whose inverse depth is linear in it (N. Burrus, Kinect calibration):
/// 1/Z = offset_inv_m - raw * step_inv_m, 2047 meaning no measurement. The emulator snaps depth to
/// this grid (sim::KinectQuantisationConfig), and the libfreenect source converts the device's raw
/// values back with the same law.

#include <cmath>

namespace rgbdlab {

/// The law's constants, the device's figures.
struct KinectDisparityLaw {
  double step_inv_m = 2.894e-3;        ///< 1/Z per raw unit [1/m] (1/8 px over f * b).
  double offset_inv_m = 3.3309495161;  ///< 1/Z at raw 0 [1/m] ([Burrus]).
  int raw_invalid = 2047;              ///< "No measurement" (2^11 - 1); valid raws are below it.
};

/// The raw disparity of an inverse depth [1/m], rounded half away from zero; may lie outside
/// [0, raw_invalid).
inline long RawDisparityOf(const KinectDisparityLaw& law, double inv_depth_per_m) {
  const double raw = (law.offset_inv_m - inv_depth_per_m) * (1.0 / law.step_inv_m);
  if (!(std::abs(raw) < 1e15)) return raw > 0.0 ? law.raw_invalid : -1;
  return static_cast<long>(raw < 0.0 ? raw - 0.5 : raw + 0.5);
}

/// The depth [m] the device reports for a raw disparity (whole millimetres, half up, when
/// `round_to_mm`, as libfreenect and OpenNI report it), or 0 when its inverse depth is not
/// positive. The caller checks raw < raw_invalid.
inline double DepthOfRawDisparity(const KinectDisparityLaw& law, long raw, bool round_to_mm) {
  const double inv = law.offset_inv_m - static_cast<double>(raw) * law.step_inv_m;
  if (!(inv > 0.0)) return 0.0;
  const double z_m = 1.0 / inv;
  return round_to_mm ? static_cast<double>(static_cast<long>(z_m * 1000.0 + 0.5)) * 1e-3 : z_m;
}

}  // namespace rgbdlab
