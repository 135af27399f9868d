// Fuzz target: a TUM trajectory file (groundtruth.txt, trajectory.txt, `ate`/`rpe` inputs).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/io/trajectory_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const rgbdlab::fuzz::MemoryFile file(data, size);
    rgbdlab::io::ReadTumTrajectory(file.path());
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
