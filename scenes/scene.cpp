#include "scenes/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "core/config_io.hpp"
#include "core/io/file_io.hpp"
#include "core/io/ply_io.hpp"
#include "scenes/builders/furniture.hpp"
#include "scenes/builders/humanoid.hpp"
#include "scenes/mesh_io.hpp"
#include "scenes/primitives.hpp"
#include "scenes/textures.hpp"

namespace rgbdlab::scenes {
namespace {

// ---- the YAML format, field by field (scenes/README.md documents it) ----

struct MaterialSpec {
  Eigen::Vector3d color{0.7, 0.7, 0.7};  // diffuse RGB in [0, 1]
  TextureSpec texture;                   // optional: a generator or an image file
  double texture_scale_m = 1.0;          // metres of surface per texture repeat
  bool texture_fit = false;              // stretch the texture once over each face instead

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(color));
    a->Visit(RGBDLAB_NVP(texture));
    a->Visit(RGBDLAB_NVP(texture_scale_m));
    a->Visit(RGBDLAB_NVP(texture_fit));
  }
};

struct PathPointSpec {
  double t_s = 0.0;
  Pose pose = Pose::Identity();

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(t_s));
    a->Visit(RGBDLAB_NVP(pose));
  }
};

struct ObjectSpec {
  int id = 0;
  std::string name;
  std::string type;
  std::vector<double> size_m;  // box [x, y, z], plane [w, h], builders [x, y, z]
  double radius_m = 0.0;       // cylinder, sphere
  double height_m = 0.0;       // cylinder; humanoid and plant (0 = their default)
  int segments = 0;            // cylinder, sphere, humanoid (0 = the type's default)
  std::string file;            // mesh: OBJ or PLY, relative to the scene file
  double scale = 1.0;          // mesh: uniform scale of the file's coordinates
  int shelves = 3;             // shelf: boards between bottom and top
  double stride_deg = 0.0;     // humanoid: walking stance
  int seed = -1;               // plant: leaf layout (-1 = the object id)
  Pose pose = Pose::Identity();
  bool dynamic = false;
  MaterialSpec material;
  std::vector<PathPointSpec> path;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(id));
    a->Visit(RGBDLAB_NVP(name));
    a->Visit(RGBDLAB_NVP(type));
    a->Visit(RGBDLAB_NVP(size_m));
    a->Visit(RGBDLAB_NVP(radius_m));
    a->Visit(RGBDLAB_NVP(height_m));
    a->Visit(RGBDLAB_NVP(segments));
    a->Visit(RGBDLAB_NVP(file));
    a->Visit(RGBDLAB_NVP(scale));
    a->Visit(RGBDLAB_NVP(shelves));
    a->Visit(RGBDLAB_NVP(stride_deg));
    a->Visit(RGBDLAB_NVP(seed));
    a->Visit(RGBDLAB_NVP(pose));
    a->Visit(RGBDLAB_NVP(dynamic));
    a->Visit(RGBDLAB_NVP(material));
    a->Visit(RGBDLAB_NVP(path));
  }
};

struct SceneSpec {
  std::string name;
  Eigen::Vector3d light_dir{0.3, 0.2, -1.0};
  double ambient = 0.35;
  std::vector<ObjectSpec> objects;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(name));
    a->Visit(RGBDLAB_NVP(light_dir));
    a->Visit(RGBDLAB_NVP(ambient));
    a->Visit(RGBDLAB_NVP(objects));
  }
};

// the shape keys each type takes, and the length of its size_m (0: none)
struct TypeInfo {
  const char* type;
  std::vector<std::string> keys;
  int size_length;
};

const std::vector<TypeInfo>& Types() {
  static const std::vector<TypeInfo> types = {
      {"box", {"size_m"}, 3},
      {"plane", {"size_m"}, 2},
      {"cylinder", {"radius_m", "height_m", "segments"}, 0},
      {"sphere", {"radius_m", "segments"}, 0},
      {"mesh", {"file", "scale"}, 0},
      {"humanoid", {"height_m", "stride_deg", "segments"}, 0},
      {"desk", {"size_m"}, 3},
      {"chair", {"size_m"}, 3},
      {"shelf", {"size_m", "shelves"}, 3},
      {"door_frame", {"size_m"}, 3},
      {"plant", {"height_m", "seed"}, 0},
  };
  return types;
}

