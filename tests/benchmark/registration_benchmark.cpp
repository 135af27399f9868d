// Registration throughput on frames of the Kinect emulator (scenes/scenarios/corridor_walk.yaml:
// the corridor of paper 001 walked at 0.8 m/s; the frames of its last second, where the walker
// turns left into the side room: a straight stretch of corridor leaves ICP nothing to hold on to
// along its axis). Run from the repository root.
//
// BM_IcpPcl (PCL's IterativeClosestPoint, the reference) against BM_IcpFast (rgbdlab's) on one
// pair of frames three apart (3 degrees, 37 mm), both voxelised at 2 cm, from the identity; each
// registration builds its own target search structure. items/s = registrations/s; counters give
// the error against the true relative pose. Goal: BM_IcpFast >= 5x BM_IcpPcl, with an error no
// larger than the reference's + 0.5 mm and 0.05 deg. truth_depth:0 is the device's depth: its
// disparity steps (3-5 cm at 3-4 m, fixed in the camera) hold every ICP near the identity, so the
// errors there measure the sensor; truth_depth:1, the same cameras' noise-free depth, measures
// the ICPs.
//
// BM_IcpNearest/kdtree|table: the searches of ICP's later iterations on that pair: each source
// point, at the true relative pose, looks for its nearest target point within its distance to
// that point plus 3 mm (the last iteration's match bounds it so), within ICP's 15 cm gate.
// kdtree (geometry::KdTree, the baseline) against table (geometry::CellTable, which AlignIcpFast
// uses for them); the same distances (checked before timing). items/s = searches/s.
//
// BM_FrameToFrame/icp_raw|icp_random|icp_bionic: one whole frame of the RGB-D front end
// (slam/configs/rgbd_icp_*.yaml: features, clouds, alignment to the keyframe, keyframes into the
// map) over the walk's consecutive frames; slam_bionic adds the back end (rgbd_slam_bionic.yaml:
// loop candidates and their verification at each keyframe; the walk closes no loop).
// items/s = frames/s. Goal: under 33 ms per frame (30 frames/s) on 2 cores.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/config_io.hpp"
#include "core/geometry/cell_table.hpp"
#include "core/geometry/kd_tree.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "slam/pipeline/pipeline.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/icp.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

constexpr char kScenario[] = "scenes/scenarios/corridor_walk.yaml";
constexpr int kFirstFrame = 300;  // 10 s into the walk: turning left into the side room
constexpr int kWalkFrames = 30;   // one second of the walk
constexpr int kPairGap = 3;       // frames between source and target of the ICP pair

// frames kFirstFrame.. of the walk (empty when not run from the repository root)
const std::vector<Frame>& Walk() {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> out;
    if (!std::filesystem::exists(kScenario)) return out;
    sim::Simulator simulator(
        sim::LoadScenario(kScenario, {"frames=" + std::to_string(kFirstFrame + kWalkFrames)}));
    for (int i = 0; auto frame = simulator.Next(); ++i) {
      if (i >= kFirstFrame) out.push_back(std::move(*frame));
    }
    return out;
  }();
  return frames;
}

struct Pair {
  PointCloud source;
  PointCloud target;
  Pose T_target_source;
};

// frames 0 and kPairGap of the turn, each in its own camera frame, voxelised at 2 cm; from the
// device's depth (arg 0) or from the frames' truth depth (arg 1: the same cameras, noise-free)
const Pair& CorridorPair(bool truth_depth) {
  static const auto make = [](bool truth) {
    const std::vector<Frame>& walk = Walk();
    if (walk.size() <= kPairGap) return Pair{};
    const auto cloud = [truth](const Frame& frame) {
      SensorFrame sensors = frame.sensors;
      if (truth) sensors.depth = frame.truth.depth;
      return VoxelDownsample(DepthToCloud(sensors));
    };
    const Frame& target = walk[0];
    const Frame& source = walk[kPairGap];
    return Pair{cloud(source),
                cloud(target),
                target.truth.T_world_camera.inverse() * source.truth.T_world_camera};
  };
  static const Pair device = make(false);
  static const Pair noise_free = make(true);
  return truth_depth ? noise_free : device;
}

