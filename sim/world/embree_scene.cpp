#include "sim/world/embree_scene.hpp"

#include <stdexcept>

namespace rgbdlab::sim {

EmbreeDevice::EmbreeDevice(const std::string& config) : errors_(std::make_unique<ErrorLog>()) {
  device_.reset(rtcNewDevice(config.empty() ? nullptr : config.c_str()));
  if (!device_) {
    throw std::runtime_error("Embree: cannot create a device (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  }
  rtcSetDeviceErrorFunction(device_.get(), &EmbreeDevice::OnError, errors_.get());
}

void EmbreeDevice::OnError(void* user_ptr, RTCError code, const char* message) {
  auto* log = static_cast<ErrorLog*>(user_ptr);
  const std::lock_guard<std::mutex> lock(log->mutex);
  if (!log->message.empty()) return;  // keep the first error: later ones are consequences
  log->message = "error " + std::to_string(static_cast<int>(code)) + ": " +
                 (message != nullptr ? message : "(no message)");
}

void EmbreeDevice::ThrowIfError(const std::string& what) const {
  std::string message;
  {
    const std::lock_guard<std::mutex> lock(errors_->mutex);
    message.swap(errors_->message);
  }
  const RTCError code = rtcGetDeviceError(device_.get());
  if (message.empty() && code != RTC_ERROR_NONE) {
    message = "error " + std::to_string(static_cast<int>(code));
  }
  if (!message.empty()) throw std::runtime_error("Embree: " + what + ": " + message);
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device) : scene_(rtcNewScene(device.get())) {
  device.ThrowIfError("rtcNewScene");
  if (!scene_) throw std::runtime_error("Embree: rtcNewScene returned no scene");
}

}  // namespace rgbdlab::sim
