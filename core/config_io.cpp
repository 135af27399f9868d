#include "core/config_io.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/io/file_io.hpp"

namespace rgbdlab {

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  throw std::invalid_argument(where_ + ": key '" + key + "': " + what);
}

void YamlReader::RejectUnknownKeys() const {
  if (!node_.IsMap()) return;
  for (const auto& item : node_) {
    const std::string name = item.first.as<std::string>();
    if (std::find(visited_.begin(), visited_.end(), name) == visited_.end()) {
      std::string known;
      for (const auto& v : visited_) known += (known.empty() ? "" : ", ") + v;
      Fail(Join(name), "unknown key (known here: " + known + ")");
    }
  }
}

double YamlReader::ReadDouble(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) Fail(key, "expected a number");
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value)) {
    Fail(key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) Fail(key, "expected a finite number, got '" + node.Scalar() + "'");
  return value;
}

void YamlReader::ReadFixedList(const YAML::Node& node,
                               const std::string& key,
                               double* out,
                               int n) const {
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    Fail(key, "expected a list of " + std::to_string(n) + " numbers");
  }
  for (int i = 0; i < n; ++i) out[i] = ReadDouble(node[i], key + "[" + std::to_string(i) + "]");
}

// a pose is {xyz: [m], rpy_deg: [roll, pitch, yaw]} (R = Rz(yaw) Ry(pitch) Rx(roll)) or
// {xyz: [m], quaternion: [qx, qy, qz, qw]}
void YamlReader::ReadPose(const YAML::Node& node,
                          const std::string& key,
                          Eigen::Isometry3d* pose) const {
  if (!node.IsMap()) Fail(key, "expected a pose {xyz: [x, y, z], rpy_deg: [r, p, y]}");
  Eigen::Vector3d xyz = pose->translation();
  Eigen::Quaterniond q(pose->linear());
  for (const auto& item : node) {
    const std::string name = item.first.as<std::string>();
    if (name == "xyz") {
      ReadFixedList(item.second, key + ".xyz", xyz.data(), 3);
    } else if (name == "rpy_deg") {
      Eigen::Vector3d rpy;
      ReadFixedList(item.second, key + ".rpy_deg", rpy.data(), 3);
      rpy *= std::numbers::pi / 180.0;
      q = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
    } else if (name == "quaternion") {
      Eigen::Vector4d c;
      ReadFixedList(item.second, key + ".quaternion", c.data(), 4);
      if (c.norm() < 1e-9) Fail(key + ".quaternion", "must not be zero");
      q = Eigen::Quaterniond(c[3], c[0], c[1], c[2]).normalized();
    } else {
      Fail(key + "." + name, "unknown key (known here: xyz, rpy_deg, quaternion)");
    }
  }
  pose->setIdentity();
  pose->linear() = q.toRotationMatrix();
  pose->translation() = xyz;
}

namespace config_io_detail {

YAML::Node ShortestFloat(double value) {
  if (std::isnan(value)) return YAML::Node(".nan");
  if (std::isinf(value)) return YAML::Node(value > 0 ? ".inf" : "-.inf");
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return YAML::Node(std::string(text, result.ptr));
}

}  // namespace config_io_detail

YAML::Node YamlWriter::WritePose(const Eigen::Isometry3d& pose) {
  YAML::Node out(YAML::NodeType::Map);
  out["xyz"] = YamlWriter::Write(Eigen::Vector3d(pose.translation()));
  const Eigen::Quaterniond q(pose.linear());
  YAML::Node quat(YAML::NodeType::Sequence);
  for (double c : {q.x(), q.y(), q.z(), q.w()}) quat.push_back(YamlWriter::Write(c));
  quat.SetStyle(YAML::EmitterStyle::Flow);
  out["quaternion"] = quat;
  return out;
}

YAML::Node ParseYaml(const std::string& text, const std::string& where) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where + ": malformed YAML at line " +
                                std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

YAML::Node LoadYamlFile(const std::string& path) {
  return ParseYaml(io::ReadTextFile(path), path);
}

namespace {

// yaml-cpp nodes are shared handles: copy-constructing one aliases the tree, while assigning to
// an existing handle overwrites the value it points at, so each level gets a fresh handle
void SetPath(YAML::Node node,
             const std::vector<std::string>& names,
             size_t i,
             const YAML::Node& value,
             const std::string& assignment) {
  if (i + 1 == names.size()) {
    node[names[i]] = value;
    return;
  }
  if (const YAML::Node child = node[names[i]]; !child.IsDefined() || child.IsNull()) {
    node[names[i]] = YAML::Node(YAML::NodeType::Map);
  }
  YAML::Node next = node[names[i]];
  if (!next.IsMap()) {
    throw std::invalid_argument("--set '" + assignment + "': '" + names[i] + "' is not a mapping");
  }
  SetPath(next, names, i + 1, value, assignment);
}

}  // namespace

void ApplyOverride(YAML::Node* root, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("--set '" + assignment + "': expected key.path=value");
  }
  const std::string key = assignment.substr(0, eq);
  const YAML::Node value = ParseYaml(assignment.substr(eq + 1), "--set " + key);
  std::vector<std::string> names;
  std::stringstream parts(key);
  for (std::string part; std::getline(parts, part, '.');) {
    if (part.empty()) throw std::invalid_argument("--set '" + assignment + "': empty key part");
    names.push_back(part);
  }
  if (!root->IsDefined() || root->IsNull()) *root = YAML::Node(YAML::NodeType::Map);
  SetPath(*root, names, 0, value, assignment);
}

}  // namespace rgbdlab
