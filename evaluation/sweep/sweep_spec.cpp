#include "evaluation/sweep/sweep_spec.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "core/config_io.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKnownKeys[] = {"name",
                                      "scenarios",
                                      "pipelines",
                                      "matrix",
                                      "seeds",
                                      "set",
                                      "realtime",
                                      "clock",
                                      "clock_model",
                                      "timeout_s"};
constexpr size_t kMaxSlugChars = 72;

[[noreturn]] void Fail(const std::string& where, const std::string& key, const std::string& what) {
  throw std::invalid_argument(where + ": " + key + ": " + what);
}

// a scalar or a list of scalars as YAML flow text, the form ApplyOverride parses back
std::string FlowText(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) {
    YAML::Emitter emitter;
    emitter << YAML::Flow << node;
    return emitter.c_str();
  }
  Fail(where, key, "expected a value or a list of values");
}

// absolute, so that the run commands work from any folder and read well in logs
std::string ResolvePath(const std::string& path, const std::string& base_dir) {
  const fs::path p = path;
  const fs::path resolved = p.is_absolute() || base_dir.empty() ? p : fs::path(base_dir) / p;
  return fs::absolute(resolved).lexically_normal().string();
}

std::vector<std::string> ReadPaths(const YAML::Node& node,
                                   const std::string& where,
                                   const std::string& key,
                                   const std::string& base_dir) {
  if (!node.IsSequence() && !node.IsScalar()) Fail(where, key, "expected a list of paths");
  std::vector<std::string> paths;
  auto add = [&](const YAML::Node& item) {
    if (!item.IsScalar() || item.Scalar().empty()) Fail(where, key, "expected a path");
    paths.push_back(ResolvePath(item.Scalar(), base_dir));
  };
  if (node.IsScalar()) {
    add(node);
  } else {
    for (const auto& item : node) add(item);
  }
  return paths;
}

std::string Sanitize(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    out += keep ? c : '_';
  }
  return out;
}

std::string LeafName(const std::string& key) {
  const size_t dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

// "0007_corridor_3dlm_3dlm_icp_max_linear_mps0.2_s3": readable, and unique through the index
std::string MakeRunId(const SweepPoint& p, int digits) {
  std::string slug =
      fs::path(p.scenario).stem().string() + "_" + fs::path(p.pipeline).stem().string();
  for (const auto& [key, value] : p.params) {
    slug += '_';
    slug += LeafName(key);
    slug += value;
  }
  if (p.seed) slug += "_s" + std::to_string(*p.seed);
  slug = Sanitize(slug);
  if (slug.size() > kMaxSlugChars) slug.resize(kMaxSlugChars);
  char index[32];
  std::snprintf(index, sizeof(index), "%0*d", digits, p.index);
  return std::string(index) + "_" + slug;
}

void AddOverride(const std::string& key, const std::string& value, SweepPoint* point) {
  const auto [target, rest] = ClassifyKey(key);
  switch (target) {
    case OverrideTarget::kPipeline:
      point->pipeline_overrides.push_back(rest + "=" + value);
      break;
    case OverrideTarget::kScenario:
      point->scenario_overrides.push_back(rest + "=" + value);
      break;
    case OverrideTarget::kRealtime: {
      bool on = false;
      if (!YAML::convert<bool>::decode(YAML::Node(value), on)) {
        throw std::invalid_argument("realtime: expected true or false, got '" + value + "'");
      }
      point->realtime = on;
      break;
    }
    case OverrideTarget::kClock:
      point->clock = value;
      break;
    case OverrideTarget::kClockModel:
      point->clock_model = value;
      break;
  }
}

SweepSpec ParseSweepNode(const YAML::Node& root,
                         const std::string& where,
                         const std::string& base_dir);

}  // namespace

