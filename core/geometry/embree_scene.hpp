#pragma once

/// RAII owners of Embree 3 handles (the pattern of MuJoCo's `MjModelPtr`), and the ray and
/// closest-point queries that sim and evaluation run on them.
///
/// This is the one header of rgbdlab that includes Embree. Include it only from `.cpp` files
/// (and the internal headers of sim/sensors); public headers forward-declare `EmbreeScene`.
///
/// Errors: the device registers an error callback once (Embree `tutorials/minimal/minimal.cpp`).
/// The callback only records the message; `ThrowIfError()` turns it into an exception after the
/// failing call has returned, so nothing throws through Embree's C code.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <embree3/rtcore.h>

namespace rgbdlab::geometry {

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

/// The first hit of one ray (EmbreeScene::Intersect()).
struct EmbreeRayHit {
  float distance_m = 0.0f;  ///< Ray parameter of the hit; |direction| = 1: [m].
  unsigned geometry_id = RTC_INVALID_GEOMETRY_ID;  ///< RTC_INVALID_GEOMETRY_ID: no hit.
  unsigned instance_id = RTC_INVALID_GEOMETRY_ID;  ///< Top-level instance, or invalid.
  unsigned primitive_id = RTC_INVALID_GEOMETRY_ID;
  Eigen::Vector3f geometric_normal = Eigen::Vector3f::Zero();  ///< Unnormalised, object frame.

  bool hit() const { return geometry_id != RTC_INVALID_GEOMETRY_ID; }
};

/// Owns an `RTCScene` of a device.
class EmbreeScene {
 public:
  /// Creates an empty scene. @throws std::runtime_error if Embree fails.
  explicit EmbreeScene(const EmbreeDevice& device);

  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene get() const { return scene_.get(); }

  /// Attaches a triangle geometry with these vertices (scene frame [m]) and vertex indices;
  /// returns its geometry id. The scene must be committed (rtcCommitScene) before queries.
  /// @throws std::runtime_error if Embree fails.
  unsigned AttachTriangles(const EmbreeDevice& device,
                           const std::vector<Eigen::Vector3f>& vertices,
                           const std::vector<Eigen::Vector3i>& triangles);

  /// The first hit of the ray origin + t direction, t in [t_near, t_far], of a committed scene.
  EmbreeRayHit Intersect(const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& direction,
                         float t_near,
                         float t_far) const;

 private:
  struct Deleter {
    void operator()(RTCScene scene) const { rtcReleaseScene(scene); }
  };
  std::unique_ptr<RTCSceneTy, Deleter> scene_;
};

/// The closest triangle of a TriangleMeshScene to a point.
struct ClosestTriangle {
  float distance_m = 0.0f;  ///< Euclidean distance to the triangle [m]; +inf when none found.
  int triangle = -1;        ///< Index into the mesh's triangles; -1 when none was found.
};

/// One static triangle mesh in its own device and committed scene, for ray casts and
/// closest-point queries (Embree's rtcPointQuery with the exact point-triangle distance).
/// Immutable after construction: queries may run from many threads.
class TriangleMeshScene {
 public:
  /// Builds the scene. @pre every vertex index is in [0, vertices.size()).
  /// @throws std::runtime_error if Embree fails.
  TriangleMeshScene(std::vector<Eigen::Vector3f> vertices, std::vector<Eigen::Vector3i> triangles);

  /// The first hit of the ray origin + t direction, t in [0, t_far].
  EmbreeRayHit Intersect(const Eigen::Vector3f& origin,
                         const Eigen::Vector3f& direction,
                         float t_far) const {
    return scene_.Intersect(origin, direction, 0.0f, t_far);
  }

  /// The triangle closest to p among those within radius_m of it (inclusive of none: -1).
  /// Ties keep the first triangle Embree visits.
  ClosestTriangle Closest(const Eigen::Vector3f& p, float radius_m) const;

  /// @throws std::runtime_error if an Embree query has failed since the last check.
  void ThrowIfError(const std::string& what) const { device_.ThrowIfError(what); }

 private:
  EmbreeDevice device_;
  EmbreeScene scene_;
  std::vector<Eigen::Vector3f> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
};

/// The closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3f ClosestPointOnTriangle(const Eigen::Vector3f& p,
                                       const Eigen::Vector3f& a,
                                       const Eigen::Vector3f& b,
                                       const Eigen::Vector3f& c);

}  // namespace rgbdlab::geometry
