#include "sim/sensors/kinect_depth_formation.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "sim/sensors/kinect_noise.hpp"

namespace rgbdlab::sim::kinect {
namespace {

constexpr int kW = 640, kH = 480;

KinectConfig Unregistered(KinectConfig config) {
  config.register_depth = false;
  return config;
}

// a workspace of the ir image whose returns have 1/Z `inv_of(u, v)` and |cos theta| `cos_theta`,
// before and after the edge effects (none here)
template <typename InverseDepth>
Workspace Returns(const InverseDepth& inv_of, float cos_theta = 1.0f) {
  Workspace ws;
  ws.Resize(static_cast<size_t>(kW) * kH, static_cast<size_t>(kW) * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const size_t i = static_cast<size_t>(v) * kW + u;
      ws.inv[i] = ws.inv_edges[i] = inv_of(u, v);
      ws.cos_ir[i] = cos_theta;
      ws.near_edge[i] = 0;
    }
  }
  return ws;
}

void Form(const KinectConfig& config, std::uint64_t seed, Workspace* ws) {
  tbb::task_arena arena(2);
  FormDepth(config, DepthOfRawTable(config), seed, arena, ws);
}

TEST(DepthOfRawTable, IsTheReportedDepthInRangeElseZero) {
  const KinectConfig config;
  const std::vector<float> table = DepthOfRawTable(config);
  const KinectQuantisationConfig& q = config.quantisation;
  ASSERT_EQ(table.size(), static_cast<size_t>(q.raw_invalid) + 1);
  EXPECT_EQ(table[q.raw_invalid], 0.0f);  // no measurement
  for (int raw = 0; raw < q.raw_invalid; ++raw) {
    const double z = 1.0 / (q.offset_inv_m - raw * q.step_inv_m);  // [Burrus]
    const bool in_range = z >= config.min_depth_m && z <= config.max_depth_m;
    // whole millimetres of z, in float
    ASSERT_NEAR(table[raw], in_range ? std::round(z * 1000.0) / 1000.0 : 0.0, 1e-6) << raw;
  }
}

TEST(FormDepth, LevelsAreTheDisparityStepTimesZSquared) {
  KinectConfig config = Unregistered(KinectConfig::Noiseless());
  config.quantisation.enabled = true;
  const double step = config.quantisation.step_inv_m;
  for (const double z : {1.0, 2.0, 3.0, 4.0}) {
    // depth sweeps +-10 % of Z across the image's columns
    Workspace ws = Returns(
        [z](int u, int) { return static_cast<float>(1.0 / (z * (0.9 + 0.2 * u / (kW - 1.0)))); });
    Form(config, 1, &ws);
    std::set<float> levels;
    for (int u = 0; u < kW; ++u) {
      const double truth = 1.0 / ws.inv[240 * kW + u];
      const float d = ws.depth_ir[240 * kW + u];
      // on the raw grid: within half a step (in 1/Z) and half a millimetre of the truth
      ASSERT_NEAR(d, truth, 0.5 * step * truth * truth * 1.01 + 5e-4) << u;
      levels.insert(d);
    }
    ASSERT_GT(levels.size(), 10u);
    const double mean_step = (*levels.rbegin() - *levels.begin()) / (levels.size() - 1.0);
    const double expected = step * z * z;
    EXPECT_NEAR(mean_step, expected, 0.03 * expected) << "at " << z << " m";
  }
}

TEST(FormDepth, NoReturnNoDepth) {
  KinectConfig config = Unregistered(KinectConfig{});
  Workspace ws = Returns([](int u, int) { return u < 320 ? 0.0f : 0.5f; });
  Form(config, 1, &ws);
  for (int u = 0; u < 320; ++u) ASSERT_EQ(ws.depth_ir[100 * kW + u], 0.0f);
  EXPECT_GT(ws.depth_ir[100 * kW + 400], 0.0f);
}

TEST(FormDepth, AxialNoiseOnAPlaneHasNguyensSigmaWithTheQuantisation) {
  // the device's output, quantisation included, has sigma_z(z, theta) of [Nguyen] eq. (1)-(2)
  const KinectConfig config = Unregistered(KinectConfig{});
  for (const double theta_deg : {0.0, 70.0}) {
    const double theta = theta_deg * std::numbers::pi / 180.0;
    for (const double z : {1.0, 2.0, 3.0}) {
      Workspace ws = Returns([z](int, int) { return static_cast<float>(1.0 / z); },
                             static_cast<float>(std::cos(theta)));
      Form(config, 3, &ws);
      double sum = 0.0, sum2 = 0.0;
      int n = 0;
      for (const float d : ws.depth_ir) {
        if (d == 0.0f) continue;
        sum += d;
        sum2 += static_cast<double>(d) * d;
        ++n;
      }
      ASSERT_GT(n, kW * kH * 99 / 100);
      const double mean = sum / n;
      const double sigma = std::sqrt(sum2 / n - mean * mean);
      const double expected = AxialSigmaM(config.noise, z, theta);
      EXPECT_NEAR(sigma, expected, 0.05 * expected) << z << " m, " << theta_deg << " deg";
      EXPECT_NEAR(mean, z, 0.2 * expected) << z << " m, " << theta_deg << " deg";
    }
  }
}

TEST(FormDepth, LateralNoiseMovesEdgesBySigmaL) {
  // stripes 16 px wide at two depths, every pixel near an edge: a pixel left of an edge reports
  // the other stripe when its lateral draw rounds to >= 1 px, P(sigma_L N >= 1/2) with
  // sigma_L = 0.8 px at normal incidence ([Nguyen] eq. (3))
  KinectConfig config = Unregistered(KinectConfig::Noiseless());
  config.noise.lateral = true;
  Workspace ws = Returns([](int u, int) { return (u / 16) % 2 == 0 ? 1.0f / 1.5f : 1.0f / 3.0f; });
  std::fill(ws.near_edge.begin(), ws.near_edge.end(), 1);
  Form(config, 9, &ws);
  int moved = 0, n = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 15; u + 1 < kW; u += 16) {
      const size_t i = static_cast<size_t>(v) * kW + u;
      moved += std::abs(ws.depth_ir[i] - 1.0f / ws.inv[i + 1]) < 1e-4f;
      ++n;
    }
  }
  const double sigma_l = LateralSigmaPx(config.noise, 0.0);
  const double p = 0.5 * std::erfc(0.5 / sigma_l / std::numbers::sqrt2);
  EXPECT_NEAR(static_cast<double>(moved) / n, p, 0.02) << n << " pixels";
}

TEST(FormDepth, RegisteredRowsAreProjected) {
  const KinectConfig config = KinectConfig::Noiseless();
  Workspace ws = Returns([](int, int) { return 0.5f; });
  Form(config, 1, &ws);
  ASSERT_EQ(ws.reg_rows.size(), static_cast<size_t>(kH));
  EXPECT_LE(ws.reg_rows[240].first, ws.reg_rows[240].second);
  EXPECT_NE(ws.reg_cell[240 * kW + 320], kNoCell);
}

}  // namespace
}  // namespace rgbdlab::sim::kinect
