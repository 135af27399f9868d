#include "scenes/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"

namespace rgbdlab::scenes {
namespace {

[[noreturn]] void FailLine(const std::string& where, int line, const std::string& what) {
  throw std::runtime_error(where + ": line " + std::to_string(line) + ": " + what);
}

// resolves a 1-based or negative OBJ index against `count` items; -1 if out of range
int ResolveIndex(long index, size_t count) {
  const long n = static_cast<long>(count);
  const long i = index > 0 ? index - 1 : n + index;
  return (index == 0 || i < 0 || i >= n) ? -1 : static_cast<int>(i);
}

bool ParseFloats(std::istringstream* words, int n, float* out) {
  for (int k = 0; k < n; ++k) {
    std::string word;
    if (!(*words >> word)) return false;
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0' || !std::isfinite(v)) return false;
    out[k] = static_cast<float>(v);
  }
  return true;
}

}  // namespace

TriangleMesh ParseObj(const std::string& text, const std::string& where) {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> texcoords;
  // one output vertex per distinct (position, texcoord) pair
  std::map<std::pair<int, int>, int> vertex_of;
  TriangleMesh mesh;
  bool all_have_uvs = true;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword[0] == '#') continue;
    if (keyword == "v") {
      Eigen::Vector3f p;
      if (!ParseFloats(&words, 3, p.data())) FailLine(where, line_number, "expected 'v x y z'");
      positions.push_back(p);
    } else if (keyword == "vt") {
      Eigen::Vector2f t;
      if (!ParseFloats(&words, 2, t.data())) FailLine(where, line_number, "expected 'vt u v'");
      texcoords.push_back(t);
    } else if (keyword == "f") {
      std::vector<int> polygon;
      for (std::string corner; words >> corner;) {
        // corner is v, v/vt, v//vn or v/vt/vn
        const size_t slash = corner.find('/');
        const std::string v_text = corner.substr(0, slash);
        std::string vt_text;
        if (slash != std::string::npos) {
          const size_t slash2 = corner.find('/', slash + 1);
          vt_text = corner.substr(
              slash + 1, slash2 == std::string::npos ? std::string::npos : slash2 - slash - 1);
        }
        char* end = nullptr;
        const long v = std::strtol(v_text.c_str(), &end, 10);
        if (v_text.empty() || *end != '\0') {
          FailLine(where, line_number, "malformed face corner '" + corner + "'");
        }
        const int vi = ResolveIndex(v, positions.size());
        if (vi < 0) FailLine(where, line_number, "vertex index " + v_text + " out of range");
        int ti = -1;
        if (!vt_text.empty()) {
          const long t = std::strtol(vt_text.c_str(), &end, 10);
          if (*end != '\0') FailLine(where, line_number, "malformed face corner '" + corner + "'");
          ti = ResolveIndex(t, texcoords.size());
          if (ti < 0) FailLine(where, line_number, "texture index " + vt_text + " out of range");
        } else {
          all_have_uvs = false;
        }
        const auto [it, inserted] =
            vertex_of.try_emplace({vi, ti}, static_cast<int>(mesh.vertices.size()));
        if (inserted) {
          mesh.vertices.push_back(positions[vi]);
          mesh.uvs.push_back(ti >= 0 ? texcoords[ti] : Eigen::Vector2f::Zero());
        }
        polygon.push_back(it->second);
      }
      if (polygon.size() < 3) FailLine(where, line_number, "a face needs at least 3 vertices");
      for (size_t k = 1; k + 1 < polygon.size(); ++k) {
        mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
      }
    }
    // o, g, s, usemtl, mtllib, vn, l, p ...: not needed for geometry
  }
  if (mesh.triangles.empty()) throw std::runtime_error(where + ": OBJ file has no faces");
  if (!all_have_uvs) mesh.uvs.clear();
  return mesh;
}

TriangleMesh LoadMeshFile(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  if (extension == ".obj") return ParseObj(io::ReadTextFile(path), path);
  if (extension == ".ply") {
    io::PlyMesh ply = io::ReadPly(path);
    if (ply.triangles.empty()) throw std::runtime_error(path + ": PLY file has no faces");
    TriangleMesh mesh;
    mesh.vertices = std::move(ply.vertices);
    mesh.triangles = std::move(ply.triangles);
    return mesh;
  }
  throw std::runtime_error(path + ": unsupported mesh format '" + extension +
                           "' (expected .obj or .ply)");
}

}  // namespace rgbdlab::scenes
