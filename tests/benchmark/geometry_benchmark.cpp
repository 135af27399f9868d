// Nearest-neighbour search of core/geometry against nanoflann (Debian libnanoflann-dev 1.4.3), the
// baseline in the same run, on the same clouds: the synthetic corridor of tests/slam (floor,
// walls, a pillar, a door recess, a box; 1 mm noise), voxelised at 2 cm as ICP's clouds are
// (arg 0: about 20k points), or raw at 300k points, a whole Kinect frame's worth (arg 1). The
// queries are a second draw of the same surfaces moved by 2 cm and 1 degree, as ICP's source
// points lie near its target. Both trees have leaves of 16 points (IcpTarget's).
//
// BM_Build/kdtree|nanoflann: building the tree. items/s = points/s.
// BM_Knn10/...: the 10 nearest neighbours of every target point (EstimateNormals, k =
// FastIcpConfig::normal_neighbors). items/s = queries/s.
// BM_Radius5cm/...: every point within 5 cm of each query (sorted by distance).
// BM_Nearest15cm/kdtree|nanoflann|table: ICP's gated nearest search (the first iteration's: the
// 15 cm gate of FastIcpConfig). table is geometry::CellTable with IcpTarget's 4 cm cells.
// BM_NearestTight/kdtree|nanoflann|table: the searches of ICP's later iterations: each query
// bounded by its distance to the nearest point plus 3 mm (the last match bounds it so; see
// BM_IcpNearest in registration_benchmark.cpp), within the gate.
// BM_IcpTreeMix/kdtree|nanoflann: the tree's share of one point-to-plane AlignIcpFast: the build,
// the normals' 10-NN of every target point, one gated 15 cm search per source point.
//
// Before timing, every search is checked against geometry::KdTree: the same squared distances;
// the counter index_differs counts the queries where nanoflann returns another point at the same
// distance (ties, which the depth's grid makes): where it is not 0, switching would change bytes.

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include "core/geometry/cell_table.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/geometry/next_above.hpp"
#include "core/lie.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::geometry {
namespace {

constexpr int kLeafSize = 16;    // IcpTarget's leaves
constexpr double kCellM = 0.04;  // IcpTarget::kTableCellM
constexpr double kGateM = 0.15;  // FastIcpConfig::max_correspondence_m
constexpr int kNormalNeighbors = 10;

struct Clouds {
  PointCloud target;
  PointCloud source;  // in the target's frame
};

double Area(const std::vector<slam::testing::Patch>& patches) {
  double area = 0.0;
  for (const auto& p : patches) area += p.u.cross(p.v).norm();
  return area;
}

// arg 0: voxelised at 2 cm (about 20k points); arg 1: 300k points, raw
const Clouds& CloudsOf(int size_arg) {
  static const auto make = [](bool raw) {
    const auto patches = slam::testing::CorridorPatches();
    const double density = raw ? 300000.0 / Area(patches) : 1.0e4;
    const double leaf_m = raw ? 0.0 : 0.02;
    Clouds c;
    c.target = slam::testing::SamplePatches(patches, density, 0.001, leaf_m, 1);
    Pose T = Pose::Identity();
    T.linear() = RotationFromRollPitchYaw(Eigen::Vector3d(0.0, 0.0, std::numbers::pi / 180.0));
    T.translation() = Eigen::Vector3d(0.02, 0.0, 0.0);
    c.source = slam::testing::Transformed(
        slam::testing::SamplePatches(patches, density, 0.001, leaf_m, 2), T);
    return c;
  };
  static const Clouds voxelised = make(false);
  static const Clouds raw = make(true);
  return size_arg == 0 ? voxelised : raw;
}

// nanoflann's view of a PointCloud
struct CloudAdaptor {
  const PointCloud* points;
  size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return (*points)[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using NanoTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                        CloudAdaptor,
                                        3,
                                        std::uint32_t>;

// a nanoflann result set for the nearest point with squared distance <= bound (KdTree::Nearest)
class GatedNearest {
 public:
  explicit GatedNearest(double bound_d2) : worst_(NextAbove(bound_d2)) {}
  size_t size() const { return index_ < 0 ? 0 : 1; }
  bool full() const { return true; }
  bool addPoint(double d2, std::uint32_t index) {
    if (d2 < worst_) {
      worst_ = d2;
      index_ = static_cast<int>(index);
    }
    return true;
  }
  double worstDist() const { return worst_; }
  int index() const { return index_; }

 private:
  double worst_;
  int index_ = -1;
};

// the two trees behind one interface: gated nearest, k-NN, radius
struct Nano {
  CloudAdaptor adaptor;
  NanoTree tree;
  explicit Nano(const PointCloud& points)
      : adaptor{&points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
  int Nearest(const Eigen::Vector3d& q, double bound_d2, double* d2) const {
    GatedNearest result(bound_d2);
    tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
    if (result.index() >= 0) *d2 = result.worstDist();
    return result.index();
  }
  void Knn(const Eigen::Vector3d& q,
           int k,
           std::vector<int>* indices,
           std::vector<double>* d2) const {
    std::vector<std::uint32_t> found(static_cast<size_t>(k));
    d2->resize(static_cast<size_t>(k));
    const size_t n = tree.knnSearch(q.data(), static_cast<size_t>(k), found.data(), d2->data());
    indices->assign(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(n));
    d2->resize(n);
  }
  void Radius(const Eigen::Vector3d& q,
              double radius_m,
              std::vector<std::pair<std::uint32_t, double>>* found) const {
    found->clear();
    tree.radiusSearch(q.data(), radius_m * radius_m, *found, nanoflann::SearchParams());
  }
};

// ICP's later-iteration bounds: the distance to the nearest point plus 3 mm, within the gate;
// queries with no point within the gate are left out (ICP drops them after the first iteration)
void TightQueries(const Clouds& c,
                  const KdTree& tree,
                  std::vector<Eigen::Vector3d>* queries,
                  std::vector<double>* bounds_d2) {
  for (const Eigen::Vector3d& q : c.source) {
    double d2 = 0.0;
    if (tree.Nearest(q, kGateM * kGateM, &d2) < 0) continue;
    queries->push_back(q);
    bounds_d2->push_back(std::min(kGateM * kGateM, std::pow(std::sqrt(d2) + 0.003, 2)));
  }
}

enum class Which { kKdTree, kNanoflann, kTable };

void Counters(benchmark::State& state, const Clouds& c, size_t queries, std::int64_t differs) {
  state.counters["points"] = static_cast<double>(c.target.size());
  state.counters["queries"] = static_cast<double>(queries);
  state.counters["index_differs"] = static_cast<double>(differs);
}

void BM_Build(benchmark::State& state, Which which) {
  const Clouds& c = CloudsOf(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    if (which == Which::kKdTree) {
      const KdTree tree(c.target, kLeafSize);
      benchmark::DoNotOptimize(tree.size());
    } else {
      const Nano nano(c.target);
      benchmark::DoNotOptimize(nano.tree.size(nano.tree));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.target.size()));
  Counters(state, c, 0, 0);
}

void BM_Knn10(benchmark::State& state, Which which) {
  const Clouds& c = CloudsOf(static_cast<int>(state.range(0)));
  const KdTree tree(c.target, kLeafSize);
  const Nano nano(c.target);
  std::vector<int> indices, nano_indices;
  std::vector<double> d2, nano_d2;
  std::int64_t differs = 0;
  for (const Eigen::Vector3d& q : c.target) {
    tree.Knn(q, kNormalNeighbors, &indices, &d2);
    nano.Knn(q, kNormalNeighbors, &nano_indices, &nano_d2);
    if (d2 != nano_d2) {
      state.SkipWithError("nanoflann's 10-NN distances differ from the k-d tree's");
      return;
    }
    differs += indices != nano_indices ? 1 : 0;
  }
  for (auto _ : state) {
    for (const Eigen::Vector3d& q : c.target) {
      if (which == Which::kKdTree) {
        tree.Knn(q, kNormalNeighbors, &indices, &d2);
      } else {
        nano.Knn(q, kNormalNeighbors, &indices, &d2);
      }
      benchmark::DoNotOptimize(d2.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.target.size()));
  Counters(state, c, c.target.size(), differs);
}

void BM_Radius5cm(benchmark::State& state, Which which) {
  const Clouds& c = CloudsOf(static_cast<int>(state.range(0)));
  constexpr double kRadiusM = 0.05;
  const KdTree tree(c.target, kLeafSize);
  const Nano nano(c.target);
  std::vector<int> indices;
  std::vector<double> d2;
  std::vector<std::pair<std::uint32_t, double>> found;
  std::int64_t differs = 0;
  for (const Eigen::Vector3d& q : c.source) {
    tree.Radius(q, kRadiusM, &indices, &d2);
    nano.Radius(q, kRadiusM, &found);
    // nanoflann keeps d2 < r^2, the k-d tree d2 <= r^2: the same unless a point lies on the sphere
    bool same = found.size() == d2.size();
    bool same_order = same;
    for (size_t i = 0; same && i < found.size(); ++i) {
      same = found[i].second == d2[i];
      same_order = same_order && static_cast<int>(found[i].first) == indices[i];
    }
    if (!same) {
      state.SkipWithError("nanoflann's radius search differs from the k-d tree's");
      return;
    }
    differs += same_order ? 0 : 1;
  }
  for (auto _ : state) {
    for (const Eigen::Vector3d& q : c.source) {
      if (which == Which::kKdTree) {
        tree.Radius(q, kRadiusM, &indices, &d2);
        benchmark::DoNotOptimize(d2.data());
      } else {
        nano.Radius(q, kRadiusM, &found);
        benchmark::DoNotOptimize(found.data());
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(c.source.size()));
  Counters(state, c, c.source.size(), differs);
}

// gated nearest searches of `queries` with `bounds_d2`, by `which`
void TimeNearest(benchmark::State& state,
                 Which which,
                 const Clouds& c,
                 const std::vector<Eigen::Vector3d>& queries,
                 const std::vector<double>& bounds_d2) {
  const KdTree tree(c.target, kLeafSize);
  const Nano nano(c.target);
  const CellTable table(c.target, kCellM);
  std::int64_t differs = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    double tree_d2 = -1.0, other_d2 = -1.0;
    const int t = tree.Nearest(queries[i], bounds_d2[i], &tree_d2);
    const int o = which == Which::kTable ? table.Nearest(queries[i], bounds_d2[i], &other_d2)
                                         : nano.Nearest(queries[i], bounds_d2[i], &other_d2);
    if ((t < 0) != (o < 0) || (t >= 0 && tree_d2 != other_d2)) {
      state.SkipWithError("a search found another distance than the k-d tree");
      return;
    }
    differs += t != o ? 1 : 0;
  }
  std::int64_t found = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < queries.size(); ++i) {
      double d2 = 0.0;
      int j = -1;
      switch (which) {
        case Which::kKdTree:
          j = tree.Nearest(queries[i], bounds_d2[i], &d2);
          break;
        case Which::kNanoflann:
          j = nano.Nearest(queries[i], bounds_d2[i], &d2);
          break;
        case Which::kTable:
          j = table.Nearest(queries[i], bounds_d2[i], &d2);
          break;
      }
      found += j >= 0 ? 1 : 0;
      benchmark::DoNotOptimize(d2);
    }
  }
  benchmark::DoNotOptimize(found);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(queries.size()));
  Counters(state, c, queries.size(), differs);
}

void BM_Nearest15cm(benchmark::State& state, Which which) {
  const Clouds& c = CloudsOf(static_cast<int>(state.range(0)));
  const std::vector<double> bounds_d2(c.source.size(), kGateM * kGateM);
  TimeNearest(state, which, c, c.source, bounds_d2);
}

void BM_NearestTight(benchmark::State& state, Which which) {
  const Clouds& c = CloudsOf(static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector3d> queries;
  std::vector<double> bounds_d2;
  TightQueries(c, KdTree(c.target, kLeafSize), &queries, &bounds_d2);
  TimeNearest(state, which, c, queries, bounds_d2);
}

void BM_IcpTreeMix(benchmark::State& state, Which which) {
  const Clouds& c = CloudsOf(static_cast<int>(state.range(0)));
  std::vector<int> indices;
  std::vector<double> d2;
  for (auto _ : state) {
    std::int64_t found = 0;
    const auto run = [&](const auto& tree) {
      for (const Eigen::Vector3d& p : c.target) tree.Knn(p, kNormalNeighbors, &indices, &d2);
      for (const Eigen::Vector3d& q : c.source) {
        double nearest_d2 = 0.0;
        found += tree.Nearest(q, kGateM * kGateM, &nearest_d2) >= 0 ? 1 : 0;
      }
    };
    if (which == Which::kKdTree) {
      run(KdTree(c.target, kLeafSize));
    } else {
      run(Nano(c.target));
    }
    benchmark::DoNotOptimize(found);
  }
  state.SetItemsProcessed(state.iterations());
  Counters(state, c, c.target.size() + c.source.size(), 0);
}

// each benchmark for kdtree (the project's, first) and nanoflann, and table where it has one; at
// both cloud sizes
const bool kRegistered = [] {
  using Benchmark = void (*)(benchmark::State&, Which);
  const struct {
    const char* name;
    Benchmark run;
    bool with_table;
  } kBenchmarks[] = {{"BM_Build", BM_Build, false},
                     {"BM_Knn10", BM_Knn10, false},
                     {"BM_Radius5cm", BM_Radius5cm, false},
                     {"BM_Nearest15cm", BM_Nearest15cm, true},
                     {"BM_NearestTight", BM_NearestTight, true},
                     {"BM_IcpTreeMix", BM_IcpTreeMix, false}};
  const std::pair<const char*, Which> kSearches[] = {
      {"kdtree", Which::kKdTree}, {"nanoflann", Which::kNanoflann}, {"table", Which::kTable}};
  for (const auto& bm : kBenchmarks) {
    for (const auto& [search, which] : kSearches) {
      if (which == Which::kTable && !bm.with_table) continue;
      benchmark::RegisterBenchmark((std::string(bm.name) + "/" + search).c_str(), bm.run, which)
          ->ArgName("raw300k")
          ->Arg(0)
          ->Arg(1)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  return true;
}();

}  // namespace
}  // namespace rgbdlab::geometry

BENCHMARK_MAIN();
