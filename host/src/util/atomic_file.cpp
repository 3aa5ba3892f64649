#include <aof/error.h>
#include "util/atomic_file.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aof {
namespace {

// The temporary file being written, so that SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE or
// SIGXFSZ (a file size limit) can remove it: an interrupted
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
    for (const int signalNumber : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE, SIGXFSZ})
      if (std::signal(signalNumber, removePendingTemporary) == SIG_IGN) std::signal(signalNumber, SIG_IGN);
    return true;
  }();
  (void)installed;
  hasPendingTemporary = 0;
  std::snprintf(pendingTemporary, sizeof pendingTemporary, "%s", path.c_str());
  hasPendingTemporary = path.size() < sizeof pendingTemporary;
}

// The temporaries of `target` are named ".NAME.tmp-HOST-PID-XXXXXX": NAME cut so that the
// whole stays within NAME_MAX (a 250-character output name failed after the whole bake), and
// the host and process that wrote it, so that a later write can tell debris from work in
// progress.
std::string temporaryPrefix(const std::filesystem::path& target) {
  char host[64] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') std::snprintf(host, sizeof host, "host");
  for (char* c = host; *c; ++c)
    if (*c == '/' || *c == '-') *c = '_';
  std::string name = target.filename().string();
  const std::string tail = ".tmp-" + std::string(host) + "-";
  const std::size_t room = 255 - 1 - tail.size() - 12 - 7;  // '.', PID, "-XXXXXX"
  if (name.size() > room) name.resize(room);
  return "." + name + tail;
}

// Removes what a write of `target` killed on this host left behind (SIGKILL, a power cut
// between writing and renaming): temporaries whose process no longer exists. Temporaries of
// live processes and of other hosts (a cache shared over a network) are left alone.
void removeDebris(const std::filesystem::path& directory, const std::string& prefix) {
  std::error_code error;
  for (std::filesystem::directory_iterator it(directory, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* after = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &after, 10);
    if (pid <= 0 || after == nullptr || *after != '-') continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code removeError;
      std::filesystem::remove(it->path(), removeError);
    }
  }
}

}  // namespace

void checkOutputPaths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string& output = outputs[i];
    if (output.empty() || output == "-") continue;
    std::error_code error;
    const auto status = std::filesystem::status(output, error);  // through symlinks
    if (!error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
      fail(ErrorKind::Output, output, ": exists and is not a regular file (a device, FIFO or folder): not replaced");
    const bool exists = !error && std::filesystem::exists(status);
    // the same file: one inode when it exists, else the same normalised path
    auto same = [&](const std::string& other) {
      if (other.empty() || other == "-") return false;
      std::error_code sameError;
      if (exists && std::filesystem::equivalent(output, other, sameError) && !sameError) return true;
      return std::filesystem::absolute(output, sameError).lexically_normal() ==
             std::filesystem::absolute(other, sameError).lexically_normal();
    };
    for (const std::string& input : inputs)
      if (same(input)) fail(ErrorKind::Usage, output, ": would overwrite the input ", input);
    for (std::size_t j = 0; j < i; ++j)
      if (same(outputs[j])) fail(ErrorKind::Usage, output, ": names the same file as another output, ", outputs[j]);
  }
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
  checkOutputPaths({path}, {});
  // A symlink is written through: the temporary and the rename go where it points, so the
  // link stays a link (replacing it would silently redirect its other users).
  std::filesystem::path target(path);
  for (int hops = 0; hops < 40; ++hops) {  // a chain of links, as the kernel follows them
    std::error_code linkError;
    if (!std::filesystem::is_symlink(target, linkError) || linkError) break;
    const std::filesystem::path next = std::filesystem::read_symlink(target, linkError);
    if (linkError) break;
    target = next.is_absolute() ? next : target.parent_path() / next;
  }
  const std::filesystem::path directory = target.has_parent_path() ? target.parent_path() : ".";
  const std::string prefix = temporaryPrefix(target);
  removeDebris(directory, prefix);
  std::string temporary = (directory / (prefix + std::to_string(::getpid()) + "-XXXXXX")).string();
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
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int saved = errno;
    std::remove(temporary.c_str());
    fail(ErrorKind::Output, path, ": cannot rename into place: ", std::strerror(saved));
  }
}

std::string defaultCacheDirectory() {
  if (const char* dir = std::getenv("AOF_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/aofield";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/aofield";
  return ".aof-cache";
}

}  // namespace aof
