#pragma once

/// Procedural furniture and fittings, each one merged mesh standing on its origin (z = 0 is the
/// floor), front towards +x. Sizes are full extents along the object's x, y, z [m].

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenes/primitives.hpp"
#include "scenes/scene.hpp"

namespace rgbdlab::scenes {

/// A table: a 3 cm top at height size_m.z() on four 5 cm square legs.
TriangleMesh MakeDesk(const Eigen::Vector3d& size_m, const UvMapping& uv = {});

/// A chair facing +x: seat (at 0.5 x the back height, at most 0.46 m), four legs, and a backrest
/// on the -x edge up to size_m.z().
TriangleMesh MakeChair(const Eigen::Vector3d& size_m, const UvMapping& uv = {});

/// An open shelf unit, open towards +x: back panel at -x, two sides, top, bottom and
/// `shelves` evenly spaced boards in between. @pre shelves >= 0.
TriangleMesh MakeShelf(const Eigen::Vector3d& size_m, int shelves, const UvMapping& uv = {});

/// A door frame around an opening of width size_m.x() and height size_m.z() in a wall of
/// thickness size_m.y(): two jambs and a lintel, 8 cm wide, standing 1 cm proud of both faces.
TriangleMesh MakeDoorFrame(const Eigen::Vector3d& size_m, const UvMapping& uv = {});

/// The green part of a pot plant `height_m` tall: a stem and a deterministic cluster of leafy
/// ellipsoids in its upper 60 %. Put a pot (a cylinder object) under it.
TriangleMesh MakePlant(double height_m, int seed, const UvMapping& uv = {});

/// Parameters of BoxRoom().
struct BoxRoomConfig {
  Eigen::Vector3d size_m{6.0, 4.0, 2.8};  ///< Inner extents along x, y and the height [m].
  double wall_thickness_m = 0.1;          ///< Thickness of walls, floor and ceiling [m].
  bool ceiling = true;                    ///< Whether to close the room with a ceiling.
};

/// A closed room whose inner floor is centred on the world origin at z = 0: floor, ceiling and
/// four walls as static objects with ids first_id, first_id + 1, ..., named
/// "<prefix>_floor", "<prefix>_ceiling", "<prefix>_wall_px" (the wall at +x), "_wall_nx",
/// "_wall_py", "_wall_ny". Walls get a speckled plaster texture, the floor tiles.
std::vector<SceneObject> BoxRoom(const BoxRoomConfig& config,
                                 std::uint16_t first_id,
                                 const std::string& prefix = "room");

}  // namespace rgbdlab::scenes
