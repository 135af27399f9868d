#include "core/io/ply_io.hpp"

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
#include "scenes/builders/furniture.hpp"
#include "scenes/builders/humanoid.hpp"
#include "scenes/mesh_io.hpp"
#include "scenes/primitives.hpp"
#include "scenes/textures.hpp"
#include "tests/scenes/scene_testing.hpp"

namespace rgbdlab::scenes {
namespace {

using ::testing::HasSubstr;
using namespace scene_testing;  // NOLINT(google-build-using-namespace)

TEST(Ply, MeshRoundTripsThroughBinaryFile) {
  const TempDir dir;
  const TriangleMesh box = TransformMesh(MakeBox(Eigen::Vector3d(1, 2, 3)),
                                         Eigen::Isometry3d(Eigen::Translation3d(0.5, -1, 2)));
  io::WritePlyMesh(dir.File("box.ply"), box.vertices, box.triangles);
  const io::PlyMesh back = io::ReadPly(dir.File("box.ply"));
  EXPECT_EQ(back.vertices, box.vertices);
  EXPECT_EQ(back.triangles, box.triangles);
  EXPECT_TRUE(back.colors.empty());
  // through the scene mesh loader too
  EXPECT_NEAR(EnclosedVolume(LoadMeshFile(dir.File("box.ply"))), 6.0, kVolumeTolM3);
}

TEST(Ply, PointsWithColoursRoundTrip) {
  const TempDir dir;
  const std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {1.5, -2.25, 3}, {1e-3, 4, -5}};
  const std::vector<io::PlyColor> colors = {{255, 0, 0}, {0, 255, 0}, {1, 2, 3}};
  io::WritePlyPoints(dir.File("cloud.ply"), points, colors);
  const io::PlyMesh back = io::ReadPly(dir.File("cloud.ply"));
  ASSERT_EQ(back.vertices.size(), 3u);
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_TRUE(back.vertices[i].isApprox(points[i].cast<float>()));
    EXPECT_EQ(back.colors[i], colors[i]);
  }
  EXPECT_TRUE(back.triangles.empty());
  EXPECT_THAT(ErrorOf([&] {
                io::WritePlyPoints(dir.File("bad.ply"), points, {{1, 2, 3}});
              }),
              HasSubstr("bad.ply"));
}

TEST(Ply, ReadsAsciiWithExtraPropertiesAndQuads) {
  const TempDir dir;
  io::WriteFileAtomic(dir.File("quad.ply"), R"(ply
format ascii 1.0
comment a unit square as one quad
element vertex 4
property double x
property double y
property double z
property float nx
property uchar red
property uchar green
property uchar blue
element face 1
property list uchar uint vertex_index
element edge 1
property int vertex1
property int vertex2
end_header
0 0 0 0.5 10 20 30
1 0 0 0.5 10 20 30
1 1 0 0.5 10 20 30
0 1 0 0.5 10 20 30
4 0 1 2 3
0 1
)");
  const io::PlyMesh mesh = io::ReadPly(dir.File("quad.ply"));
  ASSERT_EQ(mesh.vertices.size(), 4u);
  ASSERT_EQ(mesh.triangles.size(), 2u);
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(mesh.colors[2], io::PlyColor(10, 20, 30));
}

TEST(Ply, TruncatedOrMalformedFileIsAnErrorNamingTheFile) {
  const TempDir dir;
  const TriangleMesh box = MakeBox(Eigen::Vector3d(1, 1, 1));
  io::WritePlyMesh(dir.File("box.ply"), box.vertices, box.triangles);
  const std::string bytes = io::ReadTextFile(dir.File("box.ply"));
  io::WriteFileAtomic(dir.File("truncated.ply"), bytes.substr(0, bytes.size() - 7));
  const std::string truncated = ErrorOf([&] { io::ReadPly(dir.File("truncated.ply")); });
  EXPECT_THAT(truncated, HasSubstr("truncated.ply"));
  EXPECT_THAT(truncated, HasSubstr("truncated"));
  io::WriteFileAtomic(dir.File("header.ply"), bytes.substr(0, 40));
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("header.ply")); }), HasSubstr("header.ply"));
  io::WriteFileAtomic(dir.File("big.ply"), "ply\nformat binary_big_endian 1.0\nend_header\n");
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("big.ply")); }), HasSubstr("big.ply"));
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("missing.ply")); }), HasSubstr("missing.ply"));
  io::WriteFileAtomic(
      dir.File("index.ply"),
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n3 0 1 2\n");
  EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("index.ply")); }), HasSubstr("out of range"));
}

TEST(Ply, EveryTruncationOfABinaryFileIsAnError) {
  const TempDir dir;
  io::PlyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  mesh.triangles = {{0, 1, 2}};
  mesh.face_ids = {42};
  io::WritePlyMesh(dir.File("tri.ply"), mesh);
  const std::string bytes = io::ReadTextFile(dir.File("tri.ply"));
  EXPECT_EQ(io::ReadPly(dir.File("tri.ply")).face_ids, std::vector<std::uint16_t>{42});
  for (size_t length = 0; length < bytes.size(); ++length) {
    io::WriteFileAtomic(dir.File("cut.ply"), bytes.substr(0, length));
    EXPECT_THAT(ErrorOf([&] { io::ReadPly(dir.File("cut.ply")); }), HasSubstr("cut.ply"))
        << "length " << length;
  }
}

}  // namespace
}  // namespace rgbdlab::scenes
