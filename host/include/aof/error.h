// Two tiers of failure (STYLE.md): aof::Error for input and environment problems, carrying
// context and a category that the CLI maps to its exit code; AOF_CHECK for programmer errors.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace aof {

enum class ErrorKind {
  Usage = 1,   // bad command line or parameters
  Input = 2,   // malformed mesh, field, scene or point file
  Device = 3,  // no OpenCL device, build or enqueue failure
  Output = 4,  // cannot write a result
  // an accuracy target (--max-error) not met: the work is done and kept, the target missed
  TargetMissed = 5,
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

// Builds a message from streamable parts: fail(ErrorKind::Input, path, ": bad count ", n).
template <typename... Parts>
[[noreturn]] void fail(ErrorKind kind, const Parts&... parts) {
  std::ostringstream message;
  (message << ... << parts);
  throw Error(kind, message.str());
}

}  // namespace aof

#define AOF_CHECK(condition)                                                                                          \
  do {                                                                                                                \
    if (!(condition))                                                                                                 \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": check failed: " #condition); \
  } while (0)
