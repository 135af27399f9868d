#pragma once

/// A one-line progress display for long commands: shown on a terminal, silent otherwise.

#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace rgbdlab::apps {

class Progress {
 public:
  /// `total` = 0 when unknown. Draws on stderr only when stderr is a terminal.
  Progress(std::string what, long total)
      : what_(std::move(what)),
        total_(total),
        enabled_(::isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}

  /// Records that `done` items are complete; redraws at most 10 times a second.
  void Update(long done) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done != total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double elapsed_s = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed_s > 0 ? done / elapsed_s : 0.0;
    if (total_ > 0) {
      const double left_s = rate > 0 ? (total_ - done) / rate : 0.0;
      std::fprintf(stderr,
                   "\r%s %ld/%ld  %.1f/s  %.0f s left   ",
                   what_.c_str(),
                   done,
                   total_,
                   rate,
                   left_s);
    } else {
      std::fprintf(stderr, "\r%s %ld  %.1f/s   ", what_.c_str(), done, rate);
    }
    std::fflush(stderr);
  }
  /// Ends the line.
  void Finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }
  /// Seconds since construction.
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::string what_;
  long total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace rgbdlab::apps
