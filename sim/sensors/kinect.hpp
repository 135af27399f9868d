#pragma once

/// The Microsoft Kinect v1 emulator: depth by ray casting from the IR camera with the projector's
/// shadow, the device's disparity quantisation and noise, an RGB camera with textures and diffuse
/// light, depth-to-RGB registration, and per-pixel truth.
///
/// A capture, in order (KinectSensor::Capture), one file per stage:
///  1. IR rays (kinect_ir_rays; Embree 16-ray packets over 8x2 pixel tiles, kinect_ray_packets):
///     depth, incidence angle, object id; the projector's (+x, `projector_baseline_m`) shadow found
///     in image space, one scan per row (kinect_projector_shadow; the pair is rectified: only
///     surfaces the IR camera sees cast shadows).
///  2. Depth formation in the IR camera: range and grazing-angle dropout (step 1), correlation-
///     window edge effects (kinect_edge_effects), lateral noise (the pixel reports a neighbour's
///     disparity), axial noise in 1/Z, quantisation to 11-bit raw disparity and whole millimetres
///     (kinect_depth_formation, with the formulas of kinect_noise).
///  3. RGB rays (kinect_rgb_camera): texture or colour times diffuse light, plus sensor noise; with
///     registration, the noise-free depth and object ids of the RGB camera.
///  4. Registration (kinect_registration): measured IR depth re-projected into the RGB camera,
///     nearest surface wins.
///
/// Determinism: every random number comes from a per-row generator seeded by DeriveSeed of (seed,
/// stream, frame_index) and the image row, so the bytes do not depend on the thread count.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/types.hpp"
#include "sim/sensors/kinect_config.hpp"

namespace rgbdlab::sim {

class WorldModel;

/// One Kinect frame. All images are (height x width) of the camera named by `intrinsics`.
struct KinectCapture {
  DepthImage depth;        ///< Measured depth [m], 0 = none; RGB camera if registered, else IR.
  RgbImage rgb;            ///< The RGB camera's image (rgb_intrinsics size).
  DepthImage truth_depth;  ///< Noise-free depth [m] along each pixel's ray, 0 = nothing hit.
  LabelImage labels;       ///< `SceneObject::id` seen by each pixel, 0 = nothing.
  CameraIntrinsics intrinsics;  ///< Of the camera that `depth`, `truth_depth`, `labels` are in.
  Pose T_ir_camera = Pose::Identity();  ///< That camera in the IR frame (T_ir_rgb or identity).
};

/// The Kinect v1 emulator over a world. Immutable after construction; Capture() is const and
/// may be called from several threads.
class KinectSensor {
 public:
  /// `threads`: worker threads per capture, 0 = all cores. The output does not depend on it.
  /// @throws std::invalid_argument if `config` is invalid or `threads` < 0.
  KinectSensor(const KinectConfig& config, const WorldModel& world, int threads = 0);
  ~KinectSensor();

  KinectSensor(const KinectSensor&) = delete;
  KinectSensor& operator=(const KinectSensor&) = delete;

  /// Captures the frame seen from `T_world_ir` (pose of the IR camera's optical frame) at
  /// `t_ns`, when dynamic objects are where `scenes::ObjectPoseAt` puts them. `seed` and
  /// `frame_index` select the random draws.
  /// @throws std::runtime_error if Embree fails.
  KinectCapture Capture(const Pose& T_world_ir,
                        TimestampNs t_ns,
                        std::uint64_t seed,
                        std::uint64_t frame_index) const;
  /// As above, into `*out`, reusing the capacity of its images (no allocation once warm).
  void Capture(const Pose& T_world_ir,
               TimestampNs t_ns,
               std::uint64_t seed,
               std::uint64_t frame_index,
               KinectCapture* out) const;

  const KinectConfig& config() const { return config_; }
  /// True when depth is registered to the RGB camera.
  bool registered() const { return config_.register_depth; }
  /// Intrinsics of the camera that depth is expressed in (RGB if registered, else IR).
  const CameraIntrinsics& depth_intrinsics() const {
    return registered() ? config_.rgb_intrinsics : config_.ir_intrinsics;
  }
  const CameraIntrinsics& ir_intrinsics() const { return config_.ir_intrinsics; }
  const CameraIntrinsics& rgb_intrinsics() const { return config_.rgb_intrinsics; }
  /// Pose of the RGB camera in the IR frame.
  const Pose& T_ir_rgb() const { return config_.T_ir_rgb; }
  /// Pose of the camera that depth is expressed in, in the IR frame.
  Pose T_ir_camera() const { return registered() ? config_.T_ir_rgb : Pose::Identity(); }

 private:
  struct Workers;  // the thread arena

  KinectConfig config_;
  const WorldModel& world_;
  std::unique_ptr<Workers> workers_;
  std::vector<float> depth_of_raw_;  ///< Reported depth [m] of each raw disparity, 0 = none.
};

}  // namespace rgbdlab::sim
