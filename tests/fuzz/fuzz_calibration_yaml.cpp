// Fuzz target: a dataset's calibration.yaml (io::DatasetCalibration).

#include <cstddef>
#include <cstdint>
#include <exception>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    rgbdlab::io::DatasetCalibration calibration;
    rgbdlab::ReadConfig(rgbdlab::ParseYaml(rgbdlab::fuzz::Text(data, size), "calibration.yaml"),
                        "calibration.yaml",
                        &calibration);
  } catch (const std::exception&) {
    // a one-line error is the answer to bad input; crashes, leaks and hangs are the findings
  }
  return 0;
}
