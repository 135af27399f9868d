// Benchmarks of the mapping stages: voxel-map insertion against a plain voxel grid of the same
// points (the baseline in the same run), the 3DLM filter chain step by step, and the 3DLM
// filters on a rendered Kinect frame of a corridor, rgbdlab's ("fast") against PCL's ("pcl")
// in the same run.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include "core/random.hpp"
#include "core/types.hpp"
#include "slam/filters/mls.hpp"
#include "slam/filters/outlier_removal.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/mapping/filter_chain.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"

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

// a 640 x 480 Kinect frame (camera frame) inside a corridor 2.2 m wide and 2.6 m high, looking
// along it at a pillar, a cabinet and the end wall 7 m away, with the Kinect's axial noise
// (1.5 mm at 1 m, growing with z^2) and a fixed seed: about 190 000 points, as the corridor runs
PointCloud CorridorFrame() {
  struct Box {
    Eigen::Vector3d lo, hi;
  };
  // camera frame: x right, y down, z forward; the camera 1 m above the floor, 0.3 m off centre
  const Box corridor{{-1.4, -1.6, -0.5}, {0.8, 1.0, 7.0}};
  const Box furniture[] = {{{0.4, -1.6, 2.5}, {0.8, 1.0, 2.9}},
                           {{-1.4, 0.2, 4.0}, {-0.9, 1.0, 5.2}}};
  const auto slabs = [](const Box& b, const Eigen::Vector3d& d, double* t0, double* t1) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const double a = b.lo[i] / d[i];
      const double c = b.hi[i] / d[i];
      lo = std::max(lo, std::min(a, c));
      hi = std::min(hi, std::max(a, c));
    }
    *t0 = lo;
    *t1 = hi;
    return lo <= hi;
  };
  SensorFrame frame;
  const CameraIntrinsics& K = frame.intrinsics;
  frame.depth = {K.width, K.height, std::vector<float>(static_cast<size_t>(K.width) * K.height)};
  Rng rng(23);
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      double t0, t1;
      slabs(corridor, d, &t0, &t1);
      double t = t1;
      for (const Box& box : furniture) {
        if (slabs(box, d, &t0, &t1) && t0 > 0.0) t = std::min(t, t0);
      }
      t += 0.0015 * t * t * rng.Gaussian();
      frame.depth.depth_m[static_cast<size_t>(v) * K.width + u] = static_cast<float>(t);
    }
  }
  return DepthToCloud(frame);
}

FilterChainConfig ChainWithBackend(std::int64_t backend) {
  FilterChainConfig config;
  config.outlier_removal.use_pcl = backend != 0;
  config.mls.backend = backend == 0 ? "fast" : "pcl";
  return config;
}

// the whole 3DLM chain on one frame, on one core as in a sweep run (rgbdlab run --threads 1);
// arg: 0 rgbdlab's SOR and MLS, 1 PCL's (the baseline)
void BM_FilterChain3dlmFrame(benchmark::State& state) {
  const PointCloud points = CorridorFrame();
  const FilterChainConfig config = ChainWithBackend(state.range(0));
  state.SetLabel(config.mls.backend);
  tbb::task_arena one_core(1);
  for (auto _ : state) {
    one_core.execute([&] { benchmark::DoNotOptimize(ApplyFilterChain(points, config).size()); });
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
}
BENCHMARK(BM_FilterChain3dlmFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// statistical outlier removal (k 50, 1 sigma) on the frame's 2 cm voxels, one core; arg as above
void BM_OutlierRemovalFrame(benchmark::State& state) {
  const PointCloud voxels = VoxelDownsample(CorridorFrame(), {}, PassThroughConfig{});
  const FilterChainConfig config = ChainWithBackend(state.range(0));
  state.SetLabel(config.outlier_removal.use_pcl ? "pcl" : "fast");
  tbb::task_arena one_core(1);
  for (auto _ : state) {
    one_core.execute([&] {
      benchmark::DoNotOptimize(RemoveStatisticalOutliers(voxels, config.outlier_removal).size());
    });
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(voxels.size()));
}
BENCHMARK(BM_OutlierRemovalFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// MLS smoothing (6 cm, order 2) after the outlier removal, one core; arg as above
void BM_MlsFrame(benchmark::State& state) {
  const PointCloud cloud =
      RemoveStatisticalOutliers(VoxelDownsample(CorridorFrame(), {}, PassThroughConfig{}));
  const FilterChainConfig config = ChainWithBackend(state.range(0));
  state.SetLabel(config.mls.backend);
  tbb::task_arena one_core(1);
  for (auto _ : state) {
    one_core.execute([&] { benchmark::DoNotOptimize(SmoothMls(cloud, config.mls).size()); });
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_MlsFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbdlab::slam

BENCHMARK_MAIN();
