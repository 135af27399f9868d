#pragma once

/// Runs the real `rgbdlab` binary from an end-to-end test. The test target defines
/// RGBDLAB_BINARY as the binary's path ("$<TARGET_FILE:rgbdlab>") and depends on it.

#include <array>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace rgbdlab::test {

/// What a command printed and how it ended.
struct CommandResult {
  int exit_code = 0;
  std::string output;  ///< stdout and stderr together.
};

/// Runs a shell command line (stdout and stderr together) and waits for it.
inline CommandResult RunShell(const std::string& line) {
  const std::string command = line + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// Runs `rgbdlab ARGS` through the shell and waits for it.
inline CommandResult RunRgbdlab(const std::string& args) {
  return RunShell(std::string(RGBDLAB_BINARY) + " " + args);
}

}  // namespace rgbdlab::test
