// Progress of long work on stderr: on a terminal one line redrawn in place (at most ten times a
// second) with a bar, the count and the time left; otherwise a plain line every ten seconds
// once the work has run that long; nothing with -q.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace aof {

class ProgressDisplay {
 public:
  // `units` names what is counted ("sample points", "pixels").
  ProgressDisplay(std::string label, std::string units);
  ~ProgressDisplay();
  ProgressDisplay(const ProgressDisplay&) = delete;
  ProgressDisplay& operator=(const ProgressDisplay&) = delete;
  void operator()(std::uint64_t done, std::uint64_t total);

 private:
  std::string label_, units_;
  bool quiet_, terminal_, shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace aof
