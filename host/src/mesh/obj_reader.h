// Internal: the OBJ reader (host/src/mesh/obj_reader.cpp), what loadMesh uses for .obj files.
#pragma once

#include <cstdint>
#include <string>

#include <aof/mesh.h>

namespace aof {

// Reads `path` (a regular file of fileSize bytes); throws aof::Error (Input) naming the file
// and line on anything malformed.
Mesh readObj(const std::string& path, std::uint64_t fileSize);

}  // namespace aof
