#include "evaluation/sweep/sweep_lock.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

// the process id the holder wrote, or "" while it has not written it yet
std::string HolderPid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
  if (n <= 0) return "";
  std::string pid(text, static_cast<size_t>(n));
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.find_first_not_of("0123456789") == std::string::npos ? pid : "";
}

}  // namespace

SweepLock::SweepLock(const std::string& sweep_dir) {
  std::error_code ec;
  fs::create_directories(sweep_dir, ec);
  if (ec) throw std::runtime_error(sweep_dir + ": cannot create folder: " + ec.message());
  const std::string path = (fs::path(sweep_dir) / kSweepLockFile).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(path + ": cannot open the sweep's lock file: " + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string pid = HolderPid(fd_);
    ::close(fd_);
    if (error == EWOULDBLOCK) {
      throw std::runtime_error(sweep_dir + ": another sweep (pid " +
                               (pid.empty() ? std::string("unknown") : pid) +
                               ") is writing this folder; wait for it to end or use another "
                               "folder");
    }
    throw std::runtime_error(path + ": cannot lock: " + std::strerror(error));
  }
  // the holder's id, for the message of the sweep that is refused
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error(path +
                             ": cannot write the sweep's lock file: " + std::strerror(error));
  }
}

SweepLock::~SweepLock() {
  ::close(fd_);  // releases the lock
}

}  // namespace rgbdlab::eval
