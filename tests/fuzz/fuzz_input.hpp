#pragma once

/// What the fuzz targets share: the bytes of one input as a file that the readers can open by
/// path (a memfd, so no disk is touched), and the folder of the checkout for the relative paths
/// in scene and sweep files.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <sys/mman.h>
#include <unistd.h>

namespace rgbdlab::fuzz {

/// The checkout's root, where the readers resolve the shipped files' relative paths.
inline std::string SourceDir() {
  return RGBDLAB_SOURCE_DIR;
}

/// An anonymous in-memory file holding `size` bytes, opened by path() as any file is.
class MemoryFile {
 public:
  MemoryFile(const std::uint8_t* data, std::size_t size) {
    fd_ = ::memfd_create("rgbdlab_fuzz", MFD_CLOEXEC);
    if (fd_ < 0) throw std::logic_error("memfd_create failed");  // not caught: a harness fault
    for (std::size_t done = 0; done < size;) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n <= 0) throw std::logic_error("memfd write failed");
      done += static_cast<std::size_t>(n);
    }
  }
  ~MemoryFile() { ::close(fd_); }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  /// /proc/self/fd/N: a path that opens the bytes.
  std::string path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_ = -1;
};

/// The input as text.
inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace rgbdlab::fuzz
