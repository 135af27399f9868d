#pragma once

/// YAML serialisation of Config structs (the Drake `Serialize(Archive*)` pattern).
///
/// A Config declares its fields once:
///   template <typename Archive> void Serialize(Archive* a) {
///     a->Visit(RGBDLAB_NVP(min_range_m));
///     a->Visit(RGBDLAB_NVP(noise));   // a nested Config
///   }
/// and gets `LoadYaml`, `SaveYaml` and dotted `--set a.b.c=value` overrides for free. Unknown keys,
/// wrong types and non-finite numbers are errors that name the file and the dotted key.

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "core/nvp.hpp"

namespace rgbdlab {

class YamlReader;

namespace config_io_detail {

template <typename T, typename = void>
struct HasSerialize : std::false_type {};
template <typename T>
struct HasSerialize<
    T,
    std::void_t<decltype(std::declval<T&>().Serialize(static_cast<YamlReader*>(nullptr)))>>
    : std::true_type {};
template <typename T>
struct IsVector : std::false_type {};
template <typename T, typename A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <typename T>
struct IsEigenVector : std::false_type {};
template <typename S, int N>
struct IsEigenVector<Eigen::Matrix<S, N, 1>> : std::true_type {};

/// A YAML scalar of `value` in its shortest form that reads back as the same double
/// (std::to_chars): 594.21, not 594.21000000000004; .inf, -.inf and .nan for the others.
YAML::Node ShortestFloat(double value);

}  // namespace config_io_detail

/// Reads a struct from a YAML node. Keys absent from the node keep their defaults; keys that the
/// struct does not declare are errors.
class YamlReader {
 public:
  /// `where` names the source (a file path) for error messages; `key` is the dotted key prefix.
  YamlReader(YAML::Node node, std::string where, std::string key = "")
      : node_(std::move(node)), where_(std::move(where)), key_(std::move(key)) {}

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    visited_.emplace_back(nv.name);
    if (!node_.IsMap()) return;
    const YAML::Node child = node_[nv.name];
    if (!child.IsDefined() || child.IsNull()) return;
    Read(child, Join(nv.name), nv.value);
  }

  /// Reads `value` from `node` as the value of the dotted `key`.
  template <typename T>
  void Read(const YAML::Node& node, const std::string& key, T* value) {
    using config_io_detail::HasSerialize;
    using config_io_detail::IsEigenVector;
    using config_io_detail::IsVector;
    if constexpr (HasSerialize<T>::value) {
      if (!node.IsMap()) Fail(key, "expected a mapping of keys");
      YamlReader nested(node, where_, key);
      value->Serialize(&nested);
      nested.RejectUnknownKeys();
    } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      ReadPose(node, key, value);
    } else if constexpr (IsEigenVector<T>::value) {
      ReadFixedList(node, key, value->data(), static_cast<int>(value->size()));
    } else if constexpr (IsVector<T>::value) {
      if (!node.IsSequence()) Fail(key, "expected a list");
      value->clear();
      value->resize(node.size());
      for (size_t i = 0; i < node.size(); ++i) {
        Read(node[i], key + "[" + std::to_string(i) + "]", &(*value)[i]);
      }
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!node.IsScalar()) Fail(key, "expected a string");
      *value = node.Scalar();
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!node.IsScalar() || !YAML::convert<bool>::decode(node, *value)) {
        Fail(key, "expected true or false");
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      *value = static_cast<T>(ReadDouble(node, key));
    } else if constexpr (std::is_integral_v<T>) {
      ReadInteger(node, key, value);
    } else {
      static_assert(sizeof(T) == 0, "YamlReader: unsupported field type");
    }
  }

  /// Throws if the node holds a key that no Visit() asked for.
  void RejectUnknownKeys() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  std::string Join(const std::string& name) const {
    return key_.empty() ? name : key_ + "." + name;
  }
  double ReadDouble(const YAML::Node& node, const std::string& key) const;
  void ReadFixedList(const YAML::Node& node, const std::string& key, double* out, int n) const;
  void ReadPose(const YAML::Node& node, const std::string& key, Eigen::Isometry3d* pose) const;
  template <typename T>
  void ReadInteger(const YAML::Node& node, const std::string& key, T* value) const {
    const double d = ReadDouble(node, key);
    if (d != std::floor(d) || d < static_cast<double>(std::numeric_limits<T>::lowest()) ||
        d > static_cast<double>(std::numeric_limits<T>::max())) {
      Fail(key, "expected an integer in range, got '" + node.Scalar() + "'");
    }
    *value = static_cast<T>(d);
  }

  YAML::Node node_;
  std::string where_;
  std::string key_;
  std::vector<std::string> visited_;
};

