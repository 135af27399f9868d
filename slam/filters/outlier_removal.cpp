#include "slam/filters/outlier_removal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/geometry/cell_grid.hpp"
#include "core/vector_clones.hpp"
#include "slam/filters/finite_points.hpp"

namespace rgbdlab::slam {

namespace {

// a grid whose cells hold about `target` points each on a surface cloud, so that the k nearest
// neighbours of most points lie in the 3 x 3 x 3 block around their cell
geometry::CellGrid MakeGrid(const PointCloud& cloud, double target) {
  Eigen::Vector3d lo = cloud[0];
  Eigen::Vector3d hi = cloud[0];
  for (const Eigen::Vector3d& p : cloud) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // first guess: the points spread over the two largest faces of the bounding box
  Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-6);
  std::sort(extent.data(), extent.data() + 3);
  const double n = static_cast<double>(cloud.size());
  double cell_m = std::sqrt(extent[1] * extent[2] * target / n);
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) cell_m = 1.0;
  // then a few corrections from the occupancy, as on a surface (points per cell ~ cell^2)
  for (int attempt = 0;; ++attempt) {
    geometry::CellGrid grid(cloud, cell_m);
    const double occupancy = n / static_cast<double>(grid.num_cells());
    if (attempt == 3 || (occupancy > target / 1.5 && occupancy < target * 1.5)) return grid;
    if (occupancy >= n) return grid;  // everything in one cell: finer cells will not help
    cell_m *= std::clamp(std::sqrt(target / occupancy), 0.25, 4.0);
  }
}

// the m smallest of `values` (m <= size): the sum of their square roots and the largest of them.
// A histogram over [0, max] finds the bin of the m-th smallest; the values of the bins below are
// all in, and only that bin's few values are sorted. (nth_element's unpredictable branches cost
// more than the distances did.) The values below the bin and those in it are gathered branch-free
// first, so that the sum, in the values' order, runs over them alone.
struct Smallest {
  double sum_sqrt = 0.0;
  double largest = 0.0;
};
struct SmallestScratch {
  std::vector<int> bins;
  std::vector<double> below, in_bin;
};
RGBDLAB_VECTOR_CLONES Smallest SmallestOf(const std::vector<double>& values,
                                          size_t m,
                                          SmallestScratch* scratch) {
  Smallest out;
  if (m == 0) return out;
  const size_t n = values.size();
  // the maximum in four lanes (the values are not NaN: the same maximum in any order)
  double lanes[4] = {0.0, 0.0, 0.0, 0.0};
  size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    for (int l = 0; l < 4; ++l) lanes[l] = std::max(lanes[l], values[j + l]);
  }
  for (; j < n; ++j) lanes[0] = std::max(lanes[0], values[j]);
  const double hi = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
  constexpr int kBins = 64;
  const double scale = hi > 0.0 ? kBins / hi : 0.0;
  std::vector<int>& bins = scratch->bins;
  bins.resize(n);
  for (size_t i = 0; i < n; ++i) bins[i] = std::min(kBins - 1, static_cast<int>(values[i] * scale));
  size_t count[kBins] = {};
  for (size_t i = 0; i < n; ++i) ++count[bins[i]];
  size_t below = 0;
  int bin = 0;
  while (below + count[bin] < m) below += count[bin++];
  std::vector<double>& lower = scratch->below;
  std::vector<double>& in_bin = scratch->in_bin;
  lower.resize(n);
  in_bin.resize(n);
  size_t num_lower = 0, num_in = 0;
  for (size_t i = 0; i < n; ++i) {
    lower[num_lower] = values[i];
    num_lower += bins[i] < bin ? 1 : 0;
    in_bin[num_in] = values[i];
    num_in += bins[i] == bin ? 1 : 0;
  }
  for (size_t i = 0; i < num_lower; ++i) out.sum_sqrt += std::sqrt(lower[i]);
  std::sort(in_bin.begin(), in_bin.begin() + static_cast<std::ptrdiff_t>(num_in));
  const size_t take = m - below;
  for (size_t i = 0; i < take; ++i) out.sum_sqrt += std::sqrt(in_bin[i]);
  out.largest = in_bin[take - 1];
  return out;
}

