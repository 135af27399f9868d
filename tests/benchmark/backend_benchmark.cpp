// Pose-graph optimisation time on a 1000-node graph: 4 laps of a 16 m circle from noisy odometry,
// with 0 or 50 loop closures to the previous lap. Without closures the chain is already at its
// optimum (the baseline in the same run: building the problem and one solve); with them the
// drift of up to 4 laps is spread over the graph.

#include <numbers>

#include <benchmark/benchmark.h>

#include "core/random.hpp"
#include "core/types.hpp"
#include "slam/backend/pose_graph.hpp"

namespace rgbdlab::slam {
namespace {

constexpr int kNodes = 1000;
constexpr int kNodesPerLap = 250;
constexpr double kDeg = std::numbers::pi / 180.0;

Pose MakePose(const Eigen::Vector3d& t, const Eigen::Vector3d& angle_axis_rad) {
  Pose T = Pose::Identity();
  T.translation() = t;
  if (angle_axis_rad.norm() > 0.0) {
    T.linear() =
        Eigen::AngleAxisd(angle_axis_rad.norm(), angle_axis_rad.normalized()).toRotationMatrix();
  }
  return T;
}

// the nodes chained from odometry with 1 cm and 0.2 degrees of noise per axis and step (seed 5),
// and `closures` loop edges (2 cm, 0.5 degrees) spread over laps 2 to 4, each to the same place
// one lap earlier with its true relative pose
PoseGraph LapsGraph(int closures) {
  const Pose T_step =
      MakePose({2.0 * std::numbers::pi * 8.0 / kNodesPerLap, 0.0, 0.0},
               {0.0, 0.0, 2.0 * std::numbers::pi / kNodesPerLap});  // 20 cm, 1.44 degrees
  const double sigma_t_m = 0.01;
  const double sigma_r_rad = 0.2 * kDeg;
  Rng rng(5);
  std::vector<Pose> truth = {Pose::Identity()};
  PoseGraph graph;
  graph.AddNode(truth[0]);
  for (int i = 1; i < kNodes; ++i) {
    truth.push_back(truth.back() * T_step);
    const Eigen::Vector3d dt(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector3d dr(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Pose T_meas = T_step * MakePose(sigma_t_m * dt, sigma_r_rad * dr);
    graph.AddNode(graph.pose(i - 1) * T_meas);
    graph.AddEdge({.from = i - 1,
                   .to = i,
                   .T_from_to = T_meas,
                   .information = IsotropicInformation(sigma_t_m, sigma_r_rad)});
  }
  const int spacing = closures > 0 ? (kNodes - kNodesPerLap) / closures : 0;
  for (int k = 0; k < closures; ++k) {
    const int from = kNodesPerLap + k * spacing;
    const int to = from - kNodesPerLap;
    graph.AddEdge({.from = from,
                   .to = to,
                   .T_from_to = truth[from].inverse() * truth[to],
                   .information = IsotropicInformation(0.02, 0.5 * kDeg),
                   .kind = EdgeKind::kLoop});
  }
  return graph;
}

void BM_PoseGraph(benchmark::State& state) {
  const int closures = static_cast<int>(state.range(0));
  const PoseGraph initial = LapsGraph(closures);
  const PoseGraphConfig config;
  double solve_ms = 0.0;
  int iterations = 0;
  bool converged = true;
  for (auto _ : state) {
    // a fresh copy of the unsolved graph; not timed
    state.PauseTiming();
    PoseGraph graph = initial;
    state.ResumeTiming();
    const PoseGraphSummary summary = graph.Optimize(config);
    benchmark::DoNotOptimize(graph.pose(kNodes - 1).translation().x());
    solve_ms += summary.time_ms;
    iterations = summary.iterations;
    converged = converged && summary.converged;
  }
  if (!converged) state.SkipWithError("the pose graph did not converge");
  const double mean_ms = solve_ms / static_cast<double>(state.iterations());
  state.counters["optimize_ms"] = mean_ms;
  state.counters["solver_iterations"] = iterations;
  if (closures > 0) state.counters["ms_per_closure"] = mean_ms / closures;
  state.SetItemsProcessed(state.iterations() * kNodes);  // nodes/s
}
BENCHMARK(BM_PoseGraph)->ArgName("closures")->Arg(0)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbdlab::slam

BENCHMARK_MAIN();
