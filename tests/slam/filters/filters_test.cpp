#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <tbb/task_arena.h>

#include "core/geometry/kd_tree.hpp"
#include "core/random.hpp"
#include "slam/filters/bionic_filter.hpp"
#include "slam/filters/mls.hpp"
#include "slam/filters/outlier_removal.hpp"
#include "slam/filters/pass_through.hpp"
#include "slam/filters/random_sampling.hpp"
#include "slam/filters/voxel_grid.hpp"
#include "tests/testing/config_testing.hpp"
#include "tests/testing/synthetic_clouds.hpp"

namespace rgbdlab::slam {
namespace {

using testing::RejectsNaming;
using testing::YamlRoundTrips;

// points with float-representable coordinates, so that PCL (float) and we (double) see the same
PointCloud FloatCloud(const PointCloud& cloud) {
  PointCloud out;
  for (const auto& p : cloud) out.push_back(p.cast<float>().cast<double>());
  return out;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const PointCloud& cloud) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : cloud)
    out->push_back(pcl::PointXYZ(p.cast<float>().x(), p.cast<float>().y(), p.cast<float>().z()));
  return out;
}

PointCloud UniformBox(int n, double lo, double hi, std::uint64_t seed) {
  Rng rng(seed);
  PointCloud cloud;
  for (int i = 0; i < n; ++i) {
    cloud.emplace_back(rng.Uniform(lo, hi), rng.Uniform(lo, hi), rng.Uniform(lo, hi));
  }
  return FloatCloud(cloud);
}

// a dense raw corridor sample (about 100 000 points, not voxelized)
PointCloud RealisticScanForVoxels() {
  return testing::InKinectView(
      testing::SamplePatches(testing::CorridorPatches(), 1.0e4, 0.003, 0.0, 23),
      Eigen::Vector3d(0.4, 0.0, 0.9));
}

// ---- pass-through

TEST(PassThroughConfig, DefaultsAreValid) {
  const PassThroughConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.axis, "z");
  EXPECT_EQ(c.min_m, 0.0);
  EXPECT_EQ(c.max_m, 6.0);
}

TEST(PassThroughConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(PassThroughConfig{.axis = "w"}, "PassThroughConfig::axis"));
  EXPECT_TRUE(RejectsNaming(PassThroughConfig{.min_m = NAN}, "PassThroughConfig::min_m"));
  EXPECT_TRUE(RejectsNaming(PassThroughConfig{.min_m = 2, .max_m = 1}, "PassThroughConfig::max_m"));
  EXPECT_THROW(PassThrough({}, PassThroughConfig{.axis = "q"}), std::invalid_argument);
}

TEST(PassThroughConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(PassThroughConfig{.axis = "y", .min_m = -1.5, .max_m = 2.25}));
}

TEST(PassThrough, KeepsInclusiveRangeOnZInOrder) {
  const PointCloud in = {{0, 0, -0.1}, {1, 0, 0}, {0, 2, 3}, {0, 0, 6}, {0, 0, 6.01}, {0, 0, NAN}};
  const PointCloud out = PassThrough(in);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], in[1]);
  EXPECT_EQ(out[1], in[2]);
  EXPECT_EQ(out[2], in[3]);
  EXPECT_EQ(PassThrough(in, {.axis = "y", .min_m = 1, .max_m = 5}).size(), 1u);
}

// ---- voxel grid

TEST(VoxelGridConfig, DefaultsAreValid) {
  EXPECT_FALSE(VoxelGridConfig{}.Validate());
  EXPECT_EQ(VoxelGridConfig{}.leaf_size_m, 0.02);
}

TEST(VoxelGridConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(VoxelGridConfig{.leaf_size_m = 0}, "VoxelGridConfig::leaf_size_m"));
  EXPECT_TRUE(RejectsNaming(VoxelGridConfig{.leaf_size_m = -1}, "VoxelGridConfig::leaf_size_m"));
  EXPECT_THROW(VoxelDownsample({}, {.leaf_size_m = 0}), std::invalid_argument);
}

TEST(VoxelGridConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(VoxelGridConfig{.leaf_size_m = 0.035}));
}

