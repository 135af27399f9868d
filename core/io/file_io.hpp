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

/// One file of ReplaceFilesTogether(): `bytes` written to `path`, or with `write` false, a file
/// left at `path` removed.
struct FileReplacement {
  std::string path;
  std::string bytes;
  bool write = true;
};

/// Replaces several files all or nothing: every new file is written beside its place first, then
/// the old ones move aside, the new ones move in, and the old ones go. When any step fails the
/// files written so far are removed and the old ones put back, so either every file changes or
/// none does. @throws std::exception naming the path at fault (a folder where a file is expected,
/// a folder that cannot be written).
void ReplaceFilesTogether(const std::vector<FileReplacement>& files);

}  // namespace rgbdlab::io
