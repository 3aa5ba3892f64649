// PLY in one pass over the file read whole: the header's elements and properties, then each
// element's items in the declared order, text parsed in double precision and binary scalars
// widened exactly, so that coordinates arrive as the file stores them (OpenMesh's reader
// rounds them to float: 0.07 at an offset of 1e6). Every count is checked against the file's
// size before anything is allocated for it; the header rules are those fuzz_mesh_loader
// found OpenMesh needing (a second format line, a second vertex or face element, a property
// before any element).
#include "mesh/ply_reader.h"

#include <aof/error.h>

#include "mesh/mesh_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <vector>

namespace aof {
namespace {

using mesh_text::kMaxElements;
// A list property longer than this is refused (a hostile count, not a polygon).
constexpr std::uint64_t kMaxListLength = 1'000'000;
// The header is looked for in the file's first bytes (a longer header is refused as cut off).
constexpr std::uint64_t kHeaderPrefixBytes = 16ull << 20;

const bool kHostLittleEndian = [] {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}();

std::uint64_t typeSize(std::string_view type) {
  static const std::pair<const char*, std::uint64_t> sizes[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;
}

// A scalar of `type`, or a list of them after a count of `countType`.
struct Property {
  std::string type, countType, name;
  bool list = false;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  bool ascii = false, bigEndian = false;
  std::vector<Element> elements;
  std::size_t bodyOffset = 0;
  std::uint64_t bodyLine = 0;  // the body's first line number (ASCII messages)
};

bool parseUnsigned(std::string_view token, std::uint64_t& value) {
  if (token.empty() || token.size() > 19) return false;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return error == std::errc() && end == token.data() + token.size();
}

Header readHeader(const std::string& path, std::string_view text) {
  Header header;
  std::uint64_t lineNumber = 0;
  std::size_t at = 0;
  std::string_view line;
  auto nextLine = [&] {
    if (at >= text.size()) return false;
    const std::size_t end = std::min(text.find('\n', at), text.size());
    line = text.substr(at, end - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at = end + 1;
    ++lineNumber;
    return true;
  };
  auto bad = [&](const std::string& why) {
    fail(ErrorKind::Input, path, ":", lineNumber, ": PLY header: ", why, " ('", std::string(line.substr(0, 60)), "')");
  };
  if (!nextLine() || line.rfind("ply", 0) != 0) fail(ErrorKind::Input, path, ": not a PLY file (no 'ply' magic)");
  bool sawFormat = false, sawEnd = false;
  while (nextLine()) {  // bounded by the file: any number of comment lines
    mesh_text::Tokens tokens(line);
    const std::string_view keyword = tokens.next();
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (sawFormat) bad("a second format line");
      const std::string_view format = tokens.next(), version = tokens.next();
      if ((format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") || version != "1.0" ||
          !tokens.next().empty())
        bad("unsupported format line");
      header.ascii = format == "ascii";
      header.bigEndian = format == "binary_big_endian";
      sawFormat = true;
    } else if (keyword == "element") {
      Element element;
      element.name = std::string(tokens.next());
      if (element.name.empty() || !parseUnsigned(tokens.next(), element.count) || !tokens.next().empty())
        bad("bad element line");
      for (const Element& earlier : header.elements)
        if ((element.name == "vertex" || element.name == "face") && earlier.name == element.name)
          bad("a second '" + element.name + "' element");
      header.elements.push_back(element);
    } else if (keyword == "property") {
      if (header.elements.empty()) bad("property before any element");
      Property property;
      const std::string_view type = tokens.next();
      if (type == "list") {
        property.list = true;
        property.countType = std::string(tokens.next());
        property.type = std::string(tokens.next());
        property.name = std::string(tokens.next());
        if (!typeSize(property.countType) || !typeSize(property.type) || property.name.empty() || !tokens.next().empty())
          bad("bad list property");
      } else {
        property.type = std::string(type);
        property.name = std::string(tokens.next());
        if (!typeSize(property.type) || property.name.empty() || !tokens.next().empty()) bad("bad property");
      }
      header.elements.back().properties.push_back(property);
    } else if (keyword == "end_header") {
      sawEnd = true;
      break;
    } else {
      bad("unknown keyword");
    }
  }
  if (!sawEnd) fail(ErrorKind::Input, path, ": PLY header has no end_header");
  if (!sawFormat) fail(ErrorKind::Input, path, ": PLY header has no format line");
  header.bodyOffset = std::min(at, text.size());
  header.bodyLine = lineNumber + 1;
  return header;
}

// The most bytes one binary item of `element` can take: a list at most as long as its count
// type can say (uchar: 255 entries) and the reader accepts (kMaxListLength).
std::uint64_t maximumItemBytes(const Element& element) {
  std::uint64_t bytes = 0;
  for (const Property& property : element.properties) {
    std::uint64_t item = typeSize(property.type);
    if (property.list) {
      const std::uint64_t countBytes = typeSize(property.countType);
      const bool signedCount = property.countType == "char" || property.countType == "int8" ||
                               property.countType == "short" || property.countType == "int16";
      const std::uint64_t longest =
          countBytes > 2 ? kMaxListLength : ((countBytes == 1 ? 255u : 65535u) >> (signedCount ? 1 : 0));
      item = countBytes + longest * item;
    }
    bytes += item;
  }
  return bytes;
}

// The smallest size an item of `element` can have in the body: two bytes a value in text (a
// digit and a separator or the newline), its bytes in binary.
std::uint64_t minimumItemBytes(const Element& element, bool ascii) {
  std::uint64_t bytes = 0;
  for (const Property& property : element.properties)
    bytes += ascii ? 2 : typeSize(property.list ? property.countType : property.type);
  return bytes;
}

// The body's values one at a time, as doubles: tokens of one line per item in text, scalars
// of the declared type and byte order in binary.
class BodyReader {
 public:
  BodyReader(const std::string& path, std::string_view body, const Header& header)
      : path_(path), body_(body), header_(header), lineNumber_(header.bodyLine - 1) {}

  // Starts item `index` of element `element` (a new line in text; blank lines skipped).
  void beginItem(const Element& element, std::uint64_t index) {
    element_ = &element;
    index_ = index;
    if (!header_.ascii) return;
    do {
      if (at_ >= body_.size()) fail(ErrorKind::Input, path_, ": truncated: ", element.name, " ", index, " of ", element.count);
      const std::size_t end = std::min(body_.find('\n', at_), body_.size());
      line_ = body_.substr(at_, end - at_);
      at_ = end + 1;
      ++lineNumber_;
      tokens_ = mesh_text::Tokens(line_);
      rest_ = tokens_;
    } while (rest_.next().empty());
  }

  // Ends the item: in text, its line must hold nothing more.
  void endItem() {
    if (header_.ascii && !tokens_.next().empty()) badLine("more values than the header declares");
  }

  double value(const std::string& type) {
    if (header_.ascii) {
      const std::string_view token = tokens_.next();
      if (token.empty()) badLine("fewer values than the header declares");
      double value = 0.0;
      if (!mesh_text::parseCoordinate(token, value)) badLine("a value that is not a finite number");
      return value;
    }
    return binaryValue(type);
  }

  [[noreturn]] void badLine(const std::string& why) const {
    fail(ErrorKind::Input, path_, ":", lineNumber_, ": ", element_->name, " ", index_, ": ", why, " ('",
         std::string(line_.substr(0, 60)), "')");
  }
  bool ascii() const { return header_.ascii; }

 private:
  double binaryValue(const std::string& type) {
    const std::uint64_t size = typeSize(type);
    if (body_.size() - at_ < size)
      fail(ErrorKind::Input, path_, ": truncated: ", element_->name, " ", index_, " of ", element_->count);
    unsigned char bytes[8] = {};
    std::memcpy(bytes, body_.data() + at_, size);
    at_ += size;
    if (header_.bigEndian == kHostLittleEndian) std::reverse(bytes, bytes + size);
    auto as = [&](auto typed) {
      std::memcpy(&typed, bytes, sizeof typed);
      return static_cast<double>(typed);
    };
    if (type == "char" || type == "int8") return as(std::int8_t{});
    if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
    if (type == "short" || type == "int16") return as(std::int16_t{});
    if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
    if (type == "int" || type == "int32") return as(std::int32_t{});
    if (type == "uint" || type == "uint32") return as(std::uint32_t{});
    if (type == "float" || type == "float32") return as(float{});
    return as(double{});
  }

  const std::string& path_;
  std::string_view body_;
  const Header& header_;
  std::size_t at_ = 0;
  std::uint64_t lineNumber_;
  std::string_view line_;
  mesh_text::Tokens tokens_{std::string_view()}, rest_{std::string_view()};
  const Element* element_ = nullptr;
  std::uint64_t index_ = 0;
};

}  // namespace

Mesh readPly(const std::string& path, std::uint64_t fileSize) {
  // The header first. A text PLY is capped as OBJ and OFF are; a binary one (how larger meshes
  // come) is read only as far as its header's elements can reach, so that a valid header
  // followed by gigabytes of anything reads those gigabytes no more (issue 15 item 8).
  std::string text = mesh_text::readFilePrefix(path, fileSize, kHeaderPrefixBytes);
  Header header = readHeader(path, text);
  if (header.ascii) mesh_text::checkTextMeshSize(path, fileSize);
  if (text.size() < fileSize) {
    std::uint64_t reach = header.ascii ? fileSize : header.bodyOffset;
    for (const Element& element : header.elements) {
      if (reach >= fileSize) break;
      const std::uint64_t item = maximumItemBytes(element);
      if (element.count && item > (fileSize - reach) / element.count)
        reach = fileSize;
      else
        reach += element.count * item;
    }
    text = mesh_text::readFilePrefix(path, fileSize, std::max<std::uint64_t>(reach, text.size()));
    header = readHeader(path, text);
  }
  const Element* vertexElement = nullptr;
  const Element* faceElement = nullptr;
  for (const Element& element : header.elements) {
    if (element.name == "vertex") vertexElement = &element;
    if (element.name == "face") faceElement = &element;
    const std::uint64_t available = text.size() - header.bodyOffset;
    if (element.count > kMaxElements ||
        (element.count > 0 && element.properties.empty()) ||
        element.count * std::max<std::uint64_t>(minimumItemBytes(element, header.ascii), 1) > available)
      fail(ErrorKind::Input, path, ": declares ", element.count, " ", element.name == "vertex" ? "vertices" : element.name == "face" ? "faces" : element.name + " items",
           " but the file holds only ", available, " bytes after its header");
  }
  int coordinates = 0;
  if (vertexElement)
    for (const Property& property : vertexElement->properties)
      coordinates += !property.list && (property.name == "x" || property.name == "y" || property.name == "z");
  if (coordinates != 3) fail(ErrorKind::Input, path, ": PLY vertex element lacks x, y, z");
  bool faceList = false;
  if (faceElement)
    for (const Property& property : faceElement->properties)
      faceList = faceList || (property.list && (property.name == "vertex_indices" || property.name == "vertex_index"));
  if (!faceList) fail(ErrorKind::Input, path, ": PLY face element lacks a vertex_indices list");
  if (faceElement->count == 0) fail(ErrorKind::Input, path, ": no faces");

  Mesh mesh;
  mesh.source = path;
  const std::uint64_t vertices = vertexElement->count;
  mesh.positions.assign(vertices, glm::dvec3(0.0));
  mesh_text::TriangleFans fans;
  BodyReader body(path, std::string_view(text).substr(header.bodyOffset), header);
  std::vector<std::uint32_t> corners;
  for (const Element& element : header.elements) {
    const bool isVertex = &element == vertexElement, isFace = &element == faceElement;
    for (std::uint64_t item = 0; item < element.count; ++item) {
      body.beginItem(element, item);
      for (const Property& property : element.properties) {
        if (!property.list) {
          const double value = body.value(property.type);
          if (!isVertex) continue;
          if (!std::isfinite(value) || std::fabs(value) > 1e30) {
            if (body.ascii()) body.badLine("a non-finite or huge " + property.name);
            fail(ErrorKind::Input, path, ": vertex ", item, " has a non-finite ", property.name);
          }
          if (property.name == "x") mesh.positions[item].x = value;
          if (property.name == "y") mesh.positions[item].y = value;
          if (property.name == "z") mesh.positions[item].z = value;
          continue;
        }
        const double count = body.value(property.countType);
        const bool indices = isFace && (property.name == "vertex_indices" || property.name == "vertex_index");
        if (!(count >= 0.0) || count != std::floor(count) || count > static_cast<double>(kMaxListLength) ||
            (indices && (count < 3.0 || count > std::max<double>(vertices, 3.0)))) {
          if (body.ascii()) body.badLine("a bad " + property.name + " count");
          fail(ErrorKind::Input, path, ": ", element.name, " ", item, " has a bad ", property.name, " count ", count);
        }
        corners.clear();
        for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(count); ++k) {
          const double index = body.value(property.type);
          if (!indices) continue;
          if (!(index >= 0.0 && index < static_cast<double>(vertices)) || index != std::floor(index)) {
            if (body.ascii()) body.badLine("a missing or out-of-range vertex index");
            fail(ErrorKind::Input, path, ": face ", item, " has an out-of-range vertex index ", index);
          }
          corners.push_back(static_cast<std::uint32_t>(index));
        }
        if (indices && !fans.add(corners, mesh))
          fail(ErrorKind::Input, path, ": more than ", kMaxElements, " triangles");
      }
      body.endItem();
    }
  }
  fans.finish(path, mesh);
  return mesh;
}

}  // namespace aof
