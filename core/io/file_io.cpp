#include "core/io/file_io.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace rgbdlab::io {

std::string ReadTextFile(const std::string& path) {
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

}  // namespace rgbdlab::io
