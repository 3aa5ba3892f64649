// Mesh input: OBJ and ASCII OFF through the project's own one-pass readers (obj_reader.cpp,
// off_reader.cpp); PLY and STL through OpenMesh, guarded: OpenMesh drops bad faces silently,
// throws bad_alloc on huge declared counts and can take quadratic time on truncated files
// (PITFALLS.md), so every such file is checked against its own size before OpenMesh sees it,
// and the result after.
#include <aof/error.h>
#include <aof/log.h>
#include <aof/mesh.h>

#include "obj_reader.h"
#include "off_reader.h"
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

bool parseUnsigned(const std::string& token, std::uint64_t& value) {
  if (token.empty() || token.size() > 19) return false;
  for (char c : token)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  value = std::stoull(token);
  return true;
}

void checkDeclared(const std::string& path, const char* what, std::uint64_t count, std::uint64_t minBytesEach,
                   std::uint64_t available) {
  if (count > kMaxElements || count * minBytesEach > available)
    fail(ErrorKind::Input, path, ": declares ", count, " ", what, " but the file holds only ", available, " bytes");
}

std::uint64_t plyTypeSize(const std::string& type) {
  static const std::pair<const char*, std::uint64_t> sizes[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;
}

// One property of a PLY element: a scalar of `type`, or a list (`countType` then indices).
struct PlyProperty {
  std::string type, countType, name;
  bool list = false;
};

// Reads one binary PLY scalar as a double (false at the end of the file).
bool readPlyScalar(std::istream& in, const std::string& type, bool bigEndian, double& value) {
  unsigned char bytes[8] = {};
  const std::uint64_t size = plyTypeSize(type);
  if (!in.read(reinterpret_cast<char*>(bytes), static_cast<std::streamsize>(size))) return false;
  const bool hostLittle = [] {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
  }();
  if (bigEndian == hostLittle) std::reverse(bytes, bytes + size);
  auto as = [&](auto typed) {
    std::memcpy(&typed, bytes, sizeof typed);
    return static_cast<double>(typed);
  };
  if (type == "char" || type == "int8") value = as(std::int8_t{});
  else if (type == "uchar" || type == "uint8") value = as(std::uint8_t{});
  else if (type == "short" || type == "int16") value = as(std::int16_t{});
  else if (type == "ushort" || type == "uint16") value = as(std::uint16_t{});
  else if (type == "int" || type == "int32") value = as(std::int32_t{});
  else if (type == "uint" || type == "uint32") value = as(std::uint32_t{});
  else if (type == "float" || type == "float32") value = as(float{});
  else value = as(double{});
  return true;
}

// A binary body OpenMesh would trust as is (a face list with a huge count, an index past the
// vertices, NaN coordinates): walked property by property before OpenMesh reads it.
void prescanBinaryPlyBody(std::istream& in, const std::string& path, bool bigEndian, std::uint64_t vertices,
                          const std::vector<PlyProperty>& vertexProperties, std::uint64_t faces,
                          const std::vector<PlyProperty>& faceProperties) {
  double value = 0.0;
  for (std::uint64_t v = 0; v < vertices; ++v) {
    for (const auto& property : vertexProperties) {
      if (property.list) fail(ErrorKind::Input, path, ": binary PLY vertex element with a list property is not supported");
      if (!readPlyScalar(in, property.type, bigEndian, value))
        fail(ErrorKind::Input, path, ": truncated: vertex ", v, " of ", vertices);
      if (!std::isfinite(value)) fail(ErrorKind::Input, path, ": vertex ", v, " has a non-finite ", property.name);
    }
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    for (const auto& property : faceProperties) {
      if (!readPlyScalar(in, property.list ? property.countType : property.type, bigEndian, value))
        fail(ErrorKind::Input, path, ": truncated: face ", f, " of ", faces);
      if (!property.list) continue;
      const bool indices = property.name == "vertex_indices" || property.name == "vertex_index";
      if (!(value >= 0.0) || value > 1e6 || (indices && (value < 3.0 || value > std::max<double>(vertices, 3.0))))
        fail(ErrorKind::Input, path, ": face ", f, " has a bad ", property.name, " count ", value);
      for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(value); ++k) {
        double index = 0.0;
        if (!readPlyScalar(in, property.type, bigEndian, index))
          fail(ErrorKind::Input, path, ": truncated: face ", f, " of ", faces);
        if (indices && !(index >= 0.0 && index < static_cast<double>(vertices)))
          fail(ErrorKind::Input, path, ": face ", f, " has an out-of-range vertex index ", index);
      }
    }
  }
}

