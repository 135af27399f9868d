// ReadPly on files that claim what they do not hold: the errors the fuzzer's findings (tests/fuzz/
// regressions/fuzz_ply) now get, and a round trip of what the writer writes.

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class PlyIoTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& bytes) {
    const fs::path dir = fs::path(::testing::TempDir()) / "ply_reader_errors_test";
    fs::create_directories(dir);
    const std::string path = (dir / name).string();
    WriteFileAtomic(path, bytes);
    return path;
  }

  // the message ReadPly throws for `bytes`, or "" when it reads them
  std::string ErrorOf(const std::string& bytes) {
    try {
      ReadPly(Write("m.ply", bytes));
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
};

constexpr const char* kColourHeader =
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";

TEST_F(PlyIoTest, ReadsTheColoursAndTrianglesItWrites) {
  const std::string path = Write("w.ply", "");
  WritePlyMesh(path, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const PlyMesh mesh = ReadPly(path);
  ASSERT_EQ(mesh.vertices.size(), 3u);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  const PlyMesh coloured =
      ReadPly(Write("c.ply", std::string(kColourHeader) + "0 0 0 255 0 7\n1 2 3 0 128 0\n"));
  ASSERT_EQ(coloured.colors.size(), 2u);
  EXPECT_EQ(coloured.colors[0].cast<int>(), Eigen::Vector3i(255, 0, 7));
}

TEST_F(PlyIoTest, RefusesAColourOutsideAByte) {
  EXPECT_THAT(ErrorOf(std::string(kColourHeader) + "0 0 0 255 0 0\n1 0 0 0 855 0\n"),
              HasSubstr("m.ply: malformed PLY file: vertex 1 of 2: colour 855 is not in [0, 255]"));
  EXPECT_THAT(ErrorOf(std::string(kColourHeader) + "0 0 0 -1 0 0\n1 0 0 0 0 0\n"),
              HasSubstr("colour -1 is not in [0, 255]"));
}

TEST_F(PlyIoTest, RefusesAnElementCountTheFileCannotHoldBeforeReservingIt) {
  const std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n" +
      std::string(12, '\0');
  EXPECT_THAT(ErrorOf(bytes),
              HasSubstr("m.ply: PLY element 'vertex' claims 100000000000 items, more than the 12 "
                        "bytes after the header can hold"));
}

TEST_F(PlyIoTest, RefusesFaceIndicesAndIdsThatAreNotWholeNumbersInRange) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "property ushort object_id\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_THAT(ErrorOf(header + "3 0 1 1e12 4\n"),
              HasSubstr("index in face 0 of 1: 1e+12 is not a whole number"));
  EXPECT_THAT(ErrorOf(header + "3 0 1 2 70000\n"),
              HasSubstr("object_id of face 0 of 1: 70000 is not a whole number in [0, 65535]"));
  EXPECT_EQ(ErrorOf(header + "3 0 1 2 4\n"), "");
}

}  // namespace
}  // namespace rgbdlab::io
