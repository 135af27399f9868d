// Fuzz target: a dataset's rgb.txt or depth.txt ("timestamp filename" lines).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/io/dataset.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbdlab::fuzz::MemoryFile file(data, size);
    rgbdlab::io::ReadImageList(file.path());
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