TEST(VoxelDownsample, OneCentroidPerVoxel) {
  const PointCloud in = {
      {0.001, 0.001, 0.001}, {0.019, 0.001, 0.001}, {0.03, 0, 0}, {-0.001, 0, 0}};
  const PointCloud out = VoxelDownsample(in, {.leaf_size_m = 0.02});
  ASSERT_EQ(out.size(), 3u);
  // pcl order: by linear voxel index, x fastest
  EXPECT_NEAR(out[0].x(), -0.001, 1e-12);
  EXPECT_NEAR(out[1].x(), 0.010, 1e-12);
  EXPECT_NEAR(out[2].x(), 0.03, 1e-12);
}

TEST(VoxelDownsample, EqualsAnOrderedMapOfVoxels) {
  // the definition: voxels in (z, y, x) order, each the mean of its points in input order
  PointCloud cloud = RealisticScanForVoxels();
  cloud.emplace_back(NAN, 0.0, 0.0);
  for (const double leaf : {0.02, 0.05}) {
    std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, PointCloud> voxels;
    for (const Eigen::Vector3d& p : cloud) {
      if (!p.allFinite()) continue;
      const auto at = [&](int d) {
        return static_cast<std::int64_t>(std::floor(p[d] / leaf));
      };
      voxels[{at(2), at(1), at(0)}].push_back(p);
    }
    PointCloud expected;
    for (const auto& [key, points] : voxels) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& p : points) sum += p;
      expected.push_back(sum / static_cast<double>(points.size()));
    }
    EXPECT_EQ(VoxelDownsample(cloud, {.leaf_size_m = leaf}), expected) << leaf;
  }
}

TEST(VoxelDownsample, WithAGateEqualsPassThroughThenVoxelGrid) {
  PointCloud cloud = RealisticScanForVoxels();
  cloud.emplace_back(0.0, NAN, 1.0);
  for (const PassThroughConfig& gate : {PassThroughConfig{},
                                        PassThroughConfig{.axis = "x", .min_m = 1.0, .max_m = 2.5},
                                        PassThroughConfig{.min_m = 5.0, .max_m = 6.0}}) {
    EXPECT_EQ(VoxelDownsample(cloud, {}, gate), VoxelDownsample(PassThrough(cloud, gate)))
        << gate.axis << " " << gate.min_m;
  }
  EXPECT_THROW(VoxelDownsample(cloud, {}, PassThroughConfig{.axis = "w"}), std::invalid_argument);
}

class VoxelDownsampleOracle : public ::testing::TestWithParam<double> {};

TEST_P(VoxelDownsampleOracle, MatchesPclVoxelGrid) {
  const double leaf = GetParam();
  const PointCloud cloud = FloatCloud(testing::RoomCornerCloud(7, 0.0));
  const PointCloud ours = VoxelDownsample(cloud, {.leaf_size_m = leaf});

  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(ToPcl(cloud));
  grid.setLeafSize(static_cast<float>(leaf), static_cast<float>(leaf), static_cast<float>(leaf));
  pcl::PointCloud<pcl::PointXYZ> theirs;
  grid.filter(theirs);

  // float rounding may move a point sitting on a voxel face: allow 0.1 % of the voxels to differ
  const double n = static_cast<double>(theirs.size());
  EXPECT_NEAR(static_cast<double>(ours.size()), n, 1e-3 * n);
  PointCloud theirs_d;
  for (const auto& p : theirs) theirs_d.emplace_back(p.x, p.y, p.z);
  const geometry::KdTree tree(theirs_d);
  int matched = 0;
  for (const auto& p : ours) {
    if (tree.Nearest(p, 1e-5 * 1e-5, nullptr) >= 0) ++matched;
  }
  EXPECT_GE(matched, static_cast<int>(0.998 * static_cast<double>(ours.size())));
}

INSTANTIATE_TEST_SUITE_P(Leaves, VoxelDownsampleOracle, ::testing::Values(0.02, 0.06));

// ---- statistical outlier removal

TEST(StatisticalOutlierConfig, DefaultsAreValid) {
  const StatisticalOutlierConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.mean_k, 50);
  EXPECT_EQ(c.stddev_mul, 1.0);
}

TEST(StatisticalOutlierConfig, RejectsInvalid) {
  EXPECT_TRUE(
      RejectsNaming(StatisticalOutlierConfig{.mean_k = 0}, "StatisticalOutlierConfig::mean_k"));
  EXPECT_TRUE(RejectsNaming(StatisticalOutlierConfig{.stddev_mul = INFINITY},
                            "StatisticalOutlierConfig::stddev_mul"));
}

