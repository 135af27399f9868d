#include "sim/sensors/kinect_ray_packets.hpp"

namespace rgbdlab::sim::kinect {

RayCamera MakeRayCamera(const Pose& T_world_camera, const CameraIntrinsics& K) {
  return {T_world_camera.translation().cast<float>(),
          T_world_camera.linear().cast<float>(),
          K,
          static_cast<float>(K.cx),
          static_cast<float>(K.cy),
          static_cast<float>(1.0 / K.fx),
          static_cast<float>(1.0 / K.fy)};
}

void InitPacket(const RayCamera& camera, RTCRayHit16* rh) {
  for (int k = 0; k < kPacket; ++k) {
    rh->ray.org_x[k] = camera.origin.x();
    rh->ray.org_y[k] = camera.origin.y();
    rh->ray.org_z[k] = camera.origin.z();
    rh->ray.tnear[k] = 0.0f;
    rh->ray.time[k] = 0.0f;
    rh->ray.mask[k] = static_cast<unsigned>(-1);
    rh->ray.id[k] = static_cast<unsigned>(k);
    rh->ray.flags[k] = 0;
  }
}

RTCIntersectContext CoherentContext() {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return context;
}

}  // namespace rgbdlab::sim::kinect
