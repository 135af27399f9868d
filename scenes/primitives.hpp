#pragma once

/// Tessellated primitive shapes and mesh helpers.
///
/// Every primitive is centred on its origin, with outward counter-clockwise triangles and one
/// texture coordinate per vertex. Faces have their own vertices (flat shading, no shared seams).
/// Texture coordinates are metres divided by `UvMapping::scale_m`, measured from a corner of
/// each face, so a texture repeats at a physical size; with `UvMapping::fit` they span [0, 1]
/// over each face instead (posters, doors). On vertical faces v points up (+z).

#include <Eigen/Geometry>

#include "scenes/scene.hpp"

namespace rgbdlab::scenes {

/// How texture coordinates are laid out on a primitive.
struct UvMapping {
  double scale_m = 1.0;  ///< Metres of surface per texture repeat [m]. @pre > 0.
  bool fit = false;      ///< If true, stretch the texture once over each face instead.
};

/// A box of the given full extents [m] along x, y, z, centred on the origin; 12 triangles.
TriangleMesh MakeBox(const Eigen::Vector3d& size_m, const UvMapping& uv = {});

/// A rectangle of `size_m` = (width along x, height along y) [m] in the z = 0 plane, centred on
/// the origin, facing +z; 2 triangles.
TriangleMesh MakePlane(const Eigen::Vector2d& size_m, const UvMapping& uv = {});

/// A closed cylinder about z, centred on the origin: `segments` side quads plus two caps.
/// With different radii it is a truncated cone (radius_bottom_m at z = -height/2).
/// @pre radii >= 0 (not both 0), height_m > 0, segments >= 3.
TriangleMesh MakeCylinder(double radius_m, double height_m, int segments, const UvMapping& uv = {});
TriangleMesh MakeFrustum(double radius_bottom_m,
                         double radius_top_m,
                         double height_m,
                         int segments,
                         const UvMapping& uv = {});

/// A UV sphere centred on the origin with `segments` slices and segments / 2 stacks.
/// `scale` stretches it along x, y, z (an ellipsoid). @pre radius_m > 0, segments >= 4.
TriangleMesh MakeSphere(double radius_m,
                        int segments,
                        const UvMapping& uv = {},
                        const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// Appends `part`, moved by T_out_part, to `out`. Texture coordinates stay one per vertex: a
/// mesh without them gets zeros when the other has them.
void AppendMesh(TriangleMesh* out,
                const TriangleMesh& part,
                const Eigen::Isometry3d& T_out_part = Eigen::Isometry3d::Identity());

/// Returns `mesh` with every vertex moved by T_new_old.
TriangleMesh TransformMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& T_new_old);

/// Unit normal of triangle `i` from its counter-clockwise winding (zero if degenerate).
Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, size_t i);

/// Total area of the triangles [m^2].
double SurfaceArea(const TriangleMesh& mesh);

/// Signed enclosed volume [m^3] by the divergence theorem: positive for a closed mesh whose
/// triangles face outward.
double EnclosedVolume(const TriangleMesh& mesh);

/// Axis-aligned bounds of the vertices; (0, 0) for an empty mesh.
Eigen::AlignedBox3d Bounds(const TriangleMesh& mesh);

}  // namespace rgbdlab::scenes