// the keys every type takes
bool IsCommonKey(const std::string& key) {
  constexpr const char* kCommonKeys[] = {
      "id", "name", "type", "pose", "dynamic", "material", "path"};
  return std::any_of(
      std::begin(kCommonKeys), std::end(kCommonKeys), [&](const char* k) { return key == k; });
}

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// throws "<where>: key '<key>': <what>"
class Checker {
 public:
  explicit Checker(std::string where) : where_(std::move(where)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument(where_ + ": key '" + key + "': " + what);
  }
  void Require(bool ok, const std::string& key, const std::string& what) const {
    if (!ok) Fail(key, what);
  }
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

std::string ObjectKey(size_t i, const std::string& field = "") {
  const std::string base = "objects[" + std::to_string(i) + "]";
  return field.empty() ? base : base + "." + field;
}

bool IsUnitColor(const Eigen::Vector3d& c) {
  return (c.array() >= 0.0).all() && (c.array() <= 1.0).all();
}

// a texture block counts as given when the YAML names one
bool HasTexture(const YAML::Node& object_node) {
  const YAML::Node material = object_node["material"];
  return material.IsMap() && material["texture"].IsDefined() && !material["texture"].IsNull();
}

void CheckObject(const Checker& check, const ObjectSpec& o, const YAML::Node& node, size_t i) {
  check.Require(o.id >= 1 && o.id <= 65535,
                ObjectKey(i, "id"),
                "expected an integer in 1..65535 (0 means 'nothing' in truth/labels), got " +
                    std::to_string(o.id));
  check.Require(!o.name.empty(), ObjectKey(i, "name"), "expected a non-empty name");

  // type and the keys it takes
  const auto& types = Types();
  const auto info =
      std::find_if(types.begin(), types.end(), [&](const TypeInfo& t) { return o.type == t.type; });
  if (info == types.end()) {
    std::vector<std::string> names;
    for (const auto& t : types) names.emplace_back(t.type);
    check.Fail(ObjectKey(i, "type"), "expected one of " + Join(names) + ", got '" + o.type + "'");
  }
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const bool common = IsCommonKey(key);
    const bool own = std::find(info->keys.begin(), info->keys.end(), key) != info->keys.end();
    if (!common && !own) {
      check.Fail(ObjectKey(i, key),
                 "not used by type '" + o.type + "' (its keys: " + Join(info->keys) + ")");
    }
  }

  // shape parameters
  if (info->size_length > 0) {
    check.Require(static_cast<int>(o.size_m.size()) == info->size_length,
                  ObjectKey(i, "size_m"),
                  "expected a list of " + std::to_string(info->size_length) + " numbers");
    for (size_t k = 0; k < o.size_m.size(); ++k) {
      check.Require(o.size_m[k] > 0.0,
                    ObjectKey(i, "size_m[" + std::to_string(k) + "]"),
                    "expected a size > 0 [m]");
    }
  }
  if (o.type == "cylinder" || o.type == "sphere") {
    check.Require(o.radius_m > 0.0, ObjectKey(i, "radius_m"), "expected a radius > 0 [m]");
  }
  if (o.type == "cylinder") {
    check.Require(o.height_m > 0.0, ObjectKey(i, "height_m"), "expected a height > 0 [m]");
  }
  if (o.type == "humanoid" || o.type == "plant") {
    check.Require(o.height_m >= 0.0 && o.height_m <= 3.0,
                  ObjectKey(i, "height_m"),
                  "expected a height in (0, 3] [m]");
  }
  check.Require(o.segments == 0 || (o.segments >= 4 && o.segments <= 256),
                ObjectKey(i, "segments"),
                "expected an integer in 4..256");
  if (o.type == "mesh") {
    check.Require(!o.file.empty(), ObjectKey(i, "file"), "expected an OBJ or PLY file name");
    check.Require(o.scale > 0.0, ObjectKey(i, "scale"), "expected a scale > 0");
  }
  check.Require(o.shelves >= 0 && o.shelves <= 50, ObjectKey(i, "shelves"), "expected 0..50");
  check.Require(o.stride_deg >= 0.0 && o.stride_deg <= 90.0,
                ObjectKey(i, "stride_deg"),
                "expected an angle in [0, 90] [deg]");
  check.Require(o.seed >= -1, ObjectKey(i, "seed"), "expected a seed >= 0");

