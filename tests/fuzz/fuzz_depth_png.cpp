// Fuzz target: a 16-bit depth PNG of a dataset (depth/, truth/depth/).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/io/image_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbdlab::fuzz::MemoryFile file(data, size);
    rgbdlab::io::ReadDepthPng(file.path());
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
