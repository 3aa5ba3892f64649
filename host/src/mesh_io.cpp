// Mesh input: OBJ, ASCII OFF and PLY through the project's own one-pass readers
// (obj_reader.cpp, off_reader.cpp, ply_reader.cpp: coordinates in full precision); STL
// through OpenMesh, guarded: OpenMesh drops bad faces silently, throws bad_alloc on huge
// declared counts and can take quadratic time on truncated files (PITFALLS.md), so every
// such file is checked against its own size before OpenMesh sees it, and the result after.
#include <aof/error.h>
#include <aof/log.h>
#include <aof/mesh.h>

#include "obj_reader.h"
#include "off_reader.h"
#include "ply_reader.h"
#include "openmesh_mesh.h"

#include <charconv>
#include <iterator>
#include <string_view>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aof {
namespace {

constexpr std::uint64_t kMaxElements = 100'000'000;  // per declared count

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void prescanStl(const std::string& path, std::uint64_t fileSize) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, sizeof header);
  const bool looksAscii = std::strncmp(header, "solid", 5) == 0;
  if (fileSize >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, header + 80, 4);
    if (84 + 50ull * count == fileSize) {
      if (count == 0) fail(ErrorKind::Input, path, ": binary STL with no triangles");
      return;
    }
    if (!looksAscii)
      fail(ErrorKind::Input, path, ": binary STL declares ", count, " triangles (", 84 + 50ull * count,
           " bytes) but the file holds ", fileSize, " bytes");
  } else if (!looksAscii) {
    fail(ErrorKind::Input, path, ": too short for an STL file (", fileSize, " bytes)");
  }
}

// Collects OpenMesh's error stream during one read, so its messages can join ours.
class OpenMeshErrorCapture {
 public:
  OpenMeshErrorCapture() {
    omerr().disconnect(std::cerr);
    omerr().connect(captured_);
    omlog().disable();
    omout().disable();
  }
  ~OpenMeshErrorCapture() {
    omerr().flush();
    omerr().disconnect(captured_);
    omerr().connect(std::cerr);
  }
  std::string firstLine() {
    omerr().flush();
    std::string line;
    std::istringstream lines(captured_.str());
    std::getline(lines, line);
    return line;
  }

 private:
  std::ostringstream captured_;
};

Mesh readWithOpenMesh(const std::string& path, std::uint64_t expectedTriangles) {
  OmMesh om;
  OpenMeshErrorCapture errors;
  OpenMesh::IO::Options options;
  bool ok = false;
  try {
    ok = OpenMesh::IO::read_mesh(om, path, options);
  } catch (const std::bad_alloc&) {
    fail(ErrorKind::Input, path, ": out of memory while reading (corrupt counts?)");
  } catch (const std::exception& e) {
    fail(ErrorKind::Input, path, ": ", e.what());
  }
  if (!ok) {
    const std::string detail = errors.firstLine();
    fail(ErrorKind::Input, path, ": cannot read mesh", detail.empty() ? "" : " (", detail, detail.empty() ? "" : ")");
  }
  Mesh mesh;
  mesh.source = path;
  mesh.positions.reserve(om.n_vertices());
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    const glm::dvec3 position(p[0], p[1], p[2]);
    if (!std::isfinite(position.x) || !std::isfinite(position.y) || !std::isfinite(position.z) ||
        std::fabs(position.x) > 1e30 || std::fabs(position.y) > 1e30 || std::fabs(position.z) > 1e30)
      fail(ErrorKind::Input, path, ": vertex ", vh.idx(), " has a non-finite or huge coordinate");
    mesh.positions.push_back(position);
  }
  mesh.triangles.reserve(om.n_faces());
  for (const auto fh : om.faces()) {
    std::array<std::uint32_t, 3> tri{};
    int corner = 0;
    for (const auto vh : om.fv_range(fh)) {
      if (corner < 3) tri[corner] = static_cast<std::uint32_t>(vh.idx());
      ++corner;
    }
    if (corner == 3) mesh.triangles.push_back(tri);
  }
  if (mesh.triangles.empty()) fail(ErrorKind::Input, path, ": no faces could be read");
  if (expectedTriangles > mesh.triangles.size()) {
    logWarning(path + ": " + std::to_string(expectedTriangles - mesh.triangles.size()) + " of " +
               std::to_string(expectedTriangles) + " triangles dropped by the reader (degenerate faces)");
  }
  return mesh;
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
  // OBJ and OFF: one pass, no OpenMesh (obj_reader.cpp, off_reader.cpp)
  if (ext == ".obj") return readObj(source, fileSize);
  if (ext == ".off") return readOff(source, fileSize);
  if (ext == ".ply") return readPly(source, fileSize);
  std::uint64_t expectedTriangles = 0;
  if (ext == ".stl") {
    prescanStl(source, fileSize);
  } else {
    fail(ErrorKind::Input, source, ": unsupported mesh format '", ext, "' (OBJ, PLY, STL, OFF)");
  }
  return readWithOpenMesh(source, expectedTriangles);
}

}  // namespace aof
