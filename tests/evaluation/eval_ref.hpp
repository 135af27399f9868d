#pragma once

// Locates shared/eval_ref (reference trajectories and expected.json), which lives beside the
// repository as <repo root>/../shared/eval_ref; tests run with the repository root as working dir.

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace rgbdlab::eval::testing {

/// Returns the eval_ref folder, or an empty string when it is absent.
inline std::string EvalRefDir() {
  const std::filesystem::path dir = std::filesystem::current_path() / ".." / "shared" / "eval_ref";
  if (std::filesystem::exists(dir / "expected.json")) return dir.lexically_normal().string();
  return "";
}

/// Succeeds when `actual` rounds to `printed` at `decimals` decimals: it is within half a unit of
/// the last printed digit (plus a hair for the binary representation of `printed`).
inline ::testing::AssertionResult MatchesPrinted(double actual, double printed, int decimals) {
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  if (std::abs(actual - printed) <= half_unit * (1.0 + 1e-9)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << actual << " does not print as " << printed << " with " << decimals << " decimals";
}

}  // namespace rgbdlab::eval::testing

/// Skips the test when shared/eval_ref is absent and binds `dir` to it otherwise.
#define RGBDLAB_REQUIRE_EVAL_REF(dir)                                                   \
  const std::string dir = ::rgbdlab::eval::testing::EvalRefDir();                       \
  if (dir.empty()) {                                                                    \
    GTEST_SKIP() << "../shared/eval_ref not found beside the repository; skipping the " \
                    "reference check";                                                  \
  }
