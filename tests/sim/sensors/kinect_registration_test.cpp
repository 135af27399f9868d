#include "sim/sensors/kinect_registration.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

namespace rgbdlab::sim::kinect {
namespace {

// the device, with a rotation between the cameras too (5 deg about y, 2 deg about x)
KinectConfig Rotated() {
  KinectConfig config;
  config.T_ir_rgb.linear() = (Eigen::AngleAxisd(0.0873, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(0.0349, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  return config;
}

TEST(ProjectRow, MapsAnIrPixelToTheRgbPixelOfItsPoint) {
  for (const KinectConfig& config : {KinectConfig{}, Rotated()}) {
    const CameraIntrinsics& Ki = config.ir_intrinsics;
    const CameraIntrinsics& Kr = config.rgb_intrinsics;
    const RowProjection p = MakeRowProjection(config);
    const int v = 200;
    const float y = static_cast<float>((v - Ki.cy) / Ki.fy);
    std::vector<float> z(Ki.width), z_rgb(Ki.width);
    std::vector<std::uint32_t> cell(Ki.width);
    for (int u = 0; u < Ki.width; ++u) z[u] = 1.0f + 0.005f * static_cast<float>(u);
    const auto [first, last] = ProjectRow(p, y, z.data(), cell.data(), z_rgb.data());
    int lo = Kr.height, hi = -1;
    for (int u = 0; u < Ki.width; ++u) {
      // the point of ir pixel (u, v) at depth z, in the rgb camera, and its rgb pixel
      const Eigen::Vector3d p_ir((u - Ki.cx) / Ki.fx * z[u], (v - Ki.cy) / Ki.fy * z[u], z[u]);
      const Eigen::Vector3d p_rgb = config.T_ir_rgb.inverse() * p_ir;
      const double col = Kr.fx * p_rgb.x() / p_rgb.z() + Kr.cx;
      const double row = Kr.fy * p_rgb.y() / p_rgb.z() + Kr.cy;
      // whole millimetres, as the device reports
      ASSERT_NEAR(z_rgb[u], std::round(p_rgb.z() * 1000.0) / 1000.0, 1e-6) << u;
      const auto on_boundary = [](double x) {
        return std::abs(x - std::floor(x) - 0.5) < 1e-3;
      };
      if (on_boundary(col) || on_boundary(row)) {  // float rounding decides the pixel
        if (cell[u] != kNoCell) {
          lo = std::min(lo, static_cast<int>(cell[u]) / Kr.width);
          hi = std::max(hi, static_cast<int>(cell[u]) / Kr.width);
        }
        continue;
      }
      if (col < -0.5 || col >= Kr.width - 0.5 || row < -0.5 || row >= Kr.height - 0.5) {
        ASSERT_EQ(cell[u], kNoCell) << u;
        continue;
      }
      const int c = static_cast<int>(std::lround(col)), r = static_cast<int>(std::lround(row));
      ASSERT_EQ(cell[u], static_cast<std::uint32_t>(r * Kr.width + c)) << u;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
    EXPECT_EQ(first, lo);
    EXPECT_EQ(last, hi);
  }
}

TEST(ProjectRow, NoDepthLandsNowhere) {
  const KinectConfig config;
  const RowProjection p = MakeRowProjection(config);
  const int w = config.ir_intrinsics.width;
  std::vector<float> z(w, 0.0f), z_rgb(w, 1.0f);
  std::vector<std::uint32_t> cell(w, 0);
  const auto [first, last] = ProjectRow(p, 0.0f, z.data(), cell.data(), z_rgb.data());
  EXPECT_GT(first, last);  // no rgb row reached
  for (int u = 0; u < w; ++u) {
    ASSERT_EQ(cell[u], kNoCell);
    ASSERT_EQ(z_rgb[u], 0.0f);
  }
}

TEST(RegisterToRgb, NearestSurfaceWinsAndEmptyCellsAreZero) {
  KinectConfig config;
  config.ir_intrinsics.width = config.rgb_intrinsics.width = 4;
  config.ir_intrinsics.height = config.rgb_intrinsics.height = 3;
  Workspace ws;
  ws.Resize(12, 12);
  std::fill(ws.reg_cell.begin(), ws.reg_cell.end(), kNoCell);
  ws.reg_rows.assign(3, {3, -1});
  // three ir pixels land in rgb cell 5 (row 1), nearest 1.25 m; one in cell 11 (row 2)
  const auto land = [&](int i, std::uint32_t cell, float z) {
    ws.reg_cell[i] = cell;
    ws.reg_z[i] = z;
    const int ir_row = i / 4, rgb_row = static_cast<int>(cell) / 4;
    ws.reg_rows[ir_row] = {std::min(ws.reg_rows[ir_row].first, rgb_row),
                           std::max(ws.reg_rows[ir_row].second, rgb_row)};
  };
  land(0, 5, 2.0f);
  land(6, 5, 1.25f);
  land(9, 5, 3.0f);
  land(10, 11, 0.8f);
  DepthImage depth;
  tbb::task_arena arena(2);
  RegisterToRgb(config, arena, ws, &depth);
  ASSERT_EQ(depth.width, 4);
  ASSERT_EQ(depth.height, 3);
  for (int cell = 0; cell < 12; ++cell) {
    const float expected = cell == 5 ? 1.25f : cell == 11 ? 0.8f : 0.0f;
    EXPECT_EQ(depth.depth_m[cell], expected) << cell;
  }
}

}  // namespace
}  // namespace rgbdlab::sim::kinect
