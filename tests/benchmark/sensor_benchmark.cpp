// Kinect emulator speed on the corridor scene at 640x480; items/s = frames/s.
//
// BM_EmbreeBareRays is the limit: one primary ray per pixel in 8x2 packets (16 rays), rows in
// parallel, no other work. BM_KinectFrame is the whole default frame (projector shadow, noise,
// edges, RGB rays, registration, truth). Both report items/s = frames/s; the MeasureProcessCPUTime
// variants divide by process CPU time instead of wall time. Both time the steady state: one
// untimed frame first starts the threads and allocates the images, whose first-touch page faults
// cost this VM about 60 ms, as much as 7 frames (a short run's mean was 10-20 % slow with them).
// Use --benchmark_min_time=1.5 or more: the VM's speed drifts. Goal: >= 60 frames/s on 2 cores and
// >= 0.3 x BM_EmbreeBareRays.
//
// Run from the repository root (scenes/corridor.yaml); without it a C++ corridor stands in.

#include <filesystem>
#include <limits>
#include <memory>

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/geometry/embree_scene.hpp"
#include "scenes/scene.hpp"
#include "sim/sensors/kinect.hpp"
#include "sim/world/world_model.hpp"
#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::sim {
namespace {

constexpr char kCorridorPath[] = "scenes/corridor.yaml";

const WorldModel& Corridor() {
  static const auto* world =
      new WorldModel(std::filesystem::exists(kCorridorPath) ? scenes::LoadScene(kCorridorPath)
                                                            : testing::Corridor());
  return *world;
}

// position A of paper 001's path, heading +x, 1 m above the floor
Pose Camera() {
  Pose T_world_ir = testing::CorridorCamera();
  T_world_ir.translation() = Eigen::Vector3d(6.5, -0.2, 1.0);
  return T_world_ir;
}

int Threads(const benchmark::State& state) {
  return static_cast<int>(state.range(0));
}

void BM_EmbreeBareRays(benchmark::State& state) {
  const WorldModel& world = Corridor();
  const WorldSnapshot snapshot = world.SceneAt(0);
  const RTCScene scene = snapshot.embree_scene().get();
  const CameraIntrinsics K = KinectConfig{}.ir_intrinsics;
  const Pose T_world_ir = Camera();
  const Eigen::Vector3f o = T_world_ir.translation().cast<float>();
  const Eigen::Matrix3f R = T_world_ir.linear().cast<float>();
  std::vector<float> depth(static_cast<size_t>(K.width) * K.height);
  tbb::task_arena arena(Threads(state) == 0 ? tbb::task_arena::automatic : Threads(state));
  const auto cast = [&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, K.height / 2, 4), [&](const auto& r) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (int tv = r.begin(); tv < r.end(); ++tv) {
          for (int u0 = 0; u0 < K.width; u0 += 8) {
            RTCRayHit16 rh;
            alignas(64) int valid[16];
            for (int k = 0; k < 16; ++k) {
              const int u = u0 + k % 8, v = 2 * tv + k / 8;
              const Eigen::Vector3f d = R * Eigen::Vector3f(static_cast<float>((u - K.cx) / K.fx),
                                                            static_cast<float>((v - K.cy) / K.fy),
                                                            1.0f);
              valid[k] = -1;
              rh.ray.org_x[k] = o.x();
              rh.ray.org_y[k] = o.y();
              rh.ray.org_z[k] = o.z();
              rh.ray.dir_x[k] = d.x();
              rh.ray.dir_y[k] = d.y();
              rh.ray.dir_z[k] = d.z();
              rh.ray.tnear[k] = 0.0f;
              rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
              rh.ray.time[k] = 0.0f;
              rh.ray.mask[k] = static_cast<unsigned>(-1);
              rh.ray.id[k] = static_cast<unsigned>(k);
              rh.ray.flags[k] = 0;
              rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
              rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect16(valid, scene, &context, &rh);
            for (int k = 0; k < 16; ++k) {
              depth[static_cast<size_t>(2 * tv + k / 8) * K.width + u0 + k % 8] = rh.ray.tfar[k];
            }
          }
        }
      });
    });
  };
  cast();  // once before the timing, as BM_KinectFrame's first frame: the arena starts its threads
  for (auto _ : state) {
    cast();
    benchmark::DoNotOptimize(depth.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
// frames/s in wall time, and frames per process-CPU second (steady on a loaded machine)
BENCHMARK(BM_EmbreeBareRays)->ArgName("threads")->Arg(0)->Arg(1)->UseRealTime();
BENCHMARK(BM_EmbreeBareRays)->ArgName("threads")->Arg(0)->Arg(1)->MeasureProcessCPUTime();

void BM_KinectFrame(benchmark::State& state) {
  const WorldModel& world = Corridor();
  const KinectSensor kinect(KinectConfig{}, world, Threads(state));
  const Pose T_world_ir = Camera();
  std::uint64_t frame = 0;
  KinectCapture capture;  // reused: its images keep their capacity, as a simulator's would
  // one frame before the timing: the sensor's threads start and its workspace and images are
  // allocated (their pages faulted in) once, at a simulation's first frame; both benchmarks time
  // the frames after it
  kinect.Capture(T_world_ir, 0, 1, frame++, &capture);
  for (auto _ : state) {
    kinect.Capture(T_world_ir, 0, 1, frame++, &capture);
    benchmark::DoNotOptimize(capture.depth.depth_m.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KinectFrame)->ArgName("threads")->Arg(0)->Arg(1)->UseRealTime();
BENCHMARK(BM_KinectFrame)->ArgName("threads")->Arg(0)->Arg(1)->MeasureProcessCPUTime();

}  // namespace
}  // namespace rgbdlab::sim

BENCHMARK_MAIN();
