// ICP throughput: PCL's IterativeClosestPoint (the reference) against rgbdlab's AlignIcpFast on
// the same pair of clouds. Each registration includes building its own target search structure.
// items/s = registrations per second; counters give the error against the true relative pose.
#include <benchmark/benchmark.h>

#include "slam/registration/fast_icp.hpp"
#include "slam/registration/icp.hpp"
#include "tests/slam/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

struct Pair {
  PointCloud source;
  PointCloud target;
  Pose T_target_source;
};

// a corridor-like scene at 2 cm voxels (about 30 000 points), sampled twice; the source is seen
// from a pose 5 cm and 2 degrees away (a typical frame-to-frame motion)
const Pair& CorridorPair() {
  static const Pair pair = [] {
    const Pose T_target_source = testing::MakeOffset(
        Eigen::Vector3d(0.04, -0.02, 0.02), Eigen::Vector3d(0.2, 0.1, 1.0), 2.0, {1.5, 0, 0.9});
    return Pair{testing::Transformed(testing::CorridorCloud(2), T_target_source.inverse()),
                testing::CorridorCloud(1),
                T_target_source};
  }();
  return pair;
}

void ReportErrors(benchmark::State& state, const Pair& pair, const IcpResult& r) {
  state.SetItemsProcessed(state.iterations());
  state.counters["err_mm"] =
      testing::TranslationError(r.T_target_source, pair.T_target_source) * 1e3;
  state.counters["err_deg"] = testing::RotationErrorDeg(r.T_target_source, pair.T_target_source);
  state.counters["icp_iters"] = r.iterations;
  state.counters["points"] = static_cast<double>(pair.source.size());
}

void BM_IcpPcl(benchmark::State& state) {
  const Pair& pair = CorridorPair();
  IcpResult r;
  for (auto _ : state) {
    r = AlignIcpPcl(pair.source, pair.target, Pose::Identity());
    benchmark::DoNotOptimize(r);
  }
  ReportErrors(state, pair, r);
}
BENCHMARK(BM_IcpPcl)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_IcpFast(benchmark::State& state, const std::string& metric) {
  const Pair& pair = CorridorPair();
  const FastIcpConfig config{.metric = metric};
  IcpResult r;
  for (auto _ : state) {
    const IcpTarget target(pair.target, config);
    r = AlignIcpFast(pair.source, target, Pose::Identity(), config);
    benchmark::DoNotOptimize(r);
  }
  ReportErrors(state, pair, r);
}
BENCHMARK_CAPTURE(BM_IcpFast, point_to_plane, std::string("point_to_plane"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_IcpFast, point_to_point, std::string("point_to_point"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace rgbdlab::slam

BENCHMARK_MAIN();
