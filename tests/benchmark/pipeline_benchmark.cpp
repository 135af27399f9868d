// Benchmarks of the mapping stages: voxel-map insertion against a plain voxel grid of the same
// points (the baseline in the same run), and the 3DLM filter chain step by step.

#include <cstdint>

#include <benchmark/benchmark.h>

#include "core/random.hpp"
#include "core/types.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/mapping/filter_chain.hpp"
#include "slam/mapping/voxel_map.hpp"

namespace rgbdlab::slam {
namespace {

// n points on a 4 m x 3 m wall 2.5 m in front of the camera, 1 cm noise, fixed seed
PointCloud WallCloud(std::int64_t n) {
  Rng rng(17);
  PointCloud points;
  points.reserve(static_cast<size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    points.emplace_back(
        rng.Uniform(-2.0, 2.0), rng.Uniform(-1.5, 1.5), 2.5 + 0.01 * rng.Gaussian());
  }
  return points;
}

void BM_VoxelMapInsert(benchmark::State& state) {
  const PointCloud points = WallCloud(state.range(0));
  const std::vector<Rgb8> colors(points.size(), Rgb8(100, 120, 140));
  for (auto _ : state) {
    VoxelMap map;
    map.Insert(points, colors, Pose::Identity());
    benchmark::DoNotOptimize(map.size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_VoxelMapInsert)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(300'000)
    ->Unit(benchmark::kMillisecond);

void BM_VoxelGridBaseline(benchmark::State& state) {
  const PointCloud points = WallCloud(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(VoxelDownsample(points).size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_VoxelGridBaseline)
    ->Arg(10'000)
    ->Arg(100'000)
    ->Arg(300'000)
    ->Unit(benchmark::kMillisecond);

// arg 1: which steps run (0 pass-through + voxel, 1 ... + outlier removal, 2 ... + MLS)
void BM_FilterChain3dlm(benchmark::State& state) {
  const PointCloud points = WallCloud(state.range(0));
  FilterChainConfig config;
  config.outlier_removal_enabled = state.range(1) >= 1;
  config.mls_enabled = state.range(1) >= 2;
  for (auto _ : state) benchmark::DoNotOptimize(ApplyFilterChain(points, config).size());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_FilterChain3dlm)
    ->Args({300'000, 0})
    ->Args({300'000, 1})
    ->Args({300'000, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbdlab::slam

BENCHMARK_MAIN();
