#pragma once

/// Triangle meshes from files: Wavefront OBJ (v, vt, f) and PLY (core/io/ply_io).

#include <string>

#include "scenes/scene.hpp"

namespace rgbdlab::scenes {

/// Loads a mesh by its extension (.obj or .ply, case-insensitive). OBJ faces may be
/// `f v`, `f v/vt`, `f v//vn` or `f v/vt/vn`, with negative (relative) indices; polygons are
/// triangulated as fans. Texture coordinates are kept when every face vertex has one (OBJ) and
/// dropped otherwise; materials, normals, groups and other statements are ignored.
/// @throws std::exception naming the path (and the line for OBJ) if the file is missing,
///         malformed, has an index out of range or holds no triangles.
TriangleMesh LoadMeshFile(const std::string& path);

/// Parses OBJ text; `where` names the source in error messages.
TriangleMesh ParseObj(const std::string& text, const std::string& where);

}  // namespace rgbdlab::scenes
