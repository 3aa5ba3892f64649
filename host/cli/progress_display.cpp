#include "progress_display.h"

#include "util/log.h"

#include <cstdio>

#include <unistd.h>

namespace aof {

ProgressDisplay::ProgressDisplay(std::string label, std::string units)
    : label_(std::move(label)),
      units_(std::move(units)),
      quiet_(isQuiet()),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressDisplay::~ProgressDisplay() {
  if (shown_ && terminal_) std::fprintf(stderr, "\r\033[K");
}

void ProgressDisplay::operator()(std::uint64_t done, std::uint64_t total) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = total ? static_cast<double>(done) / total : 1.0;
  const double left = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  if (terminal_) {
    if (shown_ && now - last_ < std::chrono::milliseconds(100) && done < total) return;
    const int width = 30, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%% (%llu/%llu %s, %.0f s left)\033[K", label_.c_str(), filled,
                 "==============================", width - filled, "", 100.0 * fraction,
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), units_.c_str(), left);
    std::fflush(stderr);
  } else {
    // Plain lines for logs: only for long work, one every ten seconds.
    if (now - last_ < std::chrono::seconds(10) || done >= total) return;
    std::fprintf(stderr, "%s: %llu/%llu %s (%.0f%%, %.0f s left)\n", label_.c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), units_.c_str(),
                 100.0 * fraction, left);
  }
  last_ = now;
  shown_ = true;
}

}  // namespace aof
