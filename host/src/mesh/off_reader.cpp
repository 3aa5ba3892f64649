// ASCII OFF in one pass, line by line: a header ([ST][C][N]OFF, the counts on the same or
// the next line), then a vertex a line (x y z, then whatever colour, normal or texture
// coordinates the variant adds) and a face a line (n, n indices, then an optional colour).
// `#` starts a comment; blank lines are skipped. Each count and index is checked before it
// is used: OpenMesh's reader, which the project used before, read the body token by token
// and grew a face's corner list without bound on a corrupt corner count (12 GB from an 80-byte
// file, found by fuzz_mesh_loader). Coordinates keep double precision.
#include "mesh/off_reader.h"

#include <aof/error.h>

#include <charconv>

#include "mesh/mesh_text.h"

namespace aof {
namespace {

using mesh_text::kMaxElements;

bool parseCount(std::string_view token, std::uint64_t& value) {
  const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return !token.empty() && error == std::errc() && ptr == token.data() + token.size();
}

// The next line with content, its comment cut off; false at the end of the file.
bool nextContent(mesh_text::Lines& lines, std::string_view& content) {
  std::string_view line;
  while (lines.next(line)) {
    content = line.substr(0, line.find('#'));
    if (!mesh_text::Tokens(content).next().empty()) return true;
  }
  return false;
}

// The magic word: OFF with the prefixes that add per-vertex data after x y z (ST texture
// coordinates, C colour, N normal, in that order); 4OFF and nOFF change the coordinates
// themselves and are refused.
bool isSupportedMagic(std::string_view magic) {
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") return false;
  std::string_view prefix = magic.substr(0, magic.size() - 3);
  for (std::string_view part : {"ST", "C", "N"})
    if (prefix.substr(0, part.size()) == part) prefix.remove_prefix(part.size());
  return prefix.empty();
}

}  // namespace

Mesh readOff(const std::string& path, std::uint64_t fileSize) {
  const std::string text = mesh_text::readWholeFile(path, fileSize, true);
  mesh_text::Lines lines(mesh_text::withoutByteOrderMark(text));
  std::string_view content;
  if (!nextContent(lines, content)) fail(ErrorKind::Input, path, ": not an OFF file (no content)");
  mesh_text::Tokens header(content);
  const std::string_view magic = header.next();
  if (magic.find("OFF") == std::string_view::npos)
    fail(ErrorKind::Input, path, ":", lines.number(), ": not an OFF file (first word '",
         std::string(magic.substr(0, 40)), "')");
  if (header.next() == "BINARY")
    fail(ErrorKind::Input, path, ": binary OFF is not supported (convert it to ASCII OFF, PLY or OBJ)");
  if (!isSupportedMagic(magic))
    fail(ErrorKind::Input, path, ":", lines.number(), ": OFF variant '", std::string(magic.substr(0, 40)),
         "' is not supported (OFF, COFF, NOFF, STOFF and their combinations are)");
  // The counts follow the magic word on its line or on the next line with content.
  mesh_text::Tokens counts(content, static_cast<std::size_t>(magic.data() - content.data()) + magic.size());
  std::string_view vertexToken = counts.next();
  if (vertexToken.empty()) {
    if (!nextContent(lines, content)) fail(ErrorKind::Input, path, ": OFF header has no vertex and face counts");
    counts = mesh_text::Tokens(content);
    vertexToken = counts.next();
  }
  std::uint64_t vertices = 0, faces = 0;
  if (!parseCount(vertexToken, vertices) || !parseCount(counts.next(), faces))
    fail(ErrorKind::Input, path, ":", lines.number(), ": OFF header has no vertex and face counts");
  // Smallest records: "0 0 0\n" and "3 0 0 0\n": counts the file cannot hold are refused
  // before anything is allocated for them.
  if (vertices > kMaxElements || vertices * 6 > fileSize)
    fail(ErrorKind::Input, path, ": declares ", vertices, " vertices but the file holds only ", fileSize, " bytes");
  if (faces > kMaxElements || faces * 8 > fileSize - std::min(fileSize, vertices * 6))
    fail(ErrorKind::Input, path, ": declares ", faces, " faces but the file holds only ", fileSize, " bytes");
  if (faces == 0) fail(ErrorKind::Input, path, ": no faces");

  Mesh mesh;
  mesh.source = path;
  mesh.positions.reserve(vertices);
  for (std::uint64_t v = 0; v < vertices; ++v) {
    if (!nextContent(lines, content))
      fail(ErrorKind::Input, path, ": truncated: ", v, " of ", vertices, " vertices present");
    mesh_text::Tokens tokens(content);
    glm::dvec3 position;
    for (int k = 0; k < 3; ++k)
      if (!mesh_text::parseCoordinate(tokens.next(), position[k]))
        fail(ErrorKind::Input, path, ":", lines.number(), ": vertex ", v,
             " needs three finite coordinates on its line");
    mesh.positions.push_back(position);
  }
  mesh.triangles.reserve(faces);
  mesh_text::TriangleFans fans;
  std::vector<std::uint32_t> corners;
  for (std::uint64_t f = 0; f < faces; ++f) {
    if (!nextContent(lines, content)) fail(ErrorKind::Input, path, ": truncated: ", f, " of ", faces, " faces present");
    mesh_text::Tokens tokens(content);
    const std::string_view countToken = tokens.next();
    std::uint64_t count = 0;
    // A polygon has at most as many corners as the line has tokens: the check comes first.
    if (!parseCount(countToken, count) || count < 3 || count > content.size() / 2 + 1)
      fail(ErrorKind::Input, path, ":", lines.number(), ": face ", f, " declares ",
           std::string(countToken.substr(0, 20)), " corners (", vertices, " vertices)");
    corners.clear();
    for (std::uint64_t k = 0; k < count; ++k) {
      std::uint64_t index = 0;
      if (!parseCount(tokens.next(), index) || index >= vertices)
        fail(ErrorKind::Input, path, ":", lines.number(), ": face ", f, " has a missing or out-of-range vertex index");
      corners.push_back(static_cast<std::uint32_t>(index));
    }
    if (!fans.add(corners, mesh))
      fail(ErrorKind::Input, path, ":", lines.number(), ": more than ", kMaxElements, " triangles");
  }
  fans.finish(path, mesh);
  return mesh;
}

}  // namespace aof
