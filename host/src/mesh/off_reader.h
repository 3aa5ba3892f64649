// Internal: the OFF reader (host/src/mesh/off_reader.cpp), what loadMesh uses for .off files.
#pragma once

#include <cstdint>
#include <string>

#include <aof/mesh.h>

namespace aof {

// Reads ASCII OFF `path` (a regular file of fileSize bytes); throws aof::Error (Input)
// naming the file and line on anything malformed.
Mesh readOff(const std::string& path, std::uint64_t fileSize);

}  // namespace aof
