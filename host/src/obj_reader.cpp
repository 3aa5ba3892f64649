// Wavefront OBJ in one pass: the file read whole, each line tokenised once, vertices and
// faces checked as they are read (issue 12: reading the 2.4 MB bunny took a prescan and
// OpenMesh's reader, each tokenising it, ~0.1 s; issue 15: OpenMesh opened whatever file an
// `mtllib` line named, and imported a polygon in quadratic time). Only geometry is read:
// `v` positions and `f` faces (polygons fan-triangulated, as OpenMesh's TriMesh does);
// texture coordinates, normals, groups, materials and every other directive are ignored,
// and no other file is ever opened.
#include "obj_reader.h"

#include <aof/error.h>
#include <aof/log.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>

namespace aof {
namespace {

constexpr std::uint64_t kMaxElements = 100'000'000;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Whitespace-separated tokens of one line, after its keyword.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : line_(line) {}
  std::string_view next() {
    while (at_ < line_.size() && isSpace(line_[at_])) ++at_;
    const std::size_t from = at_;
    while (at_ < line_.size() && !isSpace(line_[at_])) ++at_;
    return line_.substr(from, at_ - from);
  }

 private:
  std::string_view line_;
  std::size_t at_ = 2;  // past the one-letter keyword and its separator
};

std::string readWholeFile(const std::string& path, std::uint64_t fileSize) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(ErrorKind::Input, path, ": cannot open (", std::strerror(errno), ")");
  std::string text(fileSize, '\0');
  const std::size_t read = std::fread(text.data(), 1, text.size(), file.get());
  if (read != text.size()) fail(ErrorKind::Input, path, ": read ", read, " of ", fileSize, " bytes");
  return text;
}

}  // namespace

Mesh readObj(const std::string& path, std::uint64_t fileSize) {
  const std::string text = readWholeFile(path, fileSize);
  Mesh mesh;
  mesh.source = path;
  // A vertex line is at least 8 bytes ("v 0 0 0\n"), a face line at least 8 ("f 1 2 3\n").
  mesh.positions.reserve(std::min<std::uint64_t>(fileSize / 32, kMaxElements));
  mesh.triangles.reserve(std::min<std::uint64_t>(fileSize / 32, kMaxElements));
  std::uint64_t lineNumber = 0, degenerate = 0, triangles = 0, maxIndexLine = 0;
  long long maxIndex = 0;
  std::vector<std::uint32_t> corners;
  const char* cursor = text.data();
  const char* const end = text.data() + text.size();
  while (cursor < end) {
    const char* lineEnd = static_cast<const char*>(std::memchr(cursor, '\n', static_cast<std::size_t>(end - cursor)));
    if (!lineEnd) lineEnd = end;
    ++lineNumber;
    std::string_view line(cursor, static_cast<std::size_t>(lineEnd - cursor));
    cursor = lineEnd + 1;
    while (!line.empty() && isSpace(line.front())) line.remove_prefix(1);
    if (line.size() < 2 || !isSpace(line[1]) || (line[0] != 'v' && line[0] != 'f')) continue;
    Tokens tokens(line);
    if (line[0] == 'v') {
      glm::dvec3 position;
      for (int k = 0; k < 3; ++k) {
        const std::string_view token = tokens.next();
        double c = 0.0;
        const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), c);
        if (token.empty() || error != std::errc() || ptr != token.data() + token.size() || !std::isfinite(c) ||
            std::fabs(c) > 1e30)
          fail(ErrorKind::Input, path, ":", lineNumber, ": vertex has a missing or non-finite coordinate");
        position[k] = c;
      }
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
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      const std::array<std::uint32_t, 3> tri{corners[0], corners[k], corners[k + 1]};
      ++triangles;
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
        ++degenerate;  // a corner repeated: no triangle (OpenMesh dropped these too)
        continue;
      }
      if (mesh.triangles.size() >= kMaxElements)
        fail(ErrorKind::Input, path, ":", lineNumber, ": more than ", kMaxElements, " triangles");
      mesh.triangles.push_back(tri);
    }
  }
  if (maxIndex > static_cast<long long>(mesh.positions.size()))
    fail(ErrorKind::Input, path, ":", maxIndexLine, ": vertex index ", maxIndex, " out of range (",
         mesh.positions.size(), " vertices)");
  if (triangles == 0) fail(ErrorKind::Input, path, ": no faces");
  if (mesh.triangles.empty()) fail(ErrorKind::Input, path, ": no faces could be read (all degenerate)");
  if (degenerate > 0)
    logWarning(path + ": " + std::to_string(degenerate) + " of " + std::to_string(triangles) +
               " triangles dropped by the reader (degenerate faces)");
  return mesh;
}

}  // namespace aof
