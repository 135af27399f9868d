#include "apps/args.hpp"

#include <stdexcept>

namespace rgbdlab::apps {

std::optional<std::string> Args::Get(const std::string& name) const {
  const auto it = values.find(name);
  if (it == values.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::GetAll(const std::string& name) const {
  const auto it = values.find(name);
  return it == values.end() ? std::vector<std::string>{} : it->second;
}

double Args::GetDouble(const std::string& name, double fallback) const {
  const auto text = Get(name);
  if (!text) return fallback;
  try {
    size_t used = 0;
    const double value = std::stod(*text, &used);
    if (used == text->size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(name + " '" + *text + "': expected a number");
}

long long Args::GetInt(const std::string& name, long long fallback) const {
  const auto text = Get(name);
  if (!text) return fallback;
  try {
    size_t used = 0;
    const long long value = std::stoll(*text, &used);
    if (used == text->size()) return value;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(name + " '" + *text + "': expected an integer");
}

int Args::GetCount(const std::string& name, int fallback, int min, int max) const {
  const auto text = Get(name);
  if (!text) return fallback;
  try {
    size_t used = 0;
    const long long value = std::stoll(*text, &used);
    if (used == text->size() && value >= min && value <= max) return static_cast<int>(value);
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(name + " " + *text + ": expected a whole number from " +
                              std::to_string(min) + " to " + std::to_string(max));
}

std::string FormatHelp(const std::string& synopsis,
                       const std::string& description,
                       const std::vector<OptionSpec>& options) {
  std::string out = "usage: " + synopsis + "\n\n" + description + "\n";
  if (!options.empty()) out += "\noptions:\n";
  for (const auto& o : options) {
    std::string left = "  " + o.name + (o.alias.empty() ? "" : ", " + o.alias);
    if (o.takes_value) left += " VALUE";
    if (left.size() < 28) left.resize(28, ' ');
    out += left + " " + o.help + "\n";
  }
  out += "  -h, --help                 show this help\n";
  return out;
}

std::optional<Args> ParseArgs(const std::vector<std::string>& argv,
                              const std::vector<OptionSpec>& options,
                              int min_positionals,
                              int max_positionals) {
  Args args;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "-h" || a == "--help") return std::nullopt;
    if (a.size() > 1 && a[0] == '-' &&
        !(a.size() > 1 && std::isdigit(static_cast<unsigned char>(a[1])))) {
      std::string name = a;
      std::optional<std::string> inline_value;
      if (const size_t eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
        name = a.substr(0, eq);
        inline_value = a.substr(eq + 1);
      }
      const OptionSpec* spec = nullptr;
      for (const auto& o : options) {
        if (o.name == name || (!o.alias.empty() && o.alias == name)) spec = &o;
      }
      if (spec == nullptr)
        throw std::invalid_argument("unknown option '" + name + "' (see --help)");
      if (!spec->takes_value) {
        args.values[spec->name].push_back("true");
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw std::invalid_argument("option " + name + " needs a value");
        inline_value = argv[++i];
      }
      auto& slot = args.values[spec->name];
      if (!spec->repeated) slot.clear();
      slot.push_back(*inline_value);
    } else {
      args.positionals.push_back(a);
    }
  }
  const int n = static_cast<int>(args.positionals.size());
  if (n < min_positionals || n > max_positionals) {
    throw std::invalid_argument(
        "expected " +
        (min_positionals == max_positionals
             ? std::to_string(min_positionals)
             : std::to_string(min_positionals) + " to " + std::to_string(max_positionals)) +
        " positional arguments, got " + std::to_string(n) + " (see --help)");
  }
  return args;
}

}  // namespace rgbdlab::apps