TEST(StatisticalOutlierConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(StatisticalOutlierConfig{.mean_k = 12, .stddev_mul = 2.5}));
  EXPECT_TRUE(YamlRoundTrips(StatisticalOutlierConfig{.use_pcl = true}));
}

TEST(RemoveStatisticalOutliers, MatchesPclStatisticalOutlierRemoval) {
  // a room corner plus scattered outliers
  PointCloud cloud = testing::RoomCornerCloud(3, 0.03);
  const PointCloud noise = UniformBox(300, -0.5, 3.0, 11);
  cloud.insert(cloud.end(), noise.begin(), noise.end());
  cloud = FloatCloud(cloud);
  const PointCloud ours = RemoveStatisticalOutliers(cloud);

  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(ToPcl(cloud));
  sor.setMeanK(50);
  sor.setStddevMulThresh(1.0);
  pcl::PointCloud<pcl::PointXYZ> theirs;
  sor.filter(theirs);

  // single versus double precision can flip points right at the threshold
  const double n = static_cast<double>(theirs.size());
  EXPECT_NEAR(static_cast<double>(ours.size()), n, 2e-3 * n);
  PointCloud theirs_d;
  for (const auto& p : theirs) theirs_d.emplace_back(p.x, p.y, p.z);
  const geometry::KdTree tree(theirs_d);
  int matched = 0;
  for (const auto& p : ours) {
    if (tree.Nearest(p, 1e-12, nullptr) >= 0) ++matched;
  }
  EXPECT_GE(matched, static_cast<int>(0.998 * static_cast<double>(ours.size())));
  EXPECT_LT(ours.size(), cloud.size() - 150);  // most scattered points are gone
}

// a Kinect-sized view of the corridor (about 30 000 points on 2 cm voxels, 3 mm noise) with 1 %
// scattered outliers, in float-representable coordinates: the input of the 3DLM filters
PointCloud RealisticScan() {
  PointCloud cloud = testing::CorridorCloud(21, 0.02, 0.003);
  const PointCloud noise = UniformBox(static_cast<int>(cloud.size() / 100), 0.5, 3.0, 22);
  cloud.insert(cloud.end(), noise.begin(), noise.end());
  return FloatCloud(cloud);
}

// the reference of RemoveStatisticalOutliers(): k nearest neighbours from the k-d tree
PointCloud SorByKdTree(const PointCloud& cloud, const StatisticalOutlierConfig& config) {
  const geometry::KdTree tree(cloud);
  std::vector<double> mean_dist(cloud.size());
  std::vector<int> indices;
  std::vector<double> d2;
  for (size_t i = 0; i < cloud.size(); ++i) {
    tree.Knn(cloud[i], config.mean_k + 1, &indices, &d2);
    double sum = 0.0;
    for (size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(d2[j]);
    mean_dist[i] = d2.size() > 1 ? sum / static_cast<double>(d2.size() - 1) : 0.0;
  }
  double sum = 0.0, sq_sum = 0.0;
  for (const double d : mean_dist) {
    sum += d;
    sq_sum += d * d;
  }
  const double n = static_cast<double>(cloud.size());
  const double threshold =
      sum / n + config.stddev_mul * std::sqrt(std::max((sq_sum - sum * sum / n) / (n - 1.0), 0.0));
  PointCloud out;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (mean_dist[i] <= threshold) out.push_back(cloud[i]);
  }
  return out;
}

TEST(RemoveStatisticalOutliers, KeepsTheSameSetAsPclOnARealisticScan) {
  const PointCloud cloud = RealisticScan();
  ASSERT_GT(cloud.size(), 20000u);
  const PointCloud ours = RemoveStatisticalOutliers(cloud);

  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(ToPcl(cloud));
  sor.setMeanK(50);
  sor.setStddevMulThresh(1.0);
  pcl::PointCloud<pcl::PointXYZ> theirs;
  sor.filter(theirs);

  // the same points in the same order (PCL's floats flip none here)
  ASSERT_EQ(ours.size(), theirs.size());
  for (size_t i = 0; i < ours.size(); ++i) {
    ASSERT_EQ(ours[i].cast<float>(), theirs[i].getVector3fMap()) << "point " << i;
  }
  EXPECT_LT(ours.size(), cloud.size() - cloud.size() / 200);  // the scattered points are gone
  // use_pcl runs that filter
  EXPECT_EQ(RemoveStatisticalOutliers(cloud, {.use_pcl = true}), ours);
}

