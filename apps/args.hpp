#pragma once

/// A small command-line parser shared by the subcommands: positionals, `-o X`, `--flag`,
/// `--key value` and repeated `--set a.b=c`. Errors name the argument at fault.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rgbdlab::apps {

/// One option a subcommand accepts.
struct OptionSpec {
  std::string name;   ///< "--frames", or "-o" with alias "--output".
  std::string alias;  ///< Optional second spelling.
  bool takes_value = true;
  bool repeated = false;  ///< Like --set: every occurrence kept.
  std::string help;       ///< One line for --help.
};

/// Parsed arguments.
struct Args {
  std::vector<std::string> positionals;
  std::map<std::string, std::vector<std::string>> values;  ///< By OptionSpec::name.

  bool Has(const std::string& name) const { return values.count(name) > 0; }
  std::optional<std::string> Get(const std::string& name) const;
  std::vector<std::string> GetAll(const std::string& name) const;
  /// @throws std::invalid_argument naming the option when the value is not a number.
  double GetDouble(const std::string& name, double fallback) const;
  long long GetInt(const std::string& name, long long fallback) const;
  /// A count: a whole number in [min, max]. @throws std::invalid_argument naming the option and
  /// the range for a negative, fractional or too large value ("--preview-frames -1: expected a
  /// whole number from 0 to 1000").
  int GetCount(const std::string& name, int fallback, int min, int max) const;
};

/// Usage text for a subcommand: the synopsis, a description and one line per option.
std::string FormatHelp(const std::string& synopsis,
                       const std::string& description,
                       const std::vector<OptionSpec>& options);

/// Parses `argv` (without the program and subcommand names). Returns std::nullopt when --help or -h
/// was given. @throws std::invalid_argument for an unknown option, a missing value, or a positional
/// count outside [min_positionals, max_positionals].
std::optional<Args> ParseArgs(const std::vector<std::string>& argv,
                              const std::vector<OptionSpec>& options,
                              int min_positionals,
                              int max_positionals);

}  // namespace rgbdlab::apps
