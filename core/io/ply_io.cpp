#include "core/io/ply_io.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {
namespace {

static_assert(std::endian::native == std::endian::little, "the PLY writer assumes little endian");

// scalar types of the PLY format
enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUInt8;  // list only
  PlyType type = PlyType::kFloat32;      // the value, or the list items
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

bool ParseType(const std::string& word, PlyType* type) {
  static const std::pair<const char*, PlyType> kNames[] = {{"char", PlyType::kInt8},
                                                           {"int8", PlyType::kInt8},
                                                           {"uchar", PlyType::kUInt8},
                                                           {"uint8", PlyType::kUInt8},
                                                           {"short", PlyType::kInt16},
                                                           {"int16", PlyType::kInt16},
                                                           {"ushort", PlyType::kUInt16},
                                                           {"uint16", PlyType::kUInt16},
                                                           {"int", PlyType::kInt32},
                                                           {"int32", PlyType::kInt32},
                                                           {"uint", PlyType::kUInt32},
                                                           {"uint32", PlyType::kUInt32},
                                                           {"float", PlyType::kFloat32},
                                                           {"float32", PlyType::kFloat32},
                                                           {"double", PlyType::kFloat64},
                                                           {"float64", PlyType::kFloat64}};
  for (const auto& [name, t] : kNames) {
    if (word == name) {
      *type = t;
      return true;
    }
  }
  return false;
}

size_t TypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUInt8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

// reads values one after another from the body of an ascii or binary little-endian file
class BodyReader {
 public:
  BodyReader(const std::string& path, const std::string& bytes, size_t pos, bool ascii)
      : path_(path), bytes_(bytes), pos_(pos), ascii_(ascii) {}

  double Next(PlyType type, const std::string& what) {
    return ascii_ ? NextAscii(what) : NextBinary(type, what);
  }
  /// Bytes not read yet.
  size_t left() const { return bytes_.size() - pos_; }

 private:
  double NextAscii(const std::string& what) {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    if (pos_ >= bytes_.size()) Fail(path_, "truncated PLY file: ends before " + what);
    const char* begin = bytes_.c_str() + pos_;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin) {
      Fail(path_, "malformed PLY file: expected a number for " + what);
    }
    pos_ += static_cast<size_t>(end - begin);
    return value;
  }

  double NextBinary(PlyType type, const std::string& what) {
    const size_t size = TypeSize(type);
    if (pos_ + size > bytes_.size()) Fail(path_, "truncated PLY file: ends before " + what);
    const char* p = bytes_.data() + pos_;
    pos_ += size;
    switch (type) {
      case PlyType::kInt8:
        return Load<std::int8_t>(p);
      case PlyType::kUInt8:
        return Load<std::uint8_t>(p);
      case PlyType::kInt16:
        return Load<std::int16_t>(p);
      case PlyType::kUInt16:
        return Load<std::uint16_t>(p);
      case PlyType::kInt32:
        return Load<std::int32_t>(p);
      case PlyType::kUInt32:
        return Load<std::uint32_t>(p);
      case PlyType::kFloat32:
        return Load<float>(p);
      case PlyType::kFloat64:
        return Load<double>(p);
    }
    return 0.0;
  }

  template <typename T>
  static double Load(const char* p) {
    T value;
    std::memcpy(&value, p, sizeof(T));
    return static_cast<double>(value);
  }

  const std::string& path_;
  const std::string& bytes_;
  size_t pos_;
  bool ascii_;
};

// refuses an element count that the bytes after the header cannot hold, before anything is
// reserved for it: a row takes at least one byte per value in ascii, each value's size in binary
void CheckElementCount(const std::string& path,
                       const PlyElement& element,
                       size_t bytes_left,
                       bool ascii) {
  size_t row_bytes = 0;
  for (const PlyProperty& p : element.properties) {
    row_bytes += ascii ? 1 : TypeSize(p.is_list ? p.count_type : p.type);
  }
  if (element.count <= bytes_left / std::max<size_t>(row_bytes, 1)) return;
  Fail(path,
       "PLY element '" + element.name + "' claims " + std::to_string(element.count) +
           " items, more than the " + std::to_string(bytes_left) +
           " bytes after the header can hold");
}