TEST(RemoveStatisticalOutliers, EqualsTheKdTreeReference) {
  // a realistic scan, a tiny cloud (fewer points than k) and a sparse one with far outliers
  PointCloud sparse = UniformBox(400, 0.0, 1.0, 31);
  sparse.emplace_back(25.0, 0.0, 0.0);
  sparse.emplace_back(-3.0, 40.0, 2.0);
  for (const PointCloud& cloud : {RealisticScan(), UniformBox(20, 0.0, 1.0, 30), sparse}) {
    for (const int k : {1, 8, 50}) {
      const StatisticalOutlierConfig config{.mean_k = k, .stddev_mul = 1.0};
      EXPECT_EQ(RemoveStatisticalOutliers(cloud, config), SorByKdTree(cloud, config))
          << cloud.size() << " points, k = " << k;
    }
  }
}

TEST(RemoveStatisticalOutliers, IsIndependentOfThreadCount) {
  PointCloud cloud = testing::RoomCornerCloud(4, 0.04);
  const PointCloud noise = UniformBox(100, 0.0, 2.5, 12);
  cloud.insert(cloud.end(), noise.begin(), noise.end());
  const PointCloud many = RemoveStatisticalOutliers(cloud);
  PointCloud one;
  tbb::task_arena(1).execute([&] { one = RemoveStatisticalOutliers(cloud); });
  EXPECT_EQ(one, many);
  const PointCloud scan = RealisticScan();
  PointCloud scan_one;
  tbb::task_arena(1).execute([&] { scan_one = RemoveStatisticalOutliers(scan); });
  PointCloud scan_two;
  tbb::task_arena(2).execute([&] { scan_two = RemoveStatisticalOutliers(scan); });
  EXPECT_EQ(scan_one, scan_two);
}

// ---- moving least squares

TEST(MlsConfig, DefaultsAreValid) {
  EXPECT_FALSE(MlsConfig{}.Validate());
  EXPECT_EQ(MlsConfig{}.backend, "fast");
  EXPECT_EQ(MlsConfig{}.polynomial_order, 2);
}

TEST(MlsConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(MlsConfig{.search_radius_m = 0}, "MlsConfig::search_radius_m"));
  EXPECT_TRUE(RejectsNaming(MlsConfig{.polynomial_order = 7}, "MlsConfig::polynomial_order"));
  EXPECT_TRUE(RejectsNaming(MlsConfig{.backend = "flann"}, "MlsConfig::backend"));
}

TEST(MlsConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(
      MlsConfig{.search_radius_m = 0.6, .polynomial_order = 1, .compute_normals = false}));
  EXPECT_TRUE(YamlRoundTrips(MlsConfig{.backend = "pcl"}));
}

TEST(SmoothMls, FlattensANoisyPlaneAndGivesItsNormal) {
  Rng rng(5);
  PointCloud plane;
  for (int i = 0; i < 4000; ++i) {
    plane.emplace_back(rng.Uniform(0, 1), rng.Uniform(0, 1), 2.0 + rng.Gaussian(0, 0.003));
  }
  std::vector<Eigen::Vector3d> normals;
  const PointCloud out = SmoothMls(plane, {}, &normals);
  ASSERT_EQ(out.size(), plane.size());
  ASSERT_EQ(normals.size(), out.size());
  double before = 0, after = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    before += std::pow(plane[i].z() - 2.0, 2);
    after += std::pow(out[i].z() - 2.0, 2);
  }
  EXPECT_LT(std::sqrt(after / out.size()), 0.5 * std::sqrt(before / out.size()));
  EXPECT_GT(std::abs(normals[out.size() / 2].z()), 0.99);
}

class SmoothMlsOracle : public ::testing::TestWithParam<int> {};

