#include "core/geometry/embree_scene.hpp"

#include <limits>
#include <stdexcept>
#include <utility>

namespace rgbdlab::geometry {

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

unsigned EmbreeScene::AttachTriangles(const EmbreeDevice& device,
                                      const std::vector<Eigen::Vector3f>& vertices,
                                      const std::vector<Eigen::Vector3i>& triangles) {
  RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertex_buffer = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices.size()));
  auto* index_buffer = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry,
                                                                      RTC_BUFFER_TYPE_INDEX,
                                                                      0,
                                                                      RTC_FORMAT_UINT3,
                                                                      3 * sizeof(unsigned),
                                                                      triangles.size()));
  device.ThrowIfError("rtcSetNewGeometryBuffer");
  for (size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) vertex_buffer[3 * i + k] = vertices[i][k];
  }
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) index_buffer[3 * t + k] = static_cast<unsigned>(triangles[t][k]);
  }
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_.get(), geometry);
  rtcReleaseGeometry(geometry);
  device.ThrowIfError("attaching a triangle mesh");
  return id;
}

EmbreeRayHit EmbreeScene::Intersect(const Eigen::Vector3f& origin,
                                    const Eigen::Vector3f& direction,
                                    float t_near,
                                    float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit{};
  rayhit.ray.org_x = origin.x();
  rayhit.ray.org_y = origin.y();
  rayhit.ray.org_z = origin.z();
  rayhit.ray.dir_x = direction.x();
  rayhit.ray.dir_y = direction.y();
  rayhit.ray.dir_z = direction.z();
  rayhit.ray.tnear = t_near;
  rayhit.ray.tfar = t_far;
  rayhit.ray.mask = static_cast<unsigned>(-1);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_.get(), &context, &rayhit);
  EmbreeRayHit hit;
  hit.distance_m = rayhit.ray.tfar;
  hit.geometry_id = rayhit.hit.geomID;
  hit.instance_id = rayhit.hit.instID[0];
  hit.primitive_id = rayhit.hit.primID;
  hit.geometric_normal = {rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z};
  return hit;
}

Eigen::Vector3f ClosestPointOnTriangle(const Eigen::Vector3f& p,
                                       const Eigen::Vector3f& a,
                                       const Eigen::Vector3f& b,
                                       const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a;
  const Eigen::Vector3f ac = c - a;
  const Eigen::Vector3f ap = p - a;
  const float d1 = ab.dot(ap);
  const float d2 = ac.dot(ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp);
  const float d4 = ac.dot(bp);
  if (d3 >= 0.0f && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp);
  const float d6 = ac.dot(cp);
  if (d6 >= 0.0f && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

struct ClosestQuery {
  const std::vector<Eigen::Vector3f>* vertices = nullptr;
  const std::vector<Eigen::Vector3i>* triangles = nullptr;
  ClosestTriangle closest;
};

// Embree's per-primitive callback: shrinks the query radius to the closest triangle so far
bool ClosestTriangleCallback(RTCPointQueryFunctionArguments* args) {
  auto* query = static_cast<ClosestQuery*>(args->userPtr);
  const std::vector<Eigen::Vector3f>& vertices = *query->vertices;
  const Eigen::Vector3i& tri = (*query->triangles)[args->primID];
  const Eigen::Vector3f p(args->query->x, args->query->y, args->query->z);
  const Eigen::Vector3f q =
      ClosestPointOnTriangle(p, vertices[tri[0]], vertices[tri[1]], vertices[tri[2]]);
  const float d = (q - p).norm();
  if (d >= args->query->radius) return false;
  args->query->radius = d;
  query->closest.distance_m = d;
  query->closest.triangle = static_cast<int>(args->primID);
  return true;
}

}  // namespace

TriangleMeshScene::TriangleMeshScene(std::vector<Eigen::Vector3f> vertices,
                                     std::vector<Eigen::Vector3i> triangles)
    : scene_(device_), vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  scene_.AttachTriangles(device_, vertices_, triangles_);
  rtcCommitScene(scene_.get());
  device_.ThrowIfError("rtcCommitScene (triangle mesh)");
}

ClosestTriangle TriangleMeshScene::Closest(const Eigen::Vector3f& p, float radius_m) const {
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  RTCPointQuery query;
  query.x = p.x();
  query.y = p.y();
  query.z = p.z();
  query.time = 0.0f;
  query.radius = radius_m;
  ClosestQuery closest;
  closest.vertices = &vertices_;
  closest.triangles = &triangles_;
  closest.closest.distance_m = std::numeric_limits<float>::infinity();
  rtcPointQuery(scene_.get(), &query, &context, ClosestTriangleCallback, &closest);
  return closest.closest;
}

}  // namespace rgbdlab::geometry
