// Internal: the PLY reader (host/src/mesh/ply_reader.cpp), what loadMesh uses for .ply files.
#pragma once

#include <cstdint>
#include <string>

#include <aof/mesh.h>

namespace aof {

// Reads PLY `path` (ASCII or binary, a regular file of fileSize bytes) in one pass:
// coordinates as the file stores them (text parsed in double precision, binary float or
// double widened exactly), faces fanned into triangles, other elements and properties
// skipped. Throws aof::Error (Input) naming the file (and the header line or element) on
// anything malformed or declared larger than the file.
Mesh readPly(const std::string& path, std::uint64_t fileSize);

}  // namespace aof
