#include "scenes/primitives.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "scenes/builders/furniture.hpp"
#include "scenes/builders/humanoid.hpp"
#include "scenes/mesh_io.hpp"
#include "scenes/textures.hpp"
#include "tests/scenes/scene_testing.hpp"

namespace rgbdlab::scenes {
namespace {

using namespace scene_testing;  // NOLINT(google-build-using-namespace)

TEST(Primitives, BoxHasTheRightAreaVolumeAndOutwardNormals) {
  const Eigen::Vector3d size(1.0, 2.0, 3.0);
  const TriangleMesh box = MakeBox(size);
  EXPECT_EQ(box.triangles.size(), 12u);
  EXPECT_EQ(box.uvs.size(), box.vertices.size());
  EXPECT_NEAR(SurfaceArea(box), 2 * (1 * 2 + 2 * 3 + 1 * 3), kAreaTolM2);
  EXPECT_NEAR(EnclosedVolume(box), 6.0, kVolumeTolM3);
  for (size_t i = 0; i < box.triangles.size(); ++i) {
    // the box is centred on the origin, so outward normals point away from it
    const Eigen::Vector3i& t = box.triangles[i];
    const Eigen::Vector3d centroid =
        (box.vertices[t[0]] + box.vertices[t[1]] + box.vertices[t[2]]).cast<double>() / 3.0;
    EXPECT_GT(TriangleNormal(box, i).dot(centroid), 0.0) << "triangle " << i;
  }
  const Eigen::AlignedBox3d bounds = Bounds(box);
  EXPECT_TRUE(bounds.min().isApprox(-0.5 * size));
  EXPECT_TRUE(bounds.max().isApprox(0.5 * size));
}

TEST(Primitives, BoxUvsTileAtTheTextureScale) {
  // a 3 m tall face with 0.5 m per repeat spans v in [0, 6]
  const TriangleMesh box = MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0), UvMapping{.scale_m = 0.5});
  float max_v = 0.0f;
  for (const Eigen::Vector2f& uv : box.uvs) max_v = std::max(max_v, uv.y());
  EXPECT_FLOAT_EQ(max_v, 6.0f);
  const TriangleMesh fitted = MakeBox(Eigen::Vector3d(1.0, 2.0, 3.0), UvMapping{.fit = true});
  for (const Eigen::Vector2f& uv : fitted.uvs) {
    EXPECT_GE(uv.minCoeff(), 0.0f);
    EXPECT_LE(uv.maxCoeff(), 1.0f);
  }
}

TEST(Primitives, ClosedShapesHaveOutwardNormalsAndNearAnalyticVolume) {
  const double r = 0.5, h = 2.0;
  const TriangleMesh cylinder = MakeCylinder(r, h, 64);
  const double polygon_area = 0.5 * 64 * r * r * std::sin(2 * std::numbers::pi / 64);
  EXPECT_NEAR(EnclosedVolume(cylinder), polygon_area * h, 1e-5);
  const TriangleMesh sphere = MakeSphere(r, 48);
  EXPECT_NEAR(EnclosedVolume(sphere), 4.0 / 3.0 * std::numbers::pi * r * r * r, 0.01);
  for (const TriangleMesh* mesh : {&cylinder, &sphere}) {
    for (size_t i = 0; i < mesh->triangles.size(); ++i) {
      const Eigen::Vector3i& t = mesh->triangles[i];
      const Eigen::Vector3d c =
          (mesh->vertices[t[0]] + mesh->vertices[t[1]] + mesh->vertices[t[2]]).cast<double>() / 3.0;
      ASSERT_GT(TriangleNormal(*mesh, i).dot(c), 0.0) << "triangle " << i;
    }
  }
  const TriangleMesh plane = MakePlane(Eigen::Vector2d(2.0, 3.0));
  EXPECT_NEAR(SurfaceArea(plane), 6.0, kAreaTolM2);
  EXPECT_GT(TriangleNormal(plane, 0).z(), 0.99);
}

}  // namespace
}  // namespace rgbdlab::scenes