std::optional<std::string> SweepSpec::Validate() const {
  if (scenarios.empty()) return "SweepSpec::scenarios must list at least one scenario";
  if (pipelines.empty()) return "SweepSpec::pipelines must list at least one pipeline";
  for (const auto& axis : matrix) {
    if (axis.key.empty()) return "SweepSpec::matrix has an empty key";
    if (axis.values.empty())
      return "SweepSpec::matrix." + axis.key + " must list at least one value";
    for (const auto& v : axis.values) {
      bool on = false;
      if (axis.key == "realtime" && !YAML::convert<bool>::decode(YAML::Node(v), on)) {
        return "SweepSpec::matrix.realtime values must be true or false, got '" + v + "'";
      }
      if (axis.key == "clock" && v != "wall" && v != "modelled") {
        return "SweepSpec::matrix.clock values must be wall or modelled, got '" + v + "'";
      }
    }
    const auto [target, rest] = ClassifyKey(axis.key);
    if (target == OverrideTarget::kScenario && rest == "seed") {
      return "SweepSpec::matrix." + axis.key + ": sweep seeds with `seeds: [...]`, not the matrix";
    }
    if (rest.empty()) {
      return "SweepSpec::matrix." + axis.key + " names no key after its prefix";
    }
  }
  for (const auto& assignment : fixed) {
    const size_t eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      return "SweepSpec::set entry '" + assignment + "' must be key=value";
    }
  }
  if (clock != "wall" && clock != "modelled") {
    return "SweepSpec::clock must be wall or modelled, got '" + clock + "'";
  }
  bool modelled = clock == "modelled";
  bool has_model = !clock_model.empty();
  for (const auto& axis : matrix) {
    for (const auto& v : axis.values)
      modelled = modelled || (axis.key == "clock" && v == "modelled");
    has_model = has_model || axis.key == "clock_model";
  }
  if (modelled && !has_model) return "SweepSpec::clock: modelled needs clock_model";
  if (!(timeout_s > 0.0) || !std::isfinite(timeout_s)) return "SweepSpec::timeout_s must be > 0";
  return std::nullopt;
}

std::pair<OverrideTarget, std::string> ClassifyKey(const std::string& key) {
  if (key.rfind("pipeline.", 0) == 0) return {OverrideTarget::kPipeline, key.substr(9)};
  if (key.rfind("scenario.", 0) == 0) return {OverrideTarget::kScenario, key.substr(9)};
  if (key == "realtime") return {OverrideTarget::kRealtime, key};
  if (key == "clock") return {OverrideTarget::kClock, key};
  if (key == "clock_model") return {OverrideTarget::kClockModel, key};
  return {OverrideTarget::kScenario, key};
}

SweepSpec LoadSweepSpec(const std::string& path) {
  SweepSpec spec = ParseSweepNode(LoadYamlFile(path), path, fs::path(path).parent_path().string());
  if (spec.name.empty()) spec.name = fs::path(path).stem().string();
  spec.source_path = path;
  return spec;
}

SweepSpec ParseSweepSpec(const std::string& text,
                         const std::string& where,
                         const std::string& base_dir) {
  return ParseSweepNode(ParseYaml(text, where), where, base_dir);
}

namespace {

SweepSpec ParseSweepNode(const YAML::Node& root,
                         const std::string& where,
                         const std::string& base_dir) {
  if (!root.IsMap()) Fail(where, "(top level)", "expected a mapping of keys");
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (const char* k : kKnownKeys) known = known || key == k;
    if (!known) {
      Fail(where,
           key,
           "unknown key (expected name, scenarios, pipelines, matrix, seeds, set, realtime, "
           "clock, clock_model, timeout_s)");
    }
  }

  SweepSpec spec;
  if (const auto n = root["name"]) {
    if (!n.IsScalar()) Fail(where, "name", "expected a string");
    spec.name = n.Scalar();
  }
  if (!root["scenarios"]) Fail(where, "scenarios", "missing (a list of scenario files)");
  if (!root["pipelines"]) Fail(where, "pipelines", "missing (a list of pipeline files)");
  spec.scenarios = ReadPaths(root["scenarios"], where, "scenarios", base_dir);
  spec.pipelines = ReadPaths(root["pipelines"], where, "pipelines", base_dir);
  if (const auto m = root["matrix"]) {
    if (!m.IsMap()) Fail(where, "matrix", "expected a mapping of dotted keys to lists of values");
    for (const auto& entry : m) {
      MatrixAxis axis;
      axis.key = entry.first.Scalar();
      const std::string key = "matrix." + axis.key;
      if (!entry.second.IsSequence()) Fail(where, key, "expected a list of values");
      for (const auto& v : entry.second) axis.values.push_back(FlowText(v, where, key));
      if (axis.key == "clock_model") {
        for (auto& v : axis.values) v = ResolvePath(v, base_dir);
      }
      for (const auto& other : spec.matrix) {
        if (other.key == axis.key) Fail(where, key, "listed twice");
      }
      spec.matrix.push_back(std::move(axis));
    }
  }
  if (const auto s = root["seeds"]) {
    if (!s.IsSequence()) Fail(where, "seeds", "expected a list of integers");
    for (const auto& v : s) {
      long long seed = 0;
      if (!v.IsScalar() || !YAML::convert<long long>::decode(v, seed) || seed < 0) {
        Fail(where,
             "seeds",
             "expected non-negative integers, got '" + FlowText(v, where, "seeds") + "'");
      }
      spec.seeds.push_back(seed);
    }
  }
  if (const auto s = root["set"]) {
    if (!s.IsSequence()) Fail(where, "set", "expected a list of key=value strings");
    for (const auto& v : s) {
      if (!v.IsScalar()) Fail(where, "set", "expected key=value strings");
      spec.fixed.push_back(v.Scalar());
    }
  }
  if (const auto r = root["realtime"]) {
    if (!r.IsScalar() || !YAML::convert<bool>::decode(r, spec.realtime)) {
      Fail(where, "realtime", "expected true or false");
    }
  }
  if (const auto c = root["clock"]) {
    if (!c.IsScalar()) Fail(where, "clock", "expected wall or modelled");
    spec.clock = c.Scalar();
  }
  if (const auto c = root["clock_model"]) {
    if (!c.IsScalar() || c.Scalar().empty()) Fail(where, "clock_model", "expected a path");
    spec.clock_model = ResolvePath(c.Scalar(), base_dir);
  }
  if (const auto t = root["timeout_s"]) {
    if (!t.IsScalar() || !YAML::convert<double>::decode(t, spec.timeout_s)) {
      Fail(where, "timeout_s", "expected a number of seconds");
    }
  }
  if (const auto error = spec.Validate()) throw std::invalid_argument(where + ": " + *error);
  return spec;
}

}  // namespace