TEST_P(SmoothMlsOracle, MatchesPclMovingLeastSquaresOnARealisticScan) {
  // the realistic scan after outlier removal, as in the 3DLM chain
  const PointCloud cloud = RemoveStatisticalOutliers(RealisticScan());
  MlsConfig config;
  config.polynomial_order = GetParam();
  std::vector<Eigen::Vector3d> our_normals;
  const PointCloud ours = SmoothMls(cloud, config, &our_normals);
  config.backend = "pcl";
  std::vector<Eigen::Vector3d> pcl_normals;
  const PointCloud theirs = SmoothMls(cloud, config, &pcl_normals);

  // same points kept, each within a micrometre; PCL rounds to float (~0.2 um at 3 m)
  constexpr double kPointTolM = 1e-5;
  ASSERT_EQ(ours.size(), theirs.size());
  ASSERT_EQ(our_normals.size(), ours.size());
  double max_error_m = 0.0;
  int normals_apart = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    max_error_m = std::max(max_error_m, (ours[i] - theirs[i]).norm());
    if ((our_normals[i] - pcl_normals[i]).norm() > 1e-3) ++normals_apart;
  }
  EXPECT_LT(max_error_m, kPointTolM);
  // normals agree (sign included) but where the fit is ill-conditioned
  EXPECT_LE(normals_apart, static_cast<int>(ours.size() / 1000));
  // and the smoothing did something
  double moved = 0.0;
  for (size_t i = 0; i < ours.size(); ++i) moved += (ours[i] - cloud[i]).norm();
  EXPECT_GT(moved / static_cast<double>(ours.size()), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Orders, SmoothMlsOracle, ::testing::Values(1, 2, 3));

TEST(SmoothMls, DropsPointsWithFewerThanThreeNeighboursAsPcl) {
  PointCloud cloud = UniformBox(2000, 0.0, 0.5, 40);
  cloud.emplace_back(3.0, 3.0, 3.0);   // alone
  cloud.emplace_back(5.0, 5.0, 5.0);   // a pair
  cloud.emplace_back(5.01, 5.0, 5.0);  //
  cloud = FloatCloud(cloud);
  const PointCloud ours = SmoothMls(cloud);
  const PointCloud theirs = SmoothMls(cloud, MlsConfig{.backend = "pcl"});
  EXPECT_EQ(ours.size(), theirs.size());
  EXPECT_LE(ours.size(), cloud.size() - 3);
}

TEST(SmoothMls, IsIndependentOfThreadCount) {
  const PointCloud cloud = RealisticScan();
  std::vector<Eigen::Vector3d> normals_one;
  std::vector<Eigen::Vector3d> normals_two;
  PointCloud one;
  PointCloud two;
  tbb::task_arena(1).execute([&] { one = SmoothMls(cloud, {}, &normals_one); });
  tbb::task_arena(2).execute([&] { two = SmoothMls(cloud, {}, &normals_two); });
  EXPECT_EQ(one, two);
  EXPECT_EQ(normals_one, normals_two);
}

// ---- random sampling

TEST(RandomSamplingConfig, DefaultsAreValid) {
  EXPECT_FALSE(RandomSamplingConfig{}.Validate());
}

TEST(RandomSamplingConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(RandomSamplingConfig{.ratio = 1.5}, "RandomSamplingConfig::ratio"));
  EXPECT_TRUE(RejectsNaming(RandomSamplingConfig{.ratio = -0.1}, "RandomSamplingConfig::ratio"));
  EXPECT_TRUE(RejectsNaming(RandomSamplingConfig{.target_count = -2},
                            "RandomSamplingConfig::target_count"));
}

TEST(RandomSamplingConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(
      RandomSamplingConfig{.ratio = 0.25, .target_count = 900, .seed = 1234567890123ull}));
}

TEST(RandomSample, KeepsExactRatioDeterministicallyInOrder) {
  const PointCloud cloud = UniformBox(10001, 0, 1, 2);
  const PointCloud a = RandomSample(cloud, {.ratio = 0.3, .seed = 9});
  const PointCloud b = RandomSample(cloud, {.ratio = 0.3, .seed = 9});
  const PointCloud c = RandomSample(cloud, {.ratio = 0.3, .seed = 10});
  EXPECT_EQ(a.size(), 3000u);  // round(0.3 * 10001)
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // a subset, in input order
  size_t j = 0;
  for (const auto& p : a) {
    while (j < cloud.size() && cloud[j] != p) ++j;
    ASSERT_LT(j, cloud.size());
  }
  EXPECT_EQ(RandomSample(cloud, {.target_count = 1234}).size(), 1234u);
  EXPECT_EQ(RandomSample(cloud, {.target_count = 20000}).size(), cloud.size());
}

