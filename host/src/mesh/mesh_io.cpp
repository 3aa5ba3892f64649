// Mesh input: every format through the project's own one-pass readers (obj_reader.cpp,
// off_reader.cpp, ply_reader.cpp, stl_reader.cpp): geometry only, coordinates exactly as
// stored (text in double precision), every declared count checked against the file's size
// before anything is allocated for it. OpenMesh's readers dropped bad faces silently, threw
// bad_alloc on huge counts, took quadratic time on truncated files and rounded to float
// (PITFALLS.md, issues 12, 14, 15).
#include <aof/error.h>
#include "util/log.h"
#include <aof/mesh.h>

#include "mesh/obj_reader.h"
#include "mesh/off_reader.h"
#include "mesh/ply_reader.h"
#include "mesh/stl_reader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace aof {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

Mesh loadMesh(const std::string& source) {
  if (isBuiltinMesh(source)) return makeBuiltinMesh(source);
  std::error_code error;
  const auto status = std::filesystem::status(source, error);
  if (error || !std::filesystem::exists(status)) fail(ErrorKind::Input, source, ": no such file");
  if (!std::filesystem::is_regular_file(status)) fail(ErrorKind::Input, source, ": not a regular file");
  const std::uint64_t fileSize = std::filesystem::file_size(source, error);
  if (error || fileSize == 0) fail(ErrorKind::Input, source, ": empty file");
  const std::string ext = lowerExtension(source);
  if (ext == ".obj") return readObj(source, fileSize);
  if (ext == ".off") return readOff(source, fileSize);
  if (ext == ".ply") return readPly(source, fileSize);
  if (ext == ".stl") return readStl(source, fileSize);
  fail(ErrorKind::Input, source, ": unsupported mesh format '", ext, "' (OBJ, PLY, STL, OFF)");
}

}  // namespace aof