/// Writes a struct into a YAML node, every field included.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Node* node) : node_(node) {}

  template <typename T>
  void Visit(const NameValue<T>& nv) {
    (*node_)[nv.name] = Write(*nv.value);
  }

  template <typename T>
  static YAML::Node Write(const T& value) {
    using config_io_detail::HasSerialize;
    using config_io_detail::IsEigenVector;
    using config_io_detail::IsVector;
    YAML::Node out;
    if constexpr (HasSerialize<T>::value) {
      out = YAML::Node(YAML::NodeType::Map);
      YamlWriter nested(&out);
      const_cast<T&>(value).Serialize(&nested);
    } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      out = WritePose(value);
    } else if constexpr (IsEigenVector<T>::value) {
      out = YAML::Node(YAML::NodeType::Sequence);
      for (int i = 0; i < value.size(); ++i) out.push_back(Write(value[i]));
      out.SetStyle(YAML::EmitterStyle::Flow);
    } else if constexpr (IsVector<T>::value) {
      out = YAML::Node(YAML::NodeType::Sequence);
      for (const auto& item : value) out.push_back(Write(item));
      if constexpr (std::is_arithmetic_v<typename T::value_type>) {
        out.SetStyle(YAML::EmitterStyle::Flow);
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      out = config_io_detail::ShortestFloat(static_cast<double>(value));
    } else {
      out = value;
    }
    return out;
  }

 private:
  static YAML::Node WritePose(const Eigen::Isometry3d& pose);
  YAML::Node* node_;
};

/// Parses YAML text; `where` names the source for errors. @throws std::exception on bad syntax.
YAML::Node ParseYaml(const std::string& text, const std::string& where);
/// Reads a YAML file. @throws std::exception naming the path if it is missing or malformed.
YAML::Node LoadYamlFile(const std::string& path);

/// Applies one `a.b.c=value` override to a YAML tree; `value` is parsed as YAML.
/// @throws std::exception if the text has no '=' or an empty key.
void ApplyOverride(YAML::Node* root, const std::string& assignment);

/// Fills `config` from a YAML node, then calls Validate(). Errors name `where` and the key.
template <typename T>
void ReadConfig(const YAML::Node& node, const std::string& where, T* config) {
  YamlReader reader(node, where);
  reader.Read(node, "", config);
  if (const auto error = config->Validate()) {
    throw std::invalid_argument(where + ": " + *error);
  }
}

/// Loads a Config from a YAML file with optional `key=value` overrides applied first.
template <typename T>
T LoadYaml(const std::string& path, const std::vector<std::string>& overrides = {}) {
  YAML::Node root = LoadYamlFile(path);
  for (const auto& assignment : overrides) ApplyOverride(&root, assignment);
  T config;
  ReadConfig(root, path, &config);
  return config;
}

/// Returns the YAML text of a Config with every field filled in.
template <typename T>
std::string SaveYaml(const T& config) {
  YAML::Emitter emitter;
  emitter << YamlWriter::Write(config);
  return std::string(emitter.c_str()) + "\n";
}

}  // namespace rgbdlab