// a value of the file that must be a whole number in [lo, hi] (an index, an id), as an int
int WholeNumber(
    const std::string& path, double value, double lo, double hi, const std::string& what) {
  if (!(value >= lo && value <= hi) || value != std::floor(value)) {
    char text[96];
    std::snprintf(text, sizeof(text), "%g is not a whole number in [%g, %g]", value, lo, hi);
    Fail(path, "malformed PLY file: " + what + ": " + text);
  }
  return static_cast<int>(value);
}

// a colour channel of the file, which must lie in [0, 255]
std::uint8_t ColorByte(const std::string& path, double value, const std::string& what) {
  if (!(value >= 0.0 && value <= 255.0)) {
    char text[48];
    std::snprintf(text, sizeof(text), "colour %g is not in [0, 255]", value);
    Fail(path, "malformed PLY file: " + what + ": " + text);
  }
  return static_cast<std::uint8_t>(value);
}

// parses the header; returns the offset of the first body byte
size_t ParseHeader(const std::string& path,
                   const std::string& bytes,
                   bool* ascii,
                   std::vector<PlyElement>* elements) {
  if (bytes.compare(0, 4, "ply\n") != 0 && bytes.compare(0, 5, "ply\r\n") != 0) {
    Fail(path, "not a PLY file (first line must be 'ply')");
  }
  size_t pos = 0;
  bool have_format = false;
  int line_number = 0;
  while (true) {
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) Fail(path, "truncated PLY header: no 'end_header' line");
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string where = "PLY header line " + std::to_string(line_number) + ": ";
    if (keyword == "ply" || keyword == "comment" || keyword == "obj_info" || keyword.empty()) {
      continue;
    }
    if (keyword == "end_header") break;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        *ascii = true;
      } else if (format == "binary_little_endian") {
        *ascii = false;
      } else {
        Fail(path,
             where + "format '" + format + "' is not supported (ascii, binary_little_endian)");
      }
      have_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      long long count = -1;
      words >> element.name >> count;
      if (element.name.empty() || count < 0) Fail(path, where + "expected 'element NAME COUNT'");
      element.count = static_cast<size_t>(count);
      elements->push_back(element);
    } else if (keyword == "property") {
      if (elements->empty()) Fail(path, where + "property before any element");
      PlyProperty property;
      std::string type_word;
      words >> type_word;
      if (type_word == "list") {
        std::string count_word, item_word;
        words >> count_word >> item_word >> property.name;
        property.is_list = true;
        if (!ParseType(count_word, &property.count_type) || !ParseType(item_word, &property.type) ||
            property.name.empty()) {
          Fail(path, where + "expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
        }
      } else {
        words >> property.name;
        if (!ParseType(type_word, &property.type) || property.name.empty()) {
          Fail(path, where + "expected 'property TYPE NAME' with a PLY scalar type");
        }
      }
      elements->back().properties.push_back(property);
    } else {
      Fail(path, where + "unknown keyword '" + keyword + "'");
    }
  }
  if (!have_format) Fail(path, "malformed PLY header: no 'format' line");
  return pos;
}

