// Fuzz target: a scenario YAML file as `rgbdlab simulate` and `run` read it (sim::ScenarioConfig).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/config_io.hpp"
#include "sim/scenario.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rgbdlab::sim::ScenarioConfig config;
    rgbdlab::ReadConfig(rgbdlab::ParseYaml(rgbdlab::fuzz::Text(data, size), "scenario.yaml"),
                        "scenario.yaml",
                        &config);
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
