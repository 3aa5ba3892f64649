#include "util/log.h"

#include <atomic>
#include <cstdio>

namespace aof {
namespace {
std::atomic<bool> quietFlag{false};
}

void setQuiet(bool quiet) { quietFlag = quiet; }
bool isQuiet() { return quietFlag; }

void logWarning(const std::string& message) { std::fprintf(stderr, "aof: warning: %s\n", message.c_str()); }

void logInfo(const std::string& message) {
  if (!quietFlag) std::fprintf(stderr, "%s\n", message.c_str());
}

}  // namespace aof
