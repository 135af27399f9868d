#pragma once

/// The scene model: what a scene YAML file describes, tessellated into triangle meshes.
///
/// A scene is a list of objects, each with a unique id (> 0, as written to truth/labels), a name,
/// a triangle mesh in the object's own frame, a material and a pose in the world frame. Dynamic
/// objects (walking people) move along timed paths, kinematically and deterministically.
/// World frame: x forward along the room, y left, z up; metres.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/types.hpp"

namespace rgbdlab::scenes {

/// Triangles in an object's frame [m]. `uvs` is empty or has one texture coordinate per vertex.
///
/// Texture coordinates follow the OBJ convention: u to the right, v up, (0, 0) is the bottom-left
/// corner of the texture image (the last image row) and (1, 1) its top-right corner; values
/// outside [0, 1] repeat the texture (wrap), so that u = 2.5 is u = 0.5.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< Indices into `vertices`, counter-clockwise outward.
  std::vector<Eigen::Vector2f> uvs;        ///< Texture coordinates in [0, 1] or repeating.
};

/// Surface appearance for the RGB camera (diffuse only).
struct Material {
  Eigen::Vector3f diffuse_rgb{0.7f, 0.7f, 0.7f};  ///< Albedo in [0, 1], used without texture.
  std::shared_ptr<const RgbImage> texture;        ///< Optional; sampled at the mesh's uvs.
};

/// One timed waypoint of a dynamic object's path.
struct PathPoint {
  double t_s = 0.0;  ///< Time [s] since simulation start.
  Pose T_world_object = Pose::Identity();
};

/// One object of a scene.
struct SceneObject {
  std::uint16_t id = 0;  ///< Unique, > 0; written to truth/labels.
  std::string name;      ///< Unique human-readable name ("desk", "person_1").
  bool dynamic = false;  ///< True for objects that move (people); false for static surfaces.
  TriangleMesh mesh;     ///< In the object frame.
  Material material;
  Pose T_world_object =
      Pose::Identity();         ///< Pose of a static object; start pose of a dynamic one.
  std::vector<PathPoint> path;  ///< Dynamic only: poses interpolated in time, looping.
};

/// A whole scene.
struct Scene {
  std::string name;
  std::vector<SceneObject> objects;
  /// Direction light travels, in the world frame (normalised on use).
  Eigen::Vector3d light_dir_world{0.3, 0.2, -1.0};
  double ambient = 0.35;  ///< Ambient light fraction in [0, 1].
};

/// Loads a scene YAML file, resolving mesh and texture paths relative to it. The format is
/// described in scenes/README.md.
/// @throws std::exception naming the file and the key for unknown keys, missing files, NaN values,
///         duplicate ids or names and malformed meshes.
Scene LoadScene(const std::string& path);

/// Parses scene YAML text (an inline scene in a test, a scenario's embedded scene). `where` names
/// the source in errors; relative mesh and texture paths resolve against `base_dir`.
/// @throws std::exception as LoadScene().
Scene ParseScene(const std::string& yaml_text,
                 const std::string& where,
                 const std::string& base_dir = ".");

/// The object with this id, or nullptr.
const SceneObject* FindObject(const Scene& scene, std::uint16_t id);

/// Duration of a dynamic object's path [s] (last minus first t_s); 0 for static objects.
double PathDurationS(const SceneObject& object);

/// Pose of `object` at time `t_ns`: its fixed pose when static, else its path interpolated
/// (linear in position, slerp in rotation), looping over the path's duration: time is wrapped
/// into [first t_s, last t_s), so the path repeats with that period (before the first t_s too).
/// A path that should loop smoothly ends with its first pose.
Pose ObjectPoseAt(const SceneObject& object, TimestampNs t_ns);

/// All static triangles of the scene in the world frame, merged into one mesh (for scene.ply and
/// map scoring), with one object id per triangle in `ids`.
/// Texture coordinates are kept (zeros for objects without them) when any object has them.
TriangleMesh StaticSurfaceWorld(const Scene& scene, std::vector<std::uint16_t>* ids = nullptr);

/// Writes StaticSurfaceWorld() as binary PLY (the dataset's scene.ply): vertex colours from the
/// materials' diffuse colours, `object_id` per face.
/// @throws std::exception naming the path if it cannot be written.
void WriteStaticSurfacePly(const Scene& scene, const std::string& path);

}  // namespace rgbdlab::scenes