// OpenMesh's PLY reader crashes or hangs on malformed headers (found by fuzz_mesh_loader):
// only well-formed headers with a vertex element (x, y, z) and a face index list get to it.
void prescanPly(const std::string& path, std::uint64_t fileSize) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line.rfind("ply", 0) != 0) fail(ErrorKind::Input, path, ": not a PLY file (no 'ply' magic)");
  bool ascii = false, bigEndian = false, sawEnd = false, sawFormat = false, faceList = false;
  std::vector<PlyProperty> vertexLayout, faceLayout;
  int coordinates = 0, vertexProperties = 0;
  std::string elementOrder;
  std::string element;
  std::uint64_t vertices = 0, faces = 0, vertexBytes = 0, faceBytes = 0;
  int lineNumber = 1;
  auto bad = [&](const std::string& why) {
    fail(ErrorKind::Input, path, ":", lineNumber, ": PLY header: ", why, " ('", line.substr(0, 60), "')");
  };
  for (int guard = 0; guard < 10000 && std::getline(in, line); ++guard) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream fields(line);
    std::string keyword, extra;
    fields >> keyword;
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      // A second format or vertex/face element: OpenMesh and this scan would each read a
      // different one (4e15 vertices for OpenMesh, 4 here: 15 GB, found by fuzz_mesh_loader).
      if (sawFormat) bad("a second format line");
      std::string format, version;
      fields >> format >> version;
      if ((format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") || version != "1.0" ||
          (fields >> extra))
        bad("unsupported format line");
      ascii = format == "ascii";
      bigEndian = format == "binary_big_endian";
      sawFormat = true;
    } else if (keyword == "element") {
      std::string countText;
      fields >> element >> countText;
      std::uint64_t count = 0;
      if (element.empty() || !parseUnsigned(countText, count) || (fields >> extra)) bad("bad element line");
      if ((element == "vertex" || element == "face") && ("," + elementOrder + ",").find("," + element + ",") != std::string::npos)
        bad("a second '" + element + "' element");
      if (element == "vertex") vertices = count;
      if (element == "face") faces = count;
      elementOrder += (elementOrder.empty() ? "" : ",") + element;
    } else if (keyword == "property") {
      if (element.empty()) bad("property before any element");
      std::string type, name;
      fields >> type;
      if (type == "list") {
        std::string countType, indexType;
        fields >> countType >> indexType >> name;
        if (!plyTypeSize(countType) || !plyTypeSize(indexType) || name.empty() || (fields >> extra)) bad("bad list property");
        PlyProperty property{indexType, countType, name, true};
        if (element == "vertex") vertexLayout.push_back(property);
        if (element == "face") {
          faceLayout.push_back(property);
          faceBytes += plyTypeSize(countType) + 3 * plyTypeSize(indexType);
          faceList = faceList || name == "vertex_indices" || name == "vertex_index";
        }
      } else {
        fields >> name;
        if (!plyTypeSize(type) || name.empty() || (fields >> extra)) bad("bad property");
        if (element == "face") faceLayout.push_back({type, "", name, false});
        if (element == "vertex") {
          vertexLayout.push_back({type, "", name, false});
          vertexBytes += plyTypeSize(type);
          coordinates += name == "x" || name == "y" || name == "z";
          ++vertexProperties;
        }
      }
    } else if (keyword == "end_header") {
      sawEnd = true;
      break;
    } else {
      bad("unknown keyword");
    }
  }
  if (!sawEnd) fail(ErrorKind::Input, path, ": PLY header has no end_header");
  if (!sawFormat) fail(ErrorKind::Input, path, ": PLY header has no format line");
  if (coordinates != 3) fail(ErrorKind::Input, path, ": PLY vertex element lacks x, y, z");
  if (!faceList) fail(ErrorKind::Input, path, ": PLY face element lacks a vertex_indices list");
  if (ascii) {
    vertexBytes = 6;
    faceBytes = 8;
  }
  checkDeclared(path, "vertices", vertices, std::max<std::uint64_t>(vertexBytes, 1), fileSize);
  checkDeclared(path, "faces", faces, std::max<std::uint64_t>(faceBytes, 1), fileSize);
  if (faces == 0) fail(ErrorKind::Input, path, ": no faces");
  if (!ascii) {
    // Elements other than vertex then face (before them, or between) cannot be skipped safely.
    if (elementOrder.rfind("vertex,face", 0) != 0)
      fail(ErrorKind::Input, path, ": binary PLY with elements '", elementOrder,
           "' is not supported (vertex, then face, first)");
    prescanBinaryPlyBody(in, path, bigEndian, vertices, vertexLayout, faces, faceLayout);
    return;
  }
  if (elementOrder != "vertex,face") return;
  // An ASCII body OpenMesh would choke on (it spent 74 s on one corrupt vertex line, found
  // by fuzz_mesh_loader): every vertex line holds its numbers, every face valid indices.
  std::uint64_t seenVertices = 0, seenFaces = 0;
  while (seenFaces < faces && std::getline(in, line)) {
    ++lineNumber;
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    std::string token;
    while (fields >> token) tokens.push_back(token);
    if (tokens.empty()) continue;
    if (seenVertices < vertices) {
      if (tokens.size() != static_cast<std::size_t>(vertexProperties)) bad("vertex line with the wrong number of values");
      for (const auto& t : tokens) {
        char* end = nullptr;
        const double value = std::strtod(t.c_str(), &end);
        if (*end != '\0' || !std::isfinite(value)) bad("vertex value that is not a finite number");
      }
      ++seenVertices;
      continue;
    }
    std::uint64_t corners = 0, index = 0;
    if (!parseUnsigned(tokens[0], corners) || corners < 3 || corners > std::max<std::uint64_t>(vertices, 3) ||
        tokens.size() < corners + 1)
      bad("face with a bad corner count");
    for (std::uint64_t k = 1; k <= corners; ++k)
      if (!parseUnsigned(tokens[k], index) || index >= vertices) bad("face with a missing or out-of-range vertex index");
    ++seenFaces;
  }
  if (seenFaces < faces) fail(ErrorKind::Input, path, ": truncated: ", seenFaces, " of ", faces, " faces present");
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
  std::uint64_t expectedTriangles = 0;
  if (ext == ".ply") {
    prescanPly(source, fileSize);
  } else if (ext == ".stl") {
    prescanStl(source, fileSize);
  } else {
    fail(ErrorKind::Input, source, ": unsupported mesh format '", ext, "' (OBJ, PLY, STL, OFF)");
  }
  return readWithOpenMesh(source, expectedTriangles);
}

}  // namespace aof
