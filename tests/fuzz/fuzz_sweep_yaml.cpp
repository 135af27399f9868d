// Fuzz target: a sweep YAML file and its expansion into points, as `rgbdlab sweep` reads it.

#include <cstddef>
#include <cstdint>
#include <exception>

#include "evaluation/sweep/sweep_spec.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto spec =
        rgbdlab::eval::ParseSweepSpec(rgbdlab::fuzz::Text(data, size),
                                      "sweep.yaml",
                                      rgbdlab::fuzz::SourceDir() + "/evaluation/studies");
    // the expansion that `rgbdlab sweep` makes of it (a study of a few thousand points at most)
    if (rgbdlab::eval::CountPoints(spec) <= 4096) rgbdlab::eval::ExpandSweep(spec);
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