// mean distance of every point to its k nearest neighbours, the point itself excluded; fewer
// neighbours when the cloud has fewer points. Exact: the block of cells around a point grows
// until the k-th distance lies inside it. The k-th distance of the previous point plus the step
// between the two bounds this point's k-th distance (triangle inequality), which prunes the
// candidates. Each point's sum runs in an order fixed by the grid alone.
std::vector<double> MeanNeighbourDistances(const PointCloud& cloud, int k) {
  const geometry::CellGrid grid = MakeGrid(cloud, std::max(2.0, (k + 1) / 3.0));
  const auto wanted = static_cast<size_t>(k) + 1;
  std::vector<double> mean_dist(cloud.size());
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, grid.num_cells()),
      [&](const auto& range) RGBDLAB_VECTOR_CLONES {
        std::vector<geometry::CellGrid::Range> ranges;
        geometry::BlockPoints near_block;
        geometry::BlockPoints far_block;
        std::vector<double> d2;
        SmallestScratch scratch;
        bool have_previous = false;
        Eigen::Vector3d previous_q = Eigen::Vector3d::Zero();
        double previous_kth = 0.0;  // distance of the previous point's farthest selected neighbour
        for (size_t cell = range.begin(); cell != range.end(); ++cell) {
          const auto c = grid.CellCoord(cell);
          grid.BlockRanges(c, 1, &ranges);
          near_block.Fill(grid, ranges);
          // the bound comes from the previous point of the same cell only, so that every cell's
          // results (and the order of their sums) do not depend on how TBB splits the cells
          have_previous = false;
          const auto [begin, end] = grid.CellRange(cell);
          for (int i = begin; i < end; ++i) {
            const Eigen::Vector3d& q = grid.point(i);
            double bound_d2 = std::numeric_limits<double>::infinity();
            if (have_previous) {
              const double bound = previous_kth + (q - previous_q).norm();
              bound_d2 = bound * bound * (1.0 + 1e-9) + 1e-18;
            }
            Smallest nearest;  // of the k + 1 nearest, the point itself (0) among them
            for (std::int64_t radius = 1;; ++radius) {
              d2.clear();
              if (radius == 1) {
                near_block.Within(q, bound_d2, &d2);
              } else {
                grid.BlockRanges(c, radius, &ranges);
                far_block.Fill(grid, ranges);
                far_block.Within(q, bound_d2, &d2);
              }
              const bool covers = grid.BlockCoversGrid(c, radius);
              if (d2.size() >= wanted) {
                nearest = SmallestOf(d2, wanted, &scratch);
                const double clearance = grid.BlockClearance(q, c, radius);
                if (covers || (clearance > 0.0 && nearest.largest <= clearance * clearance)) break;
              } else if (covers) {
                nearest = SmallestOf(d2, d2.size(), &scratch);
                break;
              }
            }
            const size_t m = std::min(wanted, d2.size());
            mean_dist[static_cast<size_t>(grid.index(i))] =
                m > 1 ? nearest.sum_sqrt / static_cast<double>(m - 1) : 0.0;
            have_previous = true;
            previous_q = q;
            previous_kth = std::sqrt(nearest.largest);
          }
        }
      });
  return mean_dist;
}

// pcl::StatisticalOutlierRemoval on float copies of the points; the kept points are returned
PointCloud RemoveStatisticalOutliersPcl(const PointCloud& cloud,
                                        const StatisticalOutlierConfig& config) {
  auto input = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  input->reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) {
    const Eigen::Vector3f f = p.cast<float>();
    input->push_back(pcl::PointXYZ(f.x(), f.y(), f.z()));
  }
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(input);
  sor.setMeanK(config.mean_k);
  sor.setStddevMulThresh(config.stddev_mul);
  pcl::Indices kept;
  sor.filter(kept);
  PointCloud out;
  out.reserve(kept.size());
  for (const auto i : kept) out.push_back(cloud[static_cast<size_t>(i)]);
  return out;
}

}  // namespace

std::optional<std::string> StatisticalOutlierConfig::Validate() const {
  if (mean_k < 1) return "StatisticalOutlierConfig::mean_k must be >= 1";
  if (!std::isfinite(stddev_mul)) return "StatisticalOutlierConfig::stddev_mul must be finite";
  return std::nullopt;
}

PointCloud RemoveStatisticalOutliers(const PointCloud& cloud,
                                     const StatisticalOutlierConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  PointCloud finite_copy;
  const PointCloud& finite = FinitePoints(cloud, &finite_copy);
  if (finite.size() < 2) return finite;
  if (config.use_pcl) return RemoveStatisticalOutliersPcl(finite, config);

  // mean distance of each point to its k nearest neighbours, the point itself excluded
  const std::vector<double> mean_dist = MeanNeighbourDistances(finite, config.mean_k);

  // global statistics, summed in index order for determinism
  double sum = 0.0;
  double sq_sum = 0.0;
  for (const double d : mean_dist) {
    sum += d;
    sq_sum += d * d;
  }
  const double n = static_cast<double>(mean_dist.size());
  const double mean = sum / n;
  const double variance = (sq_sum - sum * sum / n) / (n - 1.0);
  const double threshold = mean + config.stddev_mul * std::sqrt(std::max(variance, 0.0));

  PointCloud out;
  out.reserve(finite.size());
  for (size_t i = 0; i < finite.size(); ++i) {
    if (mean_dist[i] <= threshold) out.push_back(finite[i]);
  }
  return out;
}

}  // namespace rgbdlab::slam
