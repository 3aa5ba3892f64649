// Internal: files written so that nothing half-written is left behind, and outputs checked
// before any work.
#pragma once

#include <string>
#include <vector>

namespace aof {

// Writes `bytes` to `path` through a temporary file and rename (throws Output errors).
void writeFileAtomically(const std::string& path, const std::string& bytes);

// Before any work: each output must be writable as a regular file (absent, or a regular file
// or a symlink to one, which is then written through), and neither an input nor another
// output. Throws aof::Error: Output for a device, FIFO or folder in the way, Usage for an
// output that names an input ("-o mesh.obj would overwrite the input mesh.obj").
void checkOutputPaths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

// Where caches live: AOF_CACHE_DIR, else $XDG_CACHE_HOME/aofield, else $HOME/.cache/aofield,
// else .aof-cache.
std::string defaultCacheDirectory();

}  // namespace aof