  // material
  check.Require(IsUnitColor(o.material.color),
                ObjectKey(i, "material.color"),
                "expected RGB values in [0, 1]");
  check.Require(o.material.texture_scale_m > 0.0,
                ObjectKey(i, "material.texture_scale_m"),
                "expected metres per texture repeat > 0");
  if (HasTexture(node)) {
    if (const auto error = o.material.texture.Validate()) {
      check.Fail(ObjectKey(i, "material.texture"), *error);
    }
  }

  // motion
  if (o.dynamic) {
    check.Require(!node["pose"].IsDefined(),
                  ObjectKey(i, "pose"),
                  "a dynamic object takes its poses from 'path'; remove 'pose'");
    check.Require(o.path.size() >= 2,
                  ObjectKey(i, "path"),
                  "a dynamic object needs a path of at least 2 points {t_s, pose}");
    for (size_t k = 1; k < o.path.size(); ++k) {
      check.Require(o.path[k].t_s > o.path[k - 1].t_s,
                    ObjectKey(i, "path[" + std::to_string(k) + "].t_s"),
                    "expected times increasing along the path");
    }
  } else {
    check.Require(o.path.empty(),
                  ObjectKey(i, "path"),
                  "only dynamic objects have a path (add 'dynamic: true')");
  }
}

void CheckSpec(const Checker& check, const SceneSpec& spec, const YAML::Node& root) {
  check.Require(spec.light_dir.norm() > 1e-9, "light_dir", "expected a non-zero direction");
  check.Require(
      spec.ambient >= 0.0 && spec.ambient <= 1.0, "ambient", "expected a value in [0, 1]");
  std::map<int, size_t> index_of_id;
  std::map<std::string, size_t> index_of_name;
  const YAML::Node objects = root["objects"];
  for (size_t i = 0; i < spec.objects.size(); ++i) {
    const ObjectSpec& o = spec.objects[i];
    CheckObject(check, o, objects[i], i);
    if (const auto [it, inserted] = index_of_id.emplace(o.id, i); !inserted) {
      check.Fail(ObjectKey(i, "id"),
                 "duplicate id " + std::to_string(o.id) + " (also " + ObjectKey(it->second) + ")");
    }
    if (const auto [it, inserted] = index_of_name.emplace(o.name, i); !inserted) {
      check.Fail(ObjectKey(i, "name"),
                 "duplicate name '" + o.name + "' (also " + ObjectKey(it->second) + ")");
    }
  }
}

// ---- from the checked spec to the scene ----

