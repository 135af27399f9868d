#pragma once

/// RAII owners of Embree 3 handles (the pattern of MuJoCo's `MjModelPtr`).
///
/// This is the one header of rgbdlab that includes Embree. Include it only from `.cpp` files of
/// sim/world and sim/sensors; public headers forward-declare `EmbreeScene` instead.
///
/// Errors: the device registers an error callback once (Embree `tutorials/minimal/minimal.cpp`).
/// The callback only records the message; `ThrowIfError()` turns it into an exception after the
/// failing call has returned, so nothing throws through Embree's C code.

#include <memory>
#include <mutex>
#include <string>

#include <embree3/rtcore.h>

namespace rgbdlab::sim {

/// Owns an `RTCDevice` and the messages of its error callback.
class EmbreeDevice {
 public:
  /// Creates a device with Embree's configuration string (empty: Embree's defaults).
  /// @throws std::runtime_error if Embree cannot create the device.
  explicit EmbreeDevice(const std::string& config = "");

  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_.get(); }

  /// @throws std::runtime_error naming `what` and Embree's message if an Embree call has failed
  ///         since the last check.
  void ThrowIfError(const std::string& what) const;

 private:
  struct ErrorLog {
    std::mutex mutex;
    std::string message;  ///< Empty while no error happened.
  };
  struct Deleter {
    void operator()(RTCDevice device) const { rtcReleaseDevice(device); }
  };
  static void OnError(void* user_ptr, RTCError code, const char* message);

  std::unique_ptr<ErrorLog> errors_;  // stable address for the callback
  std::unique_ptr<RTCDeviceTy, Deleter> device_;
};

/// Owns an `RTCScene` of a device.
class EmbreeScene {
 public:
  /// Creates an empty scene. @throws std::runtime_error if Embree fails.
  explicit EmbreeScene(const EmbreeDevice& device);

  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene get() const { return scene_.get(); }

 private:
  struct Deleter {
    void operator()(RTCScene scene) const { rtcReleaseScene(scene); }
  };
  std::unique_ptr<RTCSceneTy, Deleter> scene_;
};

}  // namespace rgbdlab::sim
