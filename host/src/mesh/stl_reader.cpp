// STL in one pass over the file read whole. OpenMesh's reader accepted NaN coordinates, a
// facet with two vertices, `vertex one zero zero` and an ASCII file cut off mid-facet
// (baking what it had), each with exit 0 (issue 15), and parsed ASCII in float.
#include "mesh/stl_reader.h"

#include <aof/error.h>

#include "mesh/mesh_text.h"

#include <cmath>
#include <cstring>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace aof {
namespace {

// Corners with identical coordinates share a vertex.
class VertexWelder {
 public:
  explicit VertexWelder(Mesh& mesh) : mesh_(mesh) {}
  std::uint32_t index(const glm::dvec3& p) {
    const auto [at, fresh] = indices_.emplace(Key{p.x + 0.0, p.y + 0.0, p.z + 0.0},  // -0 and 0 alike
                                              static_cast<std::uint32_t>(mesh_.positions.size()));
    if (fresh) mesh_.positions.push_back(p);
    return at->second;
  }

 private:
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t bits[3];
      std::memcpy(bits, &k, sizeof bits);
      return static_cast<std::size_t>((bits[0] * 0x9E3779B97F4A7C15ull) ^ (bits[1] * 0xC2B2AE3D27D4EB4Full) ^
                                      (bits[2] * 0x165667B19E3779F9ull));
    }
  };
  Mesh& mesh_;
  std::unordered_map<Key, std::uint32_t, Hash> indices_;
};

Mesh readBinary(const std::string& path, std::string_view bytes, std::uint32_t count) {
  Mesh mesh;
  mesh.source = path;
  mesh.positions.reserve(std::min<std::uint64_t>(count, 1u << 24));
  VertexWelder welder(mesh);
  mesh_text::TriangleFans fans;
  std::vector<std::uint32_t> corners(3);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + 84 + 50ull * t;
    float values[12];
    std::memcpy(values, record, sizeof values);
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p(values[3 + 3 * k], values[4 + 3 * k], values[5 + 3 * k]);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || std::fabs(p.x) > 1e30 ||
          std::fabs(p.y) > 1e30 || std::fabs(p.z) > 1e30)
        fail(ErrorKind::Input, path, ": triangle ", t, " has a non-finite or huge coordinate");
      corners[k] = welder.index(p);
    }
    if (!fans.add(corners, mesh)) fail(ErrorKind::Input, path, ": more than ", mesh_text::kMaxElements, " triangles");
  }
  fans.finish(path, mesh);
  return mesh;
}

Mesh readAscii(const std::string& path, std::string_view text) {
  Mesh mesh;
  mesh.source = path;
  VertexWelder welder(mesh);
  mesh_text::TriangleFans fans;
  mesh_text::Lines lines(text);
  std::string_view line;
  auto bad = [&](const std::string& why) {
    fail(ErrorKind::Input, path, ":", lines.number(), ": ", why, " ('", std::string(line.substr(0, 60)), "')");
  };
  bool sawSolid = false, inFacet = false, inLoop = false, ended = false;
  std::vector<std::uint32_t> corners;
  while (lines.next(line)) {
    mesh_text::Tokens tokens(line);
    const std::string_view keyword = tokens.next();
    if (keyword.empty()) continue;
    if (!sawSolid) {
      if (keyword != "solid") bad("an ASCII STL starts with 'solid'");
      sawSolid = true;
    } else if (keyword == "facet") {
      if (inFacet) bad("'facet' inside a facet");
      if (ended) bad("'facet' after 'endsolid'");
      inFacet = true;
      corners.clear();
    } else if (keyword == "outer") {
      if (!inFacet || inLoop || tokens.next() != "loop") bad("'outer loop' outside a facet");
      inLoop = true;
    } else if (keyword == "vertex") {
      if (!inLoop) bad("'vertex' outside a facet's loop");
      glm::dvec3 p;
      for (int k = 0; k < 3; ++k)
        if (!mesh_text::parseCoordinate(tokens.next(), p[k])) bad("a vertex needs three finite coordinates");
      if (!tokens.next().empty()) bad("a vertex needs three finite coordinates");
      corners.push_back(welder.index(p));
    } else if (keyword == "endloop") {
      if (!inLoop) bad("'endloop' without 'outer loop'");
      inLoop = false;
    } else if (keyword == "endfacet") {
      if (!inFacet || inLoop) bad("'endfacet' outside a facet");
      if (corners.size() != 3) bad("a facet with " + std::to_string(corners.size()) + " vertices (3 expected)");
      if (!fans.add(corners, mesh)) fail(ErrorKind::Input, path, ": more than ", mesh_text::kMaxElements, " triangles");
      inFacet = false;
    } else if (keyword == "endsolid") {
      if (inFacet) bad("'endsolid' inside a facet");
      ended = true;
    } else if (keyword == "solid" && ended) {
      ended = false;  // several solids in one file
    } else {
      bad("unknown keyword");
    }
  }
  if (inFacet) fail(ErrorKind::Input, path, ": truncated: the file ends inside a facet");
  if (!ended) fail(ErrorKind::Input, path, ": truncated: no 'endsolid'");
  fans.finish(path, mesh);
  return mesh;
}

}  // namespace

Mesh readStl(const std::string& path, std::uint64_t fileSize) {
  const std::string bytes = mesh_text::readWholeFile(path, fileSize);
  const bool looksAscii = bytes.compare(0, 5, "solid") == 0;
  if (bytes.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (84 + 50ull * count == bytes.size()) {
      if (count == 0) fail(ErrorKind::Input, path, ": binary STL with no triangles");
      return readBinary(path, bytes, count);
    }
    if (!looksAscii)
      fail(ErrorKind::Input, path, ": binary STL declares ", count, " triangles (", 84 + 50ull * count,
           " bytes) but the file holds ", bytes.size(), " bytes");
  } else if (!looksAscii) {
    fail(ErrorKind::Input, path, ": too short for an STL file (", bytes.size(), " bytes)");
  }
  return readAscii(path, bytes);
}

}  // namespace aof
