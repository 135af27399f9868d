// Fuzz target: a result's frames.csv as `rgbdlab evaluate` reads it.

#include <cstddef>
#include <cstdint>
#include <exception>

#include "evaluation/evaluate/frames_csv.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rgbdlab::eval::ParseFramesCsv(rgbdlab::fuzz::Text(data, size), "frames.csv");
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
