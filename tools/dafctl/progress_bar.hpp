#pragma once
// A one-line progress bar on stderr: count, rate and time left; on a
// terminal it redraws in place, elsewhere it prints a line every 10 %.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace daf::dafctl {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, std::size_t already = 0)
      : label_(std::move(label)), total_(total), already_(already), tty_(isatty(STDERR_FILENO)),
        start_(std::chrono::steady_clock::now()) {}

  void relabel(std::string label) { label_ = std::move(label); }
  // `done` counts this run's items (on top of `already`).
  void update(std::size_t done, bool final = false) {
    const std::size_t n = already_ + done;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = secs > 0 ? done / secs : 0;
    const double left = rate > 0 ? (total_ - n) / rate : 0;
    const double frac = total_ ? static_cast<double>(n) / total_ : 1;
    if (!tty_ && !final && static_cast<int>(frac * 10) == last_decile_) return;
    last_decile_ = static_cast<int>(frac * 10);
    char bar[31];
    const int filled = static_cast<int>(frac * 30);
    for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
    bar[30] = 0;
    std::fprintf(stderr, "%s%s [%s] %zu/%zu %5.1f%%  %.1f/s  %s left%s", tty_ ? "\r" : "", label_.c_str(), bar, n,
                 total_, 100 * frac, rate, format(left).c_str(), (tty_ && !final) ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  static std::string format(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
    return buf;
  }
  std::string label_;
  std::size_t total_, already_;
  bool tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace daf::dafctl
