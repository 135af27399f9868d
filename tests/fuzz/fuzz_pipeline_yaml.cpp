// Fuzz target: a pipeline YAML file as `rgbdlab slam -c` reads it (slam::PipelineConfig).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/config_io.hpp"
#include "slam/pipeline/pipeline.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rgbdlab::slam::PipelineConfig config;
    rgbdlab::ReadConfig(rgbdlab::ParseYaml(rgbdlab::fuzz::Text(data, size), "pipeline.yaml"),
                        "pipeline.yaml",
                        &config);
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
