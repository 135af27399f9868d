// Benchmarks of the evaluation metrics: TUM ATE/RPE on the fr2/desk reference pair (read once,
// outside the loop) and map scoring of 1 M points against a 30 m corridor.

#include <filesystem>
#include <random>

#include <benchmark/benchmark.h>

#include "core/io/trajectory_io.hpp"
#include "evaluation/metrics/ate.hpp"
#include "evaluation/metrics/map_score.hpp"
#include "evaluation/metrics/rpe.hpp"
#include "tests/testing/eval_ref.hpp"
#include "tests/testing/tiny_scenes.hpp"

namespace rgbdlab::eval {
namespace {

struct Fr2Desk {
  Trajectory gt;
  Trajectory est;
};

// the fr2/desk pair of tests/data/eval_ref (tests/testing/eval_ref.hpp), read once
const Fr2Desk& LoadFr2Desk() {
  static const Fr2Desk data = [] {
    Fr2Desk d;
    const std::filesystem::path dir(testing::EvalRefDir());
    d.gt = io::ReadTumTrajectory((dir / "tum" / "fr2_desk_groundtruth.txt").string());
    d.est = io::ReadTumTrajectory((dir / "tum" / "fr2_desk_ORB.txt").string());
    return d;
  }();
  return data;
}

void BM_AteFr2Desk(benchmark::State& state) {
  const Fr2Desk& data = LoadFr2Desk();
  const AteConfig config{.alignment = state.range(0) == 1 ? "sim3" : "se3"};
  for (auto _ : state) {
    const AteResult ate = ComputeAte(data.gt, data.est, config);
    benchmark::DoNotOptimize(ate.error_m.rmse);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(data.est.size()));
  state.SetLabel(state.range(0) == 1 ? "sim3" : "se3");
}
BENCHMARK(BM_AteFr2Desk)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RpeFr2Desk(benchmark::State& state) {
  const Fr2Desk& data = LoadFr2Desk();
  const RpeConfig config{.delta_unit = state.range(0) == 1 ? "f" : "s"};
  for (auto _ : state) {
    const RpeResult rpe = ComputeRpe(data.gt, data.est, config);
    benchmark::DoNotOptimize(rpe.trans_m.rmse);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(data.est.size()));
}
BENCHMARK(BM_RpeFr2Desk)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// a closed box corridor of 30 m x 2.2 m x 2.8 m (12 triangles)
SurfaceMesh Corridor() {
  const scenes::TriangleMesh box = ::rgbdlab::testing::Box({0, 0, 0}, {30.0f, 2.2f, 2.8f});
  SurfaceMesh mesh;
  mesh.vertices = box.vertices;
  mesh.triangles = box.triangles;
  return mesh;
}

struct CorridorData {
  SurfaceMesh mesh;
  PointCloud samples;  // the whole surface at 1 cm, all observed
};

const CorridorData& LoadCorridor() {
  static const CorridorData data = [] {
    CorridorData d;
    d.mesh = Corridor();
    d.samples = SampleSurface(d.mesh).points_world;
    return d;
  }();
  return data;
}

// n map points: surface samples, evenly strided, with 1 cm of seeded Gaussian noise
PointCloud NoisyMap(const PointCloud& samples, size_t n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  PointCloud map;
  map.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = samples[(i * samples.size()) / n];
    map.emplace_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return map;
}

void BM_MapScore(benchmark::State& state) {
  const CorridorData& corridor = LoadCorridor();
  const PointCloud map = NoisyMap(corridor.samples, static_cast<size_t>(state.range(0)));
  MapScore score;
  for (auto _ : state) {
    score = ScoreMap(corridor.mesh, corridor.samples, map);
    benchmark::DoNotOptimize(score.precision);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["precision"] = score.precision;
  state.counters["recall"] = score.recall;
  state.counters["samples"] = static_cast<double>(corridor.samples.size());
}
BENCHMARK(BM_MapScore)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SampleSurfaceCorridor(benchmark::State& state) {
  const SurfaceMesh mesh = Corridor();
  size_t n = 0;
  for (auto _ : state) {
    const SurfaceSamples samples = SampleSurface(mesh);
    n = samples.points_world.size();
    benchmark::DoNotOptimize(n);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(n));
}
BENCHMARK(BM_SampleSurfaceCorridor)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbdlab::eval

BENCHMARK_MAIN();
