#pragma once

/// PLY files: binary little-endian writers for point clouds and triangle meshes, and a reader for
/// meshes and clouds in the ascii and binary_little_endian formats.
///
/// Written files use the property names that CloudCompare, Open3D, MeshLab and PCL read:
/// `vertex {float x, y, z; uchar red, green, blue}`, `face {list uchar int vertex_indices;
/// ushort object_id}`. Writes go through a temporary file and a rename (WriteFileAtomic).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rgbdlab::io {

/// An 8-bit RGB colour (red, green, blue).
using PlyColor = Eigen::Matrix<std::uint8_t, 3, 1>;

/// What a PLY file holds: vertices, optional per-vertex colours, optional triangles and optional
/// per-triangle object ids. A point cloud is a PlyMesh without triangles.
struct PlyMesh {
  std::vector<Eigen::Vector3f> vertices;   ///< Vertex positions, in the frame the caller names.
  std::vector<PlyColor> colors;            ///< Empty, or one per vertex.
  std::vector<Eigen::Vector3i> triangles;  ///< Indices into `vertices`, counter-clockwise.
  std::vector<std::uint16_t> face_ids;     ///< Empty, or one per triangle (`object_id`).
  std::vector<float> distances;            ///< Empty, or one per vertex: a `distance`
                                           ///< property (map_error.ply) [m]. Read, not written.
};

/// Writes a point cloud as binary little-endian PLY (`x y z` float, plus `red green blue` uchar
/// when `colors` is not empty).
/// @pre colors is empty or has points.size() entries.
/// @throws std::exception naming the path if the sizes differ or the file cannot be written.
void WritePlyPoints(const std::string& path,
                    const std::vector<Eigen::Vector3f>& points,
                    const std::vector<PlyColor>& colors = {});

/// Same, for double-precision points (converted to float on writing).
void WritePlyPoints(const std::string& path,
                    const std::vector<Eigen::Vector3d>& points,
                    const std::vector<PlyColor>& colors = {});

/// Writes a triangle mesh as binary little-endian PLY (vertex colours and face ids when present).
/// @throws std::exception naming the path if a size is inconsistent, an index is out of range
///         or the file cannot be written.
void WritePlyMesh(const std::string& path, const PlyMesh& mesh);

/// Writes vertices and triangles as binary little-endian PLY.
void WritePlyMesh(const std::string& path,
                  const std::vector<Eigen::Vector3f>& vertices,
                  const std::vector<Eigen::Vector3i>& triangles);

/// Reads a PLY file (ascii or binary_little_endian). Reads `vertex` x y z (any numeric type),
/// red green blue when present, and `face` vertex_indices (or vertex_index) lists with any
/// integer count and index types, triangulating polygons as fans; `object_id` of faces when
/// present. Other elements and properties are skipped.
/// @throws std::exception naming the path on a missing, truncated or malformed file, a
///         big-endian file, or a face index out of range.
PlyMesh ReadPly(const std::string& path);

}  // namespace rgbdlab::io
