#include <aof/error.h>
#include <aof/field_io.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aof {
namespace {

// The temporary file being written, so that SIGINT or SIGTERM can remove it: an interrupted
// write leaves neither a partial output nor debris.
char pendingTemporary[4096] = {};
volatile sig_atomic_t hasPendingTemporary = 0;

void removePendingTemporary(int signalNumber) {
  if (hasPendingTemporary) ::unlink(pendingTemporary);
  std::signal(signalNumber, SIG_DFL);
  std::raise(signalNumber);
}

void trackTemporary(const std::string& path) {
  // A signal the process inherited as ignored (a background job's SIGINT) stays ignored.
  static const bool installed = [] {
    for (const int signalNumber : {SIGINT, SIGTERM})
      if (std::signal(signalNumber, removePendingTemporary) == SIG_IGN) std::signal(signalNumber, SIG_IGN);
    return true;
  }();
  (void)installed;
  hasPendingTemporary = 0;
  std::snprintf(pendingTemporary, sizeof pendingTemporary, "%s", path.c_str());
  hasPendingTemporary = path.size() < sizeof pendingTemporary;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  const std::filesystem::path target(path);
  const std::filesystem::path directory = target.has_parent_path() ? target.parent_path() : ".";
  std::string temporary = (directory / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = mkstemp(temporary.data());
  if (fd < 0) fail(ErrorKind::Output, path, ": cannot create a temporary file: ", std::strerror(errno));
  trackTemporary(temporary);
  struct Untrack {
    ~Untrack() { hasPendingTemporary = 0; }
  } untrack;
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      std::remove(temporary.c_str());
      fail(ErrorKind::Output, path, ": write failed: ", std::strerror(saved));
    }
    written += static_cast<std::size_t>(n);
  }
  // Readable like any file the user writes (mkstemp creates 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    std::remove(temporary.c_str());
    fail(ErrorKind::Output, path, ": cannot flush: ", std::strerror(errno));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    std::remove(temporary.c_str());
    fail(ErrorKind::Output, path, ": cannot rename into place: ", std::strerror(saved));
  }
}

}  // namespace aof
