#pragma once

/// A Microsoft Kinect v1 through libfreenect, live or replayed by fakenect (libfreenect's
/// emulator: run with LD_LIBRARY_PATH naming its libfreenect and FAKENECT_PATH a dump folder).
/// Each frame is the device's raw 11-bit disparity in the IR camera, converted to depth with the
/// Kinect's disparity law (core/kinect_disparity.hpp) in whole millimetres, the 640x480 RGB image
/// that came after it, and the accelerometer's last reading in m/s^2 (libfreenect's 819 counts
/// per g), stamped with the host clock when the depth image arrived.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "core/io/dataset.hpp"
#include "core/io/frame_source.hpp"
#include "core/kinect_disparity.hpp"

namespace rgbdlab::io {

/// Kinect v1 frames through libfreenect.
class FreenectSource final : public FrameSource {
 public:
  /// Opens the Kinect number `device_index`; `max_frames` > 0 ends the stream after that many.
  /// @throws std::runtime_error with one line when libfreenect finds no device or cannot open it.
  explicit FreenectSource(int device_index = 0, long max_frames = 0);
  ~FreenectSource() override;
  FreenectSource(const FreenectSource&) = delete;
  FreenectSource& operator=(const FreenectSource&) = delete;

  /// The next depth image with the RGB image after it, or std::nullopt when the stream ends
  /// (max_frames reached, the end of a fakenect dump, or the device lost).
  std::optional<SensorFrame> Next() override;
  std::size_t size_hint() const override { return max_frames_ > 0 ? max_frames_ : 0; }

  /// The frames' cameras: the Kinect v1's intrinsics (DatasetCalibration's defaults), depth in the
  /// IR camera (not registered to RGB), TUM's 5000 per metre.
  static DatasetCalibration Calibration();

 private:
  struct Device;
  std::unique_ptr<Device> device_;
  long max_frames_ = 0;
  long frames_ = 0;
};

/// The depth [m] of a raw 11-bit Kinect image (row-major, `width` x `height`): 0 where the raw
/// value means no measurement.
DepthImage DepthOfRawImage(const std::uint16_t* raw,
                           int width,
                           int height,
                           const KinectDisparityLaw& law = {});

}  // namespace rgbdlab::io
