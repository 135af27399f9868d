#include "scenes/primitives.hpp"

#include <cmath>
#include <numbers>

namespace rgbdlab::scenes {
namespace {

// appends one quad with corners c -+ u_half -+ v_half, counter-clockwise seen from u x v
void AddQuad(TriangleMesh* mesh,
             const Eigen::Vector3d& center,
             const Eigen::Vector3d& u_dir,
             const Eigen::Vector3d& v_dir,
             double half_u,
             double half_v,
             const UvMapping& uv) {
  const int base = static_cast<int>(mesh->vertices.size());
  const double su[4] = {-1, 1, 1, -1};
  const double sv[4] = {-1, -1, 1, 1};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = center + su[k] * half_u * u_dir + sv[k] * half_v * v_dir;
    mesh->vertices.push_back(p.cast<float>());
    // coordinates measured from the face's bottom-left corner
    const double a_m = (su[k] + 1.0) * half_u;
    const double b_m = (sv[k] + 1.0) * half_v;
    if (uv.fit) {
      mesh->uvs.emplace_back(static_cast<float>((su[k] + 1.0) * 0.5),
                             static_cast<float>((sv[k] + 1.0) * 0.5));
    } else {
      mesh->uvs.emplace_back(static_cast<float>(a_m / uv.scale_m),
                             static_cast<float>(b_m / uv.scale_m));
    }
  }
  mesh->triangles.emplace_back(base, base + 1, base + 2);
  mesh->triangles.emplace_back(base, base + 2, base + 3);
}

}  // namespace

TriangleMesh MakeBox(const Eigen::Vector3d& size_m, const UvMapping& uv) {
  const Eigen::Vector3d half = 0.5 * size_m;
  TriangleMesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::Vector3d n = sign * Eigen::Vector3d::Unit(axis);
      // v is up on the side faces, +-y on the top and bottom; u = v x n makes u x v = n
      const Eigen::Vector3d v =
          axis == 2 ? Eigen::Vector3d(sign * Eigen::Vector3d::UnitY()) : Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d u = v.cross(n);
      const double half_u = std::abs(u.dot(half));
      const double half_v = std::abs(v.dot(half));
      AddQuad(&mesh, n * half[axis], u, v, half_u, half_v, uv);
    }
  }
  return mesh;
}

TriangleMesh MakePlane(const Eigen::Vector2d& size_m, const UvMapping& uv) {
  TriangleMesh mesh;
  AddQuad(&mesh,
          Eigen::Vector3d::Zero(),
          Eigen::Vector3d::UnitX(),
          Eigen::Vector3d::UnitY(),
          0.5 * size_m.x(),
          0.5 * size_m.y(),
          uv);
  return mesh;
}

TriangleMesh MakeFrustum(double radius_bottom_m,
                         double radius_top_m,
                         double height_m,
                         int segments,
                         const UvMapping& uv) {
  TriangleMesh mesh;
  const double z0 = -0.5 * height_m;
  const double z1 = 0.5 * height_m;
  const double r_mean = 0.5 * (radius_bottom_m + radius_top_m);
  const double circumference_m = 2.0 * std::numbers::pi * r_mean;
  // side: segments + 1 columns so that the seam has its own texture coordinates
  for (int i = 0; i <= segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const double c = std::cos(a), s = std::sin(a);
    const float u = uv.fit ? static_cast<float>(static_cast<double>(i) / segments)
                           : static_cast<float>(circumference_m * i / segments / uv.scale_m);
    const float v_top = uv.fit ? 1.0f : static_cast<float>(height_m / uv.scale_m);
    mesh.vertices.emplace_back(static_cast<float>(radius_bottom_m * c),
                               static_cast<float>(radius_bottom_m * s),
                               static_cast<float>(z0));
    mesh.uvs.emplace_back(u, 0.0f);
    mesh.vertices.emplace_back(static_cast<float>(radius_top_m * c),
                               static_cast<float>(radius_top_m * s),
                               static_cast<float>(z1));
    mesh.uvs.emplace_back(u, v_top);
  }
  for (int i = 0; i < segments; ++i) {
    const int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    if (radius_bottom_m > 0.0) mesh.triangles.emplace_back(b0, b1, t1);
    if (radius_top_m > 0.0) mesh.triangles.emplace_back(b0, t1, t0);
  }
  // caps: fans around their centres
  for (const double z : {z0, z1}) {
    const double r = z > 0 ? radius_top_m : radius_bottom_m;
    if (r <= 0.0) continue;
    const int center = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.0f, 0.0f, static_cast<float>(z));
    mesh.uvs.emplace_back(uv.fit ? Eigen::Vector2f(0.5f, 0.5f)
                                 : Eigen::Vector2f(static_cast<float>(r / uv.scale_m),
                                                   static_cast<float>(r / uv.scale_m)));
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      const double c = std::cos(a), s = std::sin(a);
      mesh.vertices.emplace_back(
          static_cast<float>(r * c), static_cast<float>(r * s), static_cast<float>(z));
      mesh.uvs.emplace_back(uv.fit ? Eigen::Vector2f(static_cast<float>(0.5 + 0.5 * c),
                                                     static_cast<float>(0.5 + 0.5 * s))
                                   : Eigen::Vector2f(static_cast<float>((r + r * c) / uv.scale_m),
                                                     static_cast<float>((r + r * s) / uv.scale_m)));
    }
    for (int i = 0; i < segments; ++i) {
      const int a = center + 1 + i;
      const int b = center + 1 + (i + 1) % segments;
      if (z > 0) {
        mesh.triangles.emplace_back(center, a, b);
      } else {
        mesh.triangles.emplace_back(center, b, a);
      }
    }
  }
  return mesh;
}

