// Internal: the STL reader (host/src/mesh/stl_reader.cpp), what loadMesh uses for .stl files.
#pragma once

#include <cstdint>
#include <string>

#include <aof/mesh.h>

namespace aof {

// Reads STL `path` (binary when its size is 84 + 50 x its declared count, ASCII otherwise;
// a regular file of fileSize bytes) in one pass: corners with identical coordinates become
// one vertex (STL stores a triangle soup; the closed-surface test needs shared vertices),
// ASCII coordinates in double precision, binary ones as the floats stored. Throws
// aof::Error (Input) naming the file (and line) on anything malformed: a non-finite
// coordinate, a facet without three vertices, a file cut off mid-facet, a word where a
// number belongs.
Mesh readStl(const std::string& path, std::uint64_t fileSize);

}  // namespace aof