std::string Resolve(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() ? p.string()
                         : (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

Eigen::Vector3d Size3(const ObjectSpec& o) {
  return {o.size_m[0], o.size_m[1], o.size_m[2]};
}

TriangleMesh BuildMesh(const Checker& check,
                       const ObjectSpec& o,
                       size_t i,
                       const std::string& base_dir) {
  const UvMapping uv{.scale_m = o.material.texture_scale_m, .fit = o.material.texture_fit};
  if (o.type == "box") return MakeBox(Size3(o), uv);
  if (o.type == "plane") return MakePlane(Eigen::Vector2d(o.size_m[0], o.size_m[1]), uv);
  if (o.type == "cylinder")
    return MakeCylinder(o.radius_m, o.height_m, o.segments ? o.segments : 24, uv);
  if (o.type == "sphere") return MakeSphere(o.radius_m, o.segments ? o.segments : 16, uv);
  if (o.type == "desk") return MakeDesk(Size3(o), uv);
  if (o.type == "chair") return MakeChair(Size3(o), uv);
  if (o.type == "shelf") return MakeShelf(Size3(o), o.shelves, uv);
  if (o.type == "door_frame") return MakeDoorFrame(Size3(o), uv);
  if (o.type == "plant")
    return MakePlant(o.height_m > 0 ? o.height_m : 1.0, o.seed >= 0 ? o.seed : o.id, uv);
  if (o.type == "humanoid") {
    HumanoidConfig config;
    if (o.height_m > 0.0) config.height_m = o.height_m;
    config.stride_deg = o.stride_deg;
    if (o.segments > 0) config.segments = o.segments;
    config.texture_scale_m = o.material.texture_scale_m;
    if (const auto error = config.Validate()) check.Fail(ObjectKey(i), *error);
    return MakeHumanoid(config);
  }
  // mesh: a file relative to the scene
  const std::string path = Resolve(base_dir, o.file);
  if (!std::filesystem::is_regular_file(path)) {
    check.Fail(ObjectKey(i, "file"),
               "mesh file '" + o.file + "' not found (looked for " + path + ")");
  }
  TriangleMesh mesh;
  try {
    mesh = LoadMeshFile(path);
  } catch (const std::exception& e) {
    // add the scene file and key to the mesh reader's message
    check.Fail(ObjectKey(i, "file"), e.what());
  }
  for (Eigen::Vector3f& p : mesh.vertices) p *= static_cast<float>(o.scale);
  return mesh;
}

// generated textures and image files, shared between objects that use the same one
class TextureCache {
 public:
  std::shared_ptr<const RgbImage> Get(const Checker& check,
                                      const TextureSpec& spec,
                                      size_t i,
                                      const std::string& base_dir) {
    std::string key;
    std::string path;
    if (!spec.file.empty()) {
      path = Resolve(base_dir, spec.file);
      key = "file:" + path;
    } else {
      key = SaveYaml(spec);
    }
    if (const auto it = images_.find(key); it != images_.end()) return it->second;
    std::shared_ptr<const RgbImage> image;
    if (spec.file.empty()) {
      image = std::make_shared<const RgbImage>(GenerateTexture(spec));
    } else {
      if (!std::filesystem::is_regular_file(path)) {
        check.Fail(ObjectKey(i, "material.texture.file"),
                   "texture file '" + spec.file + "' not found (looked for " + path + ")");
      }
      try {
        image = std::make_shared<const RgbImage>(LoadTextureImage(path));
      } catch (const std::exception& e) {
        check.Fail(ObjectKey(i, "material.texture.file"), e.what());
      }
    }
    images_.emplace(key, image);
    return image;
  }

 private:
  std::map<std::string, std::shared_ptr<const RgbImage>> images_;
};

Scene BuildScene(const Checker& check,
                 const SceneSpec& spec,
                 const YAML::Node& root,
                 const std::string& base_dir) {
  Scene scene;
  scene.name = spec.name.empty() ? std::filesystem::path(check.where()).stem().string() : spec.name;
  scene.light_dir_world = spec.light_dir;
  scene.ambient = spec.ambient;
  TextureCache textures;
  const YAML::Node objects = root["objects"];
  for (size_t i = 0; i < spec.objects.size(); ++i) {
    const ObjectSpec& o = spec.objects[i];
    SceneObject object;
    object.id = static_cast<std::uint16_t>(o.id);
    object.name = o.name;
    object.dynamic = o.dynamic;
    object.mesh = BuildMesh(check, o, i, base_dir);
    object.material.diffuse_rgb = o.material.color.cast<float>();
    if (HasTexture(objects[i])) {
      check.Require(object.mesh.uvs.size() == object.mesh.vertices.size(),
                    ObjectKey(i, "material.texture"),
                    "the mesh has no texture coordinates (use 'color' only)");
      TextureSpec texture = o.material.texture;
      if (texture.seed < 0) texture.seed = o.id;
      // an explicit material colour tints a texture that leaves its colours unset
      if (objects[i]["material"]["color"].IsDefined() && texture.color_a.x() < 0.0) {
        texture.color_a = o.material.color;
        if (texture.color_b.x() < 0.0) texture.color_b = 0.5 * o.material.color;
      }
      object.material.texture = textures.Get(check, texture, i, base_dir);
    }
    if (o.dynamic) {
      for (const PathPointSpec& p : o.path) {
        object.path.push_back(PathPoint{.t_s = p.t_s, .T_world_object = p.pose});
      }
      object.T_world_object = object.path.front().T_world_object;
    } else {
      object.T_world_object = o.pose;
    }
    scene.objects.push_back(std::move(object));
  }
  return scene;
}

Scene ParseSceneNode(const YAML::Node& root,
                     const std::string& where,
                     const std::string& base_dir) {
  const Checker check(where);
  if (!root.IsMap()) {
    throw std::invalid_argument(where + ": expected a mapping with 'name', 'objects', ...");
  }
  SceneSpec spec;
  YamlReader reader(root, where);
  reader.Read(root, "", &spec);
  CheckSpec(check, spec, root);
  return BuildScene(check, spec, root, base_dir);
}

}  // namespace

Scene LoadScene(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return ParseSceneNode(root, path, parent.empty() ? "." : parent.string());
}

Scene ParseScene(const std::string& yaml_text,
                 const std::string& where,
                 const std::string& base_dir) {
  return ParseSceneNode(ParseYaml(yaml_text, where), where, base_dir);
}

const SceneObject* FindObject(const Scene& scene, std::uint16_t id) {
  for (const SceneObject& object : scene.objects) {
    if (object.id == id) return &object;
  }
  return nullptr;
}

double PathDurationS(const SceneObject& object) {
  if (!object.dynamic || object.path.size() < 2) return 0.0;
  return object.path.back().t_s - object.path.front().t_s;
}

Pose ObjectPoseAt(const SceneObject& object, TimestampNs t_ns) {
  if (!object.dynamic || object.path.empty()) return object.T_world_object;
  const std::vector<PathPoint>& path = object.path;
  if (path.size() == 1) return path.front().T_world_object;

  // wrap time into [first, last)
  const double t0 = path.front().t_s;
  const double period = path.back().t_s - t0;
  double t = std::fmod(NsToSeconds(t_ns) - t0, period);
  if (t < 0.0) t += period;
  t += t0;

  // the segment [a, b] holding t, and the fraction along it
  const auto next = std::upper_bound(
      path.begin(), path.end(), t, [](double value, const PathPoint& p) { return value < p.t_s; });
  if (next == path.end()) return path.back().T_world_object;
  const PathPoint& a = *(next - 1);
  const PathPoint& b = *next;
  const double alpha = (t - a.t_s) / (b.t_s - a.t_s);

  // linear in position, slerp in rotation
  const Eigen::Quaterniond qa(a.T_world_object.linear());
  const Eigen::Quaterniond qb(b.T_world_object.linear());
  Pose T_world_object = Pose::Identity();
  T_world_object.linear() = qa.slerp(alpha, qb).normalized().toRotationMatrix();
  T_world_object.translation() =
      (1.0 - alpha) * a.T_world_object.translation() + alpha * b.T_world_object.translation();
  return T_world_object;
}

TriangleMesh StaticSurfaceWorld(const Scene& scene, std::vector<std::uint16_t>* ids) {
  TriangleMesh world;
  if (ids != nullptr) ids->clear();
  for (const SceneObject& object : scene.objects) {
    if (object.dynamic) continue;
    AppendMesh(&world, object.mesh, object.T_world_object);
    if (ids != nullptr) ids->insert(ids->end(), object.mesh.triangles.size(), object.id);
  }
  return world;
}

void WriteStaticSurfacePly(const Scene& scene, const std::string& path) {
  io::PlyMesh ply;
  for (const SceneObject& object : scene.objects) {
    if (object.dynamic) continue;
    const int base = static_cast<int>(ply.vertices.size());
    const Eigen::Isometry3f T = object.T_world_object.cast<float>();
    const Eigen::Vector3f rgb =
        (object.material.diffuse_rgb * 255.0f).cwiseMax(0.0f).cwiseMin(255.0f);
    const io::PlyColor color(static_cast<std::uint8_t>(std::lround(rgb.x())),
                             static_cast<std::uint8_t>(std::lround(rgb.y())),
                             static_cast<std::uint8_t>(std::lround(rgb.z())));
    for (const Eigen::Vector3f& p : object.mesh.vertices) {
      ply.vertices.push_back(T * p);
      ply.colors.push_back(color);
    }
    for (const Eigen::Vector3i& t : object.mesh.triangles) {
      ply.triangles.push_back(t + Eigen::Vector3i::Constant(base));
      ply.face_ids.push_back(object.id);
    }
  }
  io::WritePlyMesh(path, ply);
}

}  // namespace rgbdlab::scenes
