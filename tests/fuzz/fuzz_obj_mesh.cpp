// Fuzz target: a Wavefront OBJ mesh that a scene file names.

#include <cstddef>
#include <cstdint>
#include <exception>

#include "scenes/mesh_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rgbdlab::scenes::ParseObj(rgbdlab::fuzz::Text(data, size), "mesh.obj");
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
