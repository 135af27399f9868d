#include "core/io/file_io.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace rgbdlab::io {

std::string ReadTextFile(const std::string& path) {
  // a folder opens as a stream that reads nothing, which would pass as an empty file
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error(path + ": is a folder, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

namespace {

void WriteAtomic(const std::string& path, const char* data, size_t size) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out.write(data, static_cast<std::streamsize>(size));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    if (fs::is_directory(target, ec))
      throw std::runtime_error(path + ": is a folder, expected a file");
    throw std::runtime_error(path + ": cannot rename temporary file into place");
  }
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  WriteAtomic(path, bytes.data(), bytes.size());
}

void WriteFileAtomic(const std::string& path, const std::vector<unsigned char>& bytes) {
  WriteAtomic(path, reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

void ReplaceFilesTogether(const std::vector<FileReplacement>& files) {
  namespace fs = std::filesystem;
  const std::string pid = std::to_string(::getpid());
  std::error_code ec;
  for (const FileReplacement& f : files) {
    if (fs::is_directory(f.path, ec))
      throw std::runtime_error(f.path + ": is a folder, expected a file");
  }
  std::vector<std::string> written;  // temporary files beside their place
  std::vector<std::string> aside;    // old files moved aside, by index into `files`; "" if none
  std::vector<bool> placed(files.size(), false);
  auto undo = [&] {
    std::error_code ignored;
    for (size_t i = 0; i < files.size(); ++i) {
      if (placed[i]) fs::remove(files[i].path, ignored);
      if (i < aside.size() && !aside[i].empty()) fs::rename(aside[i], files[i].path, ignored);
    }
    for (const std::string& tmp : written) fs::remove(tmp, ignored);
  };
  try {
    // the new files, beside their places (WriteFileAtomic's own temporary and rename)
    for (const FileReplacement& f : files) {
      const std::string staged = f.path + ".new" + pid;
      if (f.write) {
        written.push_back(staged);
        WriteFileAtomic(staged, f.bytes);
      } else {
        written.push_back("");
      }
    }
    // the old files aside, then the new ones in
    for (const FileReplacement& f : files) {
      std::string old;
      if (fs::exists(f.path, ec)) {
        old = f.path + ".old" + pid;
        fs::rename(f.path, old, ec);
        if (ec)
          throw std::runtime_error(f.path + ": cannot move the old file aside: " + ec.message());
      }
      aside.push_back(old);
    }
    for (size_t i = 0; i < files.size(); ++i) {
      if (!files[i].write) continue;
      fs::rename(written[i], files[i].path, ec);
      if (ec)
        throw std::runtime_error(files[i].path +
                                 ": cannot move the new file into place: " + ec.message());
      written[i].clear();
      placed[i] = true;
    }
  } catch (...) {
    undo();
    throw;
  }
  for (const std::string& old : aside) {
    if (!old.empty()) fs::remove(old, ec);
  }
}

}  // namespace rgbdlab::io
