#include "core/io/freenect_source.hpp"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <libfreenect.h>

namespace rgbdlab::io {

namespace {

constexpr int kWidth = 640;  // the 11-bit depth and RGB modes of FREENECT_RESOLUTION_MEDIUM
constexpr int kHeight = 480;

// libfreenect's own messages go nowhere: a missing device is our one-line error
void QuietLog(freenect_context*, freenect_loglevel, const char*) {}

TimestampNs HostNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

// the libfreenect context, device and the latest images its callbacks delivered
struct FreenectSource::Device {
  freenect_context* context = nullptr;
  freenect_device* device = nullptr;
  std::vector<std::uint16_t> raw = std::vector<std::uint16_t>(kWidth * kHeight);
  std::vector<std::uint8_t> rgb = std::vector<std::uint8_t>(kWidth * kHeight * 3);
  bool new_depth = false;
  bool new_video = false;
  TimestampNs depth_stamp_ns = 0;

  static Device* Of(freenect_device* dev) { return static_cast<Device*>(freenect_get_user(dev)); }
  static void OnDepth(freenect_device* dev, void* data, uint32_t) {
    Device* self = Of(dev);
    std::memcpy(self->raw.data(), data, self->raw.size() * sizeof(std::uint16_t));
    self->new_depth = true;
    self->new_video = false;  // the RGB image paired with it comes after it
    self->depth_stamp_ns = HostNowNs();
  }
  static void OnVideo(freenect_device* dev, void* data, uint32_t) {
    Device* self = Of(dev);
    std::memcpy(self->rgb.data(), data, self->rgb.size());
    self->new_video = true;
  }
  ~Device() {
    if (device != nullptr) {
      freenect_stop_depth(device);
      freenect_stop_video(device);
      freenect_close_device(device);
    }
    if (context != nullptr) freenect_shutdown(context);
  }
};

DepthImage DepthOfRawImage(const std::uint16_t* raw,
                           int width,
                           int height,
                           const KinectDisparityLaw& law) {
  DepthImage depth{width, height, std::vector<float>(static_cast<size_t>(width) * height, 0.0f)};
  for (size_t i = 0; i < depth.depth_m.size(); ++i) {
    const long r = raw[i];
    if (r < law.raw_invalid)
      depth.depth_m[i] = static_cast<float>(DepthOfRawDisparity(law, r, true));
  }
  return depth;
}

DatasetCalibration FreenectSource::Calibration() {
  DatasetCalibration c;
  c.depth_registered = false;
  return c;
}

FreenectSource::FreenectSource(int device_index, long max_frames)
    : device_(std::make_unique<Device>()), max_frames_(max_frames) {
  if (freenect_init(&device_->context, nullptr) < 0) {
    throw std::runtime_error("--device freenect: libfreenect could not start (no USB access?)");
  }
  freenect_set_log_callback(device_->context, QuietLog);
  freenect_set_log_level(device_->context, FREENECT_LOG_FATAL);
  freenect_select_subdevices(
      device_->context,
      static_cast<freenect_device_flags>(FREENECT_DEVICE_MOTOR | FREENECT_DEVICE_CAMERA));
  const int count = freenect_num_devices(device_->context);
  if (count <= device_index) {
    throw std::runtime_error("--device freenect: no Kinect v1 found (libfreenect sees " +
                             std::to_string(count < 0 ? 0 : count) +
                             " devices); plug one in, or replay a dump with fakenect");
  }
  if (freenect_open_device(device_->context, &device_->device, device_index) < 0) {
    device_->device = nullptr;
    throw std::runtime_error("--device freenect: cannot open Kinect " +
                             std::to_string(device_index) + " (in use, or no USB permission)");
  }
  freenect_set_user(device_->device, device_.get());
  freenect_set_depth_mode(
      device_->device, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT));
  freenect_set_video_mode(device_->device,
                          freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB));
  freenect_set_depth_callback(device_->device, Device::OnDepth);
  freenect_set_video_callback(device_->device, Device::OnVideo);
  if (freenect_start_depth(device_->device) < 0 || freenect_start_video(device_->device) < 0) {
    throw std::runtime_error("--device freenect: the Kinect's depth and RGB streams did not start");
  }
}

FreenectSource::~FreenectSource() = default;

std::optional<SensorFrame> FreenectSource::Next() {
  if (max_frames_ > 0 && frames_ >= max_frames_) return std::nullopt;
  Device& d = *device_;
  d.new_depth = d.new_video = false;
  while (!(d.new_depth && d.new_video)) {
    if (freenect_process_events(d.context) < 0) return std::nullopt;
  }
  SensorFrame frame;
  frame.index = static_cast<std::uint64_t>(frames_++);
  frame.stamp_ns = d.depth_stamp_ns;
  const DatasetCalibration calibration = Calibration();
  frame.intrinsics = calibration.depth_intrinsics();
  frame.depth = DepthOfRawImage(d.raw.data(), kWidth, kHeight);
  frame.rgb = {kWidth, kHeight, d.rgb};
  freenect_update_tilt_state(d.device);
  freenect_raw_tilt_state* state = freenect_get_tilt_state(d.device);
  if (state != nullptr) {
    double x = 0.0, y = 0.0, z = 0.0;
    freenect_get_mks_accel(state, &x, &y, &z);
    frame.accel_camera_mps2 = Eigen::Vector3d(x, y, z);
  }
  return frame;
}

}  // namespace rgbdlab::io
