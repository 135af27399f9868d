#pragma once

#include <string>
#include <vector>

namespace rgbdlab::io {

/// Reads a whole file. @throws std::exception naming the path if it cannot be read.
std::string ReadTextFile(const std::string& path);

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a crash
/// never leaves a half-written file. Creates missing parent folders.
/// @throws std::exception naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& bytes);
void WriteFileAtomic(const std::string& path, const std::vector<unsigned char>& bytes);

}  // namespace rgbdlab::io
