// Fuzz target: a 16-bit object-id PNG of a dataset (truth/labels/).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/io/image_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbdlab::fuzz::MemoryFile file(data, size);
    rgbdlab::io::ReadLabelPng(file.path());
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
