#pragma once

/// The exclusive lock of a sweep folder: one `rgbdlab sweep` at a time writes SWEEP_DIR, so that
/// two resumes cannot remove each other's run folders or race on the results database's schema.
/// It is flock(2) on SWEEP_DIR/sweep.lock, which also holds the holder's process id; the kernel
/// drops the lock when its holder exits, killed or not, so a dead sweep never blocks the next.

#include <string>

namespace rgbdlab::eval {

/// The lock file's name inside a sweep folder.
inline constexpr const char* kSweepLockFile = "sweep.lock";

/// Holds the lock of one sweep folder for its lifetime. The descriptor is close-on-exec, so the
/// run processes a sweep starts do not hold it.
class SweepLock {
 public:
  /// Creates `sweep_dir` if it is missing and takes its lock without waiting.
  /// @throws std::runtime_error "SWEEP_DIR: another sweep (pid N) is writing this folder; ..."
  /// when a live process holds it, or naming the path when the folder or file cannot be made.
  explicit SweepLock(const std::string& sweep_dir);
  ~SweepLock();
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace rgbdlab::eval
