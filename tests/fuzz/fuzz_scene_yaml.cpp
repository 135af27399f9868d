// Fuzz target: a scene YAML file (scenes/README.md), meshes and textures resolved against scenes/.

#include <cstddef>
#include <cstdint>
#include <exception>

#include "scenes/scene.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rgbdlab::scenes::ParseScene(
        rgbdlab::fuzz::Text(data, size), "scene.yaml", rgbdlab::fuzz::SourceDir() + "/scenes");
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