long long CountPoints(const SweepSpec& spec) {
  long long n = static_cast<long long>(spec.scenarios.size() * spec.pipelines.size());
  for (const auto& axis : spec.matrix) n *= static_cast<long long>(axis.values.size());
  return n * static_cast<long long>(std::max<size_t>(spec.seeds.size(), 1));
}

std::vector<SweepPoint> ExpandSweep(const SweepSpec& spec) {
  if (const auto error = spec.Validate()) throw std::invalid_argument(*error);
  const long long total = CountPoints(spec);
  const int digits = std::max(4, static_cast<int>(std::to_string(total - 1).size()));
  const size_t seed_count = std::max<size_t>(spec.seeds.size(), 1);

  std::vector<SweepPoint> points;
  points.reserve(static_cast<size_t>(total));
  for (const auto& scenario : spec.scenarios) {
    for (const auto& pipeline : spec.pipelines) {
      // the matrix as a mixed-radix counter, last axis fastest
      std::vector<size_t> digit(spec.matrix.size(), 0);
      while (true) {
        for (size_t s = 0; s < seed_count; ++s) {
          SweepPoint p;
          p.index = static_cast<int>(points.size());
          p.scenario = scenario;
          p.pipeline = pipeline;
          p.realtime = spec.realtime;
          p.clock = spec.clock;
          p.clock_model = spec.clock_model;
          p.timeout_s = spec.timeout_s;
          for (const auto& assignment : spec.fixed) {
            const size_t eq = assignment.find('=');
            AddOverride(assignment.substr(0, eq), assignment.substr(eq + 1), &p);
          }
          for (size_t a = 0; a < spec.matrix.size(); ++a) {
            const auto& axis = spec.matrix[a];
            p.params.emplace_back(axis.key, axis.values[digit[a]]);
            AddOverride(axis.key, axis.values[digit[a]], &p);
          }
          if (!spec.seeds.empty()) {
            p.seed = spec.seeds[s];
            p.scenario_overrides.push_back("seed=" + std::to_string(*p.seed));
          }
          p.run_id = MakeRunId(p, digits);
          points.push_back(std::move(p));
        }
        // advance the counter; done when it wraps
        bool wrapped = true;
        for (size_t a = spec.matrix.size(); a-- > 0;) {
          if (++digit[a] < spec.matrix[a].values.size()) {
            wrapped = false;
            break;
          }
          digit[a] = 0;
        }
        if (wrapped) break;
      }
    }
  }
  // the first point of each dataset; the others reuse it
  std::map<std::pair<std::string, std::vector<std::string>>, int> first_of_dataset;
  for (SweepPoint& p : points) {
    const auto [it, first] =
        first_of_dataset.try_emplace({p.scenario, p.scenario_overrides}, p.index);
    if (!first) p.same_dataset_as = it->second;
  }
  return points;
}

std::vector<std::string> RunCommandLine(const SweepPoint& point,
                                        const std::string& program,
                                        const std::string& output_dir,
                                        const std::string& reuse_dataset) {
  std::vector<std::string> argv = {
      program, "run", point.scenario, "-c", point.pipeline, "-o", output_dir};
  if (point.realtime) argv.push_back("--realtime");
  if (point.clock == "modelled") {
    argv.insert(argv.end(), {"--clock", "modelled", "--clock-model", point.clock_model});
  }
  for (const auto& o : point.scenario_overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  for (const auto& o : point.pipeline_overrides) {
    argv.push_back("--pipeline-set");
    argv.push_back(o);
  }
  if (!reuse_dataset.empty()) {
    argv.push_back("--reuse-dataset");
    argv.push_back(reuse_dataset);
  }
  return argv;
}

}  // namespace rgbdlab::eval
