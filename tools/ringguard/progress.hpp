// A progress line on stderr for the long-running `ringguard` commands (tables, thermal,
// validate): a bar with the percentage, the count, the elapsed time and an ETA (linear in the
// work done), redrawn in place on a terminal and printed as a new line every `step_percent`
// otherwise (logs, CI).
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>

namespace ringguard::cli {

/// Progress(enabled, label)(done, total) draws the line; note(text) prints a line of its own.
class Progress {
 public:
  Progress(bool enabled, std::string label, int step_percent = 10)
      : enabled_(enabled),
        tty_(isatty(STDERR_FILENO) == 1),
        step_(step_percent > 0 ? step_percent : 10),
        label_(std::move(label)) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    const int pct =
        static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
    const bool last = done >= total;
    if (tty_ ? (pct == last_pct_ && !last) : !(last || pct / step_ != last_pct_ / step_)) return;
    if (last && last_pct_ == 100) return;
    last_pct_ = pct;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta =
        done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
    constexpr int kWidth = 30;
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < pct * kWidth / 100 ? '#' : '.';
    bar[kWidth] = '\0';
    std::fprintf(stderr, "%s%s [%s] %3d%%  %zu/%zu  %.1f s, ETA %.1f s%s", tty_ ? "\r" : "",
                 label_.c_str(), bar, pct, done, total, elapsed, eta,
                 tty_ ? (last ? "\n" : "") : "\n");
    std::fflush(stderr);
  }
  void operator()(int done, int total) {
    if (done >= 0 && total > 0) {
      (*this)(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    }
  }
  void note(const std::string& what) const {
    if (enabled_) std::fprintf(stderr, "%s\n", what.c_str());
  }

 private:
  bool enabled_;
  bool tty_;
  int step_;
  std::string label_;
  int last_pct_{-1};
  std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
};

}  // namespace ringguard::cli