TEST(SampleIndices, IsUniform) {
  // each index is chosen with probability m / n
  std::vector<int> hits(10, 0);
  Rng rng(1);
  for (int trial = 0; trial < 20000; ++trial) {
    for (const size_t i : SampleIndices(10, 3, &rng)) ++hits[i];
  }
  for (const int h : hits) EXPECT_NEAR(h, 6000, 250);
}

// ---- bionic filter

TEST(BionicFilterConfig, DefaultsAreValid) {
  const BionicFilterConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.beta_m, 4.096);
  EXPECT_EQ(c.a_m, 1.22);
  EXPECT_EQ(c.b_m, 3.81);
  EXPECT_EQ(c.num_bands, 3);
}

TEST(BionicFilterConfig, RejectsInvalid) {
  EXPECT_TRUE(RejectsNaming(BionicFilterConfig{.beta_m = 0}, "BionicFilterConfig::beta_m"));
  EXPECT_TRUE(RejectsNaming(BionicFilterConfig{.a_m = -1}, "BionicFilterConfig::a_m"));
  EXPECT_TRUE(RejectsNaming(BionicFilterConfig{.a_m = 2, .b_m = 1}, "BionicFilterConfig::b_m"));
  EXPECT_TRUE(RejectsNaming(BionicFilterConfig{.num_bands = 0}, "BionicFilterConfig::num_bands"));
}

TEST(BionicFilterConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(
      BionicFilterConfig{.beta_m = 5, .a_m = 1, .b_m = 4, .num_bands = 5, .seed = 3}));
}

TEST(BionicWeight, IsPaperEquationThree) {
  EXPECT_EQ(BionicWeight(1.22), 0.0);  // open interval
  EXPECT_EQ(BionicWeight(3.81), 0.0);
  EXPECT_EQ(BionicWeight(0.5), 0.0);
  EXPECT_NEAR(BionicWeight(2.048), 0.75, 1e-12);  // 1 - (1/2)^2
}

TEST(BionicDepthFilter, KeepsPaperFractionsPerBandAndNothingOutside) {
  // uniform depth in [0.5, 4.5] with lateral spread
  Rng rng(17);
  PointCloud cloud;
  for (int i = 0; i < 200000; ++i) {
    cloud.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(0.5, 4.5));
  }
  BionicFilterSummary summary;
  const PointCloud out = BionicDepthFilter(cloud, {}, &summary);

  // band means of a uniform depth are the band centres; h of those (paper 000 eqs. 3-7)
  const double w = (3.81 - 1.22) / 3.0;
  const double expected[3] = {0.838, 0.624, 0.321};
  ASSERT_EQ(summary.bands.size(), 3u);
  for (int b = 0; b < 3; ++b) {
    const BionicBand& band = summary.bands[b];
    const double centre = 1.22 + (b + 0.5) * w;
    EXPECT_NEAR(band.mean_depth_m, centre, 0.01);
    EXPECT_NEAR(band.keep_fraction, 1.0 - std::pow(centre / 4.096, 2), 0.003);
    EXPECT_NEAR(band.keep_fraction, expected[b], 0.004);
    EXPECT_EQ(band.points_kept, std::lround(band.keep_fraction * band.points_in));
  }
  int in_band[3] = {0, 0, 0};
  for (const auto& p : out) {
    ASSERT_GT(p.z(), 1.22);
    ASSERT_LT(p.z(), 3.81);
    ++in_band[std::min(2, static_cast<int>((p.z() - 1.22) / w))];
  }
  for (int b = 0; b < 3; ++b) {
    EXPECT_EQ(in_band[b], summary.bands[b].points_kept);
    EXPECT_NEAR(static_cast<double>(in_band[b]) / summary.bands[b].points_in, expected[b], 0.004);
  }
  EXPECT_EQ(summary.points_kept, static_cast<int>(out.size()));
  EXPECT_EQ(out, BionicDepthFilter(cloud));  // deterministic
}

}  // namespace
}  // namespace rgbdlab::slam