TriangleMesh MakeCylinder(double radius_m, double height_m, int segments, const UvMapping& uv) {
  return MakeFrustum(radius_m, radius_m, height_m, segments, uv);
}

TriangleMesh MakeSphere(double radius_m,
                        int segments,
                        const UvMapping& uv,
                        const Eigen::Vector3d& scale) {
  TriangleMesh mesh;
  const int slices = segments;
  const int stacks = std::max(2, segments / 2);
  for (int j = 0; j <= stacks; ++j) {
    // polar angle from the south pole
    const double theta = std::numbers::pi * j / stacks;
    for (int i = 0; i <= slices; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / slices;
      const Eigen::Vector3d p(radius_m * std::sin(theta) * std::cos(phi),
                              radius_m * std::sin(theta) * std::sin(phi),
                              -radius_m * std::cos(theta));
      mesh.vertices.push_back(p.cwiseProduct(scale).cast<float>());
      if (uv.fit) {
        mesh.uvs.emplace_back(static_cast<float>(static_cast<double>(i) / slices),
                              static_cast<float>(static_cast<double>(j) / stacks));
      } else {
        mesh.uvs.emplace_back(static_cast<float>(phi * radius_m / uv.scale_m),
                              static_cast<float>(theta * radius_m / uv.scale_m));
      }
    }
  }
  const auto index = [&](int j, int i) {
    return j * (slices + 1) + i;
  };
  for (int j = 0; j < stacks; ++j) {
    for (int i = 0; i < slices; ++i) {
      // skip the triangle that collapses at each pole
      if (j > 0) mesh.triangles.emplace_back(index(j, i), index(j, i + 1), index(j + 1, i + 1));
      if (j + 1 < stacks) {
        mesh.triangles.emplace_back(index(j, i), index(j + 1, i + 1), index(j + 1, i));
      }
    }
  }
  return mesh;
}

void AppendMesh(TriangleMesh* out, const TriangleMesh& part, const Eigen::Isometry3d& T_out_part) {
  const int base = static_cast<int>(out->vertices.size());
  const bool out_has_uvs = !out->uvs.empty() || out->vertices.empty();
  const bool part_has_uvs = !part.uvs.empty() || part.vertices.empty();
  const bool keep_uvs = !(out->uvs.empty() && part.uvs.empty());
  if (keep_uvs && !out_has_uvs) out->uvs.assign(out->vertices.size(), Eigen::Vector2f::Zero());
  const Eigen::Isometry3f T = T_out_part.cast<float>();
  for (const Eigen::Vector3f& p : part.vertices) out->vertices.push_back(T * p);
  if (keep_uvs) {
    if (part_has_uvs) {
      out->uvs.insert(out->uvs.end(), part.uvs.begin(), part.uvs.end());
    } else {
      out->uvs.resize(out->vertices.size(), Eigen::Vector2f::Zero());
    }
  }
  for (const Eigen::Vector3i& t : part.triangles) {
    out->triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
}

TriangleMesh TransformMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& T_new_old) {
  TriangleMesh out;
  AppendMesh(&out, mesh, T_new_old);
  return out;
}

Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, size_t i) {
  const Eigen::Vector3i& t = mesh.triangles[i];
  const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
  const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
  const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double norm = n.norm();
  return norm > 0.0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero();
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

double EnclosedVolume(const TriangleMesh& mesh) {
  // sum of signed tetrahedra against the origin
  double volume = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

Eigen::AlignedBox3d Bounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : mesh.vertices) box.extend(p.cast<double>());
  if (box.isEmpty()) box = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  return box;
}

}  // namespace rgbdlab::scenes
