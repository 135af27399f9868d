// Robot physics speed: simulated seconds per wall second on the 3DLM corridor, without the camera.
// Goal: the P3-DX at 240 Hz runs at least 200x real time on one core. The omni robot
// (kinematic base, one collision query per tick) is the baseline in the same run.

#include <memory>

#include <benchmark/benchmark.h>

#include "sim/robot/robot_rig.hpp"
#include "tests/sim/robot/corridor_mesh.hpp"

namespace rgbdlab::sim {
namespace {

constexpr TimestampNs kChunkNs = 1'000'000'000;  // one simulated second per iteration

RobotConfig CorridorRobot(const char* type) {
  RobotConfig c;
  c.type = type;
  c.max_linear_mps = 0.2;
  c.max_angular_dps = 40.0;
  c.path = testing::Corridor3dlmPath();
  return c;
}

void RunRobot(benchmark::State& state, const char* type) {
  const testing::CorridorMesh mesh = testing::MakeCorridor();
  const RobotConfig config = CorridorRobot(type);
  auto rig = std::make_unique<RobotRig>(config, mesh.vertices, mesh.triangles, 1);
  rig->StepTo(kChunkNs);  // warm up: the robot settles on its wheels
  double simulated_s = 0.0;
  for (auto _ : state) {
    if (rig->finished()) {
      // a finished run is rebuilt, never reset (determinism); not timed
      state.PauseTiming();
      rig = std::make_unique<RobotRig>(config, mesh.vertices, mesh.triangles, 1);
      state.ResumeTiming();
    }
    const TimestampNs t0 = rig->now_ns();
    rig->StepTo(t0 + kChunkNs);
    simulated_s += NsToSeconds(rig->now_ns() - t0);
    benchmark::DoNotOptimize(rig->T_world_body());
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["ticks_per_s"] =
      benchmark::Counter(simulated_s * config.physics_hz, benchmark::Counter::kIsRate);
}

void BM_RobotStep(benchmark::State& state) {
  RunRobot(state, "p3dx");
}
void BM_RobotStepOmni(benchmark::State& state) {
  RunRobot(state, "omni");
}

BENCHMARK(BM_RobotStep)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RobotStepOmni)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rgbdlab::sim

BENCHMARK_MAIN();
