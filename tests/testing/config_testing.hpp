#pragma once

// Shared checks for the three Config tests of STYLE.md (DefaultsAreValid, RejectsInvalid,
// YamlRoundTrip).

#include <string>

#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::slam::testing {

/// Writes `config` to YAML, reads it back into a default-constructed one, and compares the
/// texts of both (every field is written).
template <typename Config>
::testing::AssertionResult YamlRoundTrips(const Config& config) {
  const std::string text = SaveYaml(config);
  Config loaded;
  ReadConfig(ParseYaml(text, "roundtrip.yaml"), "roundtrip.yaml", &loaded);
  const std::string again = SaveYaml(loaded);
  if (again == text) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "first:\n" << text << "second:\n" << again;
}

/// True when Validate() fails with a message that names `field`.
template <typename Config>
::testing::AssertionResult RejectsNaming(const Config& config, const std::string& field) {
  const auto error = config.Validate();
  if (!error) return ::testing::AssertionFailure() << "accepted an invalid " << field;
  if (error->find(field) == std::string::npos) {
    return ::testing::AssertionFailure() << "message '" << *error << "' does not name " << field;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace rgbdlab::slam::testing
