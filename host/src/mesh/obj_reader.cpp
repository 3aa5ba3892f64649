// Wavefront OBJ in one pass: the file read whole, each line tokenised once, vertices and
// faces checked as they are read (issue 12: reading the 2.4 MB bunny took a prescan and
// OpenMesh's reader, each tokenising it, ~0.1 s; issue 15: OpenMesh opened whatever file an
// `mtllib` line named, and imported a polygon in quadratic time). Only geometry is read:
// `v` positions and `f` faces (polygons fan-triangulated, as OpenMesh's TriMesh does);
// texture coordinates, normals, groups, materials and every other directive are ignored,
// and no other file is ever opened.
#include "mesh/obj_reader.h"

#include <aof/error.h>

#include <charconv>

#include "mesh/mesh_text.h"

namespace aof {

using mesh_text::kMaxElements;

Mesh readObj(const std::string& path, std::uint64_t fileSize) {
  const std::string text = mesh_text::readWholeFile(path, fileSize, true);
  Mesh mesh;
  mesh.source = path;
  // A vertex line is at least 8 bytes ("v 0 0 0\n"), a face line at least 8 ("f 1 2 3\n").
  mesh.positions.reserve(std::min<std::uint64_t>(fileSize / 32, kMaxElements));
  mesh.triangles.reserve(std::min<std::uint64_t>(fileSize / 32, kMaxElements));
  mesh_text::TriangleFans fans;
  std::uint64_t maxIndexLine = 0;
  long long maxIndex = 0;
  std::vector<std::uint32_t> corners;
  mesh_text::Lines lines(mesh_text::withoutByteOrderMark(text));
  std::string_view line;
  while (lines.next(line)) {
    const std::uint64_t lineNumber = lines.number();
    while (!line.empty() && mesh_text::isSpace(line.front())) line.remove_prefix(1);
    if (line.size() < 2 || !mesh_text::isSpace(line[1]) || (line[0] != 'v' && line[0] != 'f')) continue;
    mesh_text::Tokens tokens(line, 2);  // past the one-letter keyword and its separator
    if (line[0] == 'v') {
      glm::dvec3 position;
      for (int k = 0; k < 3; ++k)
        if (!mesh_text::parseCoordinate(tokens.next(), position[k]))
          fail(ErrorKind::Input, path, ":", lineNumber, ": vertex has a missing or non-finite coordinate");
      if (mesh.positions.size() >= kMaxElements)
        fail(ErrorKind::Input, path, ":", lineNumber, ": more than ", kMaxElements, " vertices");
      mesh.positions.push_back(position);
      continue;
    }
    corners.clear();
    const auto vertices = static_cast<long long>(mesh.positions.size());
    for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
      const std::string_view first = token.substr(0, token.find('/'));  // v, v/vt, v/vt/vn, v//vn
      long long index = 0;
      const auto [ptr, error] = std::from_chars(first.data(), first.data() + first.size(), index);
      if (first.empty() || error != std::errc() || ptr != first.data() + first.size() || index == 0)
        fail(ErrorKind::Input, path, ":", lineNumber, ": bad vertex index '", std::string(token), "'");
      // Negative: relative to the last vertex so far; positive ones may refer ahead, and are
      // checked against the whole file's vertices at its end.
      const long long absolute = index > 0 ? index : vertices + 1 + index;
      if (absolute < 1)
        fail(ErrorKind::Input, path, ":", lineNumber, ": vertex index ", index, " out of range (", vertices,
             " vertices so far)");
      if (absolute > maxIndex) {
        if (absolute > static_cast<long long>(kMaxElements))
          fail(ErrorKind::Input, path, ":", lineNumber, ": vertex index ", index, " out of range");
        maxIndex = absolute;
        maxIndexLine = lineNumber;
      }
      corners.push_back(static_cast<std::uint32_t>(absolute - 1));
    }
    if (corners.size() < 3) fail(ErrorKind::Input, path, ":", lineNumber, ": face with ", corners.size(), " vertices");
    if (!fans.add(corners, mesh))
      fail(ErrorKind::Input, path, ":", lineNumber, ": more than ", kMaxElements, " triangles");
  }
  if (maxIndex > static_cast<long long>(mesh.positions.size()))
    fail(ErrorKind::Input, path, ":", maxIndexLine, ": vertex index ", maxIndex, " out of range (",
         mesh.positions.size(), " vertices)");
  fans.finish(path, mesh);
  return mesh;
}

}  // namespace aof