int FindProperty(const PlyElement& element, const std::string& name) {
  for (size_t i = 0; i < element.properties.size(); ++i) {
    if (element.properties[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void AppendHeaderLine(std::string* out, const std::string& line) {
  out->append(line);
  out->push_back('\n');
}

template <typename T>
void AppendRaw(std::string* out, T value) {
  char buffer[sizeof(T)];
  std::memcpy(buffer, &value, sizeof(T));
  out->append(buffer, sizeof(T));
}

std::string EncodePly(const std::string& path, const PlyMesh& mesh) {
  const bool with_colors = !mesh.colors.empty();
  const bool with_ids = !mesh.face_ids.empty();
  if (with_colors && mesh.colors.size() != mesh.vertices.size()) {
    Fail(path,
         "cannot write PLY: " + std::to_string(mesh.colors.size()) + " colours for " +
             std::to_string(mesh.vertices.size()) + " vertices");
  }
  if (with_ids && mesh.face_ids.size() != mesh.triangles.size()) {
    Fail(path,
         "cannot write PLY: " + std::to_string(mesh.face_ids.size()) + " face ids for " +
             std::to_string(mesh.triangles.size()) + " triangles");
  }
  const auto num_vertices = static_cast<long long>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= num_vertices) {
        Fail(path, "cannot write PLY: triangle index " + std::to_string(t[k]) + " out of range");
      }
    }
  }

  // header
  std::string out;
  AppendHeaderLine(&out, "ply");
  AppendHeaderLine(&out, "format binary_little_endian 1.0");
  AppendHeaderLine(&out, "comment written by rgbdlab");
  AppendHeaderLine(&out, "element vertex " + std::to_string(mesh.vertices.size()));
  AppendHeaderLine(&out, "property float x");
  AppendHeaderLine(&out, "property float y");
  AppendHeaderLine(&out, "property float z");
  if (with_colors) {
    AppendHeaderLine(&out, "property uchar red");
    AppendHeaderLine(&out, "property uchar green");
    AppendHeaderLine(&out, "property uchar blue");
  }
  if (!mesh.triangles.empty()) {
    AppendHeaderLine(&out, "element face " + std::to_string(mesh.triangles.size()));
    AppendHeaderLine(&out, "property list uchar int vertex_indices");
    if (with_ids) AppendHeaderLine(&out, "property ushort object_id");
  }
  AppendHeaderLine(&out, "end_header");

  // body
  const size_t vertex_bytes = 12 + (with_colors ? 3 : 0);
  const size_t face_bytes = 13 + (with_ids ? 2 : 0);
  out.reserve(out.size() + mesh.vertices.size() * vertex_bytes +
              mesh.triangles.size() * face_bytes);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) AppendRaw(&out, mesh.vertices[i][k]);
    if (with_colors) {
      for (int k = 0; k < 3; ++k) AppendRaw(&out, mesh.colors[i][k]);
    }
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    AppendRaw(&out, static_cast<std::uint8_t>(3));
    for (int k = 0; k < 3; ++k) AppendRaw(&out, static_cast<std::int32_t>(mesh.triangles[i][k]));
    if (with_ids) AppendRaw(&out, mesh.face_ids[i]);
  }
  return out;
}

}  // namespace

void WritePlyPoints(const std::string& path,
                    const std::vector<Eigen::Vector3f>& points,
                    const std::vector<PlyColor>& colors) {
  PlyMesh mesh;
  mesh.vertices = points;
  mesh.colors = colors;
  WriteFileAtomic(path, EncodePly(path, mesh));
}

void WritePlyPoints(const std::string& path,
                    const std::vector<Eigen::Vector3d>& points,
                    const std::vector<PlyColor>& colors) {
  PlyMesh mesh;
  mesh.vertices.reserve(points.size());
  for (const Eigen::Vector3d& p : points) mesh.vertices.push_back(p.cast<float>());
  mesh.colors = colors;
  WriteFileAtomic(path, EncodePly(path, mesh));
}

void WritePlyMesh(const std::string& path, const PlyMesh& mesh) {
  WriteFileAtomic(path, EncodePly(path, mesh));
}

void WritePlyMesh(const std::string& path,
                  const std::vector<Eigen::Vector3f>& vertices,
                  const std::vector<Eigen::Vector3i>& triangles) {
  PlyMesh mesh;
  mesh.vertices = vertices;
  mesh.triangles = triangles;
  WriteFileAtomic(path, EncodePly(path, mesh));
}