bool SkipWithoutScenario(benchmark::State& state) {
  if (!Walk().empty()) return false;
  state.SkipWithError("run from the repository root: scenes/scenarios/corridor_walk.yaml");
  return true;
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
  if (SkipWithoutScenario(state)) return;
  const Pair& pair = CorridorPair(state.range(0) == 1);
  IcpResult r;
  for (auto _ : state) {
    r = AlignIcpPcl(pair.source, pair.target, Pose::Identity());
    benchmark::DoNotOptimize(r);
  }
  ReportErrors(state, pair, r);
}
BENCHMARK(BM_IcpPcl)
    ->ArgName("truth_depth")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_IcpFast(benchmark::State& state, const std::string& metric) {
  if (SkipWithoutScenario(state)) return;
  const Pair& pair = CorridorPair(state.range(0) == 1);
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
    ->ArgName("truth_depth")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_IcpFast, point_to_point, std::string("point_to_point"))
    ->ArgName("truth_depth")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

template <typename Search>
void BM_IcpNearest(benchmark::State& state) {
  if (SkipWithoutScenario(state)) return;
  const Pair& pair = CorridorPair(false);
  const geometry::KdTree tree(pair.target, 16);
  constexpr double kGate = 0.15;
  std::vector<Eigen::Vector3d> queries;
  std::vector<double> bounds_d2;
  for (const Eigen::Vector3d& p : pair.source) {
    const Eigen::Vector3d q = pair.T_target_source * p;
    double d2 = 0.0;
    if (tree.Nearest(q, kGate * kGate, &d2) < 0) continue;
    queries.push_back(q);
    bounds_d2.push_back(std::min(kGate * kGate, std::pow(std::sqrt(d2) + 0.003, 2)));
  }
  const Search search(pair.target, IcpTarget::kTableCellM);
  std::vector<double> tree_d2(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) tree.Nearest(queries[i], bounds_d2[i], &tree_d2[i]);
  for (size_t i = 0; i < queries.size(); ++i) {
    double d2 = -1.0;
    search.Nearest(queries[i], bounds_d2[i], &d2);
    if (d2 != tree_d2[i]) {
      state.SkipWithError("a search found another distance than the k-d tree");
      return;
    }
  }
  std::int64_t found = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < queries.size(); ++i) {
      double d2 = 0.0;
      found += search.Nearest(queries[i], bounds_d2[i], &d2) >= 0 ? 1 : 0;
      benchmark::DoNotOptimize(d2);
    }
  }
  benchmark::DoNotOptimize(found);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(queries.size()));
}
// geometry::KdTree with AlignIcpFast's leaves of 16 points (its second argument)
struct Tree16 : geometry::KdTree {
  Tree16(const PointCloud& points, double) : geometry::KdTree(points, 16) {}
};
BENCHMARK_TEMPLATE(BM_IcpNearest, Tree16)->Name("BM_IcpNearest/kdtree")->UseRealTime();
BENCHMARK_TEMPLATE(BM_IcpNearest, geometry::CellTable)->Name("BM_IcpNearest/table")->UseRealTime();

// one frame of the pipeline per iteration, the walk's frames in order; the pipeline restarts
// (untimed) at the end of the walk
void BM_FrameToFrame(benchmark::State& state, const std::string& name) {
  if (SkipWithoutScenario(state)) return;
  const std::vector<Frame>& walk = Walk();
  const auto config = LoadYaml<PipelineConfig>("slam/configs/rgbd_" + name + ".yaml");
  auto pipeline = std::make_unique<Pipeline>(config);
  pipeline->Process(walk[0].sensors);
  size_t next = 1;
  int accepted = 0;
  int processed = 0;
  for (auto _ : state) {
    if (next == walk.size()) {
      state.PauseTiming();
      pipeline = std::make_unique<Pipeline>(config);
      pipeline->Process(walk[0].sensors);
      next = 1;
      state.ResumeTiming();
    }
    const FrameStats stats = pipeline->Process(walk[next++].sensors);
    accepted += stats.decision == FrameDecision::kAccepted ? 1 : 0;
    ++processed;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["accepted_pct"] = 100.0 * accepted / std::max(1, processed);
}
BENCHMARK_CAPTURE(BM_FrameToFrame, icp_raw, std::string("icp_raw"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FrameToFrame, icp_random, std::string("icp_random"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FrameToFrame, icp_bionic, std::string("icp_bionic"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_FrameToFrame, slam_bionic, std::string("slam_bionic"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace rgbdlab::slam

BENCHMARK_MAIN();