namespace {

// where an element's properties are, for the elements ReadPly() reads (-1: absent)
struct Layout {
  bool is_vertex = false;
  bool is_face = false;
  int x = -1, y = -1, z = -1, red = -1, green = -1, blue = -1, distance = -1;  // vertex
  int indices = -1, object_id = -1;                                            // face
};

Layout LayoutOf(const std::string& path, const PlyElement& element) {
  Layout l;
  l.is_vertex = element.name == "vertex";
  l.is_face = element.name == "face";
  if (l.is_vertex) {
    l.x = FindProperty(element, "x");
    l.y = FindProperty(element, "y");
    l.z = FindProperty(element, "z");
    if (l.x < 0 || l.y < 0 || l.z < 0) Fail(path, "PLY element 'vertex' lacks x, y or z");
    l.red = FindProperty(element, "red");
    l.green = FindProperty(element, "green");
    l.blue = FindProperty(element, "blue");
    if (l.red < 0 || l.green < 0 || l.blue < 0) l.red = l.green = l.blue = -1;
    l.distance = FindProperty(element, "distance");
    if (l.distance >= 0 && element.properties[l.distance].is_list) l.distance = -1;
  } else if (l.is_face) {
    l.indices = FindProperty(element, "vertex_indices");
    if (l.indices < 0) l.indices = FindProperty(element, "vertex_index");
    if (l.indices < 0 || !element.properties[l.indices].is_list) {
      Fail(path, "PLY element 'face' lacks a 'vertex_indices' list");
    }
    l.object_id = FindProperty(element, "object_id");
    if (l.object_id >= 0 && element.properties[l.object_id].is_list) l.object_id = -1;
  }
  return l;
}

void CheckFaceIndices(const std::string& path, const PlyMesh& mesh) {
  const auto num_vertices = static_cast<int>(mesh.vertices.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const int index = mesh.triangles[i][k];
      if (index < 0 || index >= num_vertices) {
        Fail(path,
             "malformed PLY file: face index " + std::to_string(index) + " out of range (" +
                 std::to_string(num_vertices) + " vertices)");
      }
    }
  }
}

}  // namespace

PlyMesh ReadPly(const std::string& path) {
  const std::string bytes = ReadTextFile(path);
  bool ascii = false;
  std::vector<PlyElement> elements;
  const size_t body = ParseHeader(path, bytes, &ascii, &elements);
  BodyReader reader(path, bytes, body, ascii);

  PlyMesh mesh;
  bool have_vertices = false;
  for (const PlyElement& element : elements) {
    const Layout layout = LayoutOf(path, element);
    const bool is_vertex = layout.is_vertex, is_face = layout.is_face;
    const int ix = layout.x, iy = layout.y, iz = layout.z, ir = layout.red, ig = layout.green,
              ib = layout.blue, idist = layout.distance, indices = layout.indices,
              id = layout.object_id;
    have_vertices = have_vertices || is_vertex;

    if (element.properties.empty()) continue;  // rows without values take no bytes
    CheckElementCount(path, element, reader.left(), ascii);
    if (is_vertex) {
      mesh.vertices.reserve(element.count);
      if (ir >= 0) mesh.colors.reserve(element.count);
    } else if (is_face) {
      mesh.triangles.reserve(element.count);
    }
    std::vector<double> values(element.properties.size(), 0.0);
    std::vector<int> polygon;
    for (size_t row = 0; row < element.count; ++row) {
      const std::string what =
          element.name + " " + std::to_string(row) + " of " + std::to_string(element.count);
      polygon.clear();
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.is_list) {
          values[p] = reader.Next(property.type, what);
          continue;
        }
        const double count = reader.Next(property.count_type, what);
        if (count < 0 || count != std::floor(count) || count > 1e6) {
          Fail(path, "malformed PLY file: bad list length in " + what);
        }
        for (int k = 0; k < static_cast<int>(count); ++k) {
          const double item = reader.Next(property.type, what);
          if (static_cast<int>(p) == indices) {
            polygon.push_back(
                WholeNumber(path, item, -2147483648.0, 2147483647.0, "index in " + what));
          }
        }
      }
      if (is_vertex) {
        mesh.vertices.emplace_back(static_cast<float>(values[ix]),
                                   static_cast<float>(values[iy]),
                                   static_cast<float>(values[iz]));
        if (ir >= 0) {
          mesh.colors.emplace_back(ColorByte(path, values[ir], what),
                                   ColorByte(path, values[ig], what),
                                   ColorByte(path, values[ib], what));
        }
        if (idist >= 0) mesh.distances.push_back(static_cast<float>(values[idist]));
      } else if (is_face) {
        if (polygon.size() < 3) Fail(path, "malformed PLY file: fewer than 3 indices in " + what);
        // triangulate the polygon as a fan around its first vertex
        for (size_t k = 1; k + 1 < polygon.size(); ++k) {
          mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
          if (id >= 0) {
            mesh.face_ids.push_back(static_cast<std::uint16_t>(
                WholeNumber(path, values[id], 0, 65535, "object_id of " + what)));
          }
        }
      }
    }
  }
  if (!have_vertices) Fail(path, "PLY file has no 'vertex' element");
  CheckFaceIndices(path, mesh);
  return mesh;
}

}  // namespace rgbdlab::io
