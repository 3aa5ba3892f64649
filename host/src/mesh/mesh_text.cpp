// The text mesh readers' shared pieces (mesh_text.h).
#include "mesh/mesh_text.h"

#include <aof/error.h>
#include "util/log.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <memory>

namespace aof::mesh_text {

namespace {

std::unique_ptr<std::FILE, int (*)(std::FILE*)> openForReading(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(ErrorKind::Input, path, ": cannot open (", std::strerror(errno), ")");
  return file;
}

std::string readBytes(std::FILE* file, std::uint64_t count, const std::string& path) {
  std::string contents(count, '\0');
  const std::size_t read = std::fread(contents.data(), 1, contents.size(), file);
  if (read != contents.size()) fail(ErrorKind::Input, path, ": read ", read, " of ", count, " bytes");
  return contents;
}

}  // namespace

void checkTextMeshSize(const std::string& path, std::uint64_t fileSize) {
  if (fileSize > kMaxTextMeshBytes)
    fail(ErrorKind::Input, path, ": ", fileSize, " bytes, more than the 1 GiB a text mesh may be (binary PLY or STL hold larger meshes)");
}

std::string readWholeFile(const std::string& path, std::uint64_t fileSize, bool text) {
  auto file = openForReading(path);
  if (text) {
    checkTextMeshSize(path, fileSize);
    // Gigabytes of NUL bytes named .obj were read whole before anything looked at them
    // (issue 15): a text format holds none, so the first 64 KiB are looked at first.
    char head[65536];
    const std::size_t got = std::fread(head, 1, std::min<std::uint64_t>(sizeof head, fileSize), file.get());
    if (const void* nul = std::memchr(head, '\0', got))
      fail(ErrorKind::Input, path, ": binary data in a text mesh file (a NUL byte at offset ",
           static_cast<const char*>(nul) - head, ")");
    std::rewind(file.get());
  }
  return readBytes(file.get(), fileSize, path);
}

std::string readFilePrefix(const std::string& path, std::uint64_t fileSize, std::uint64_t bytes) {
  return readBytes(openForReading(path).get(), std::min(fileSize, bytes), path);
}

bool Lines::next(std::string_view& line) {
  if (at_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', at_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(at_, end - at_);
  at_ = end + 1;
  ++number_;
  return true;
}

std::string_view Tokens::next() {
  while (at_ < line_.size() && isSpace(line_[at_])) ++at_;
  const std::size_t from = at_;
  while (at_ < line_.size() && !isSpace(line_[at_])) ++at_;
  return line_.substr(from, at_ - from);
}

bool parseCoordinate(std::string_view token, double& value) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);  // from_chars takes no '+'
  const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  return !token.empty() && error == std::errc() && ptr == token.data() + token.size() && std::isfinite(value) &&
         std::fabs(value) <= 1e30;
}

bool TriangleFans::add(const std::vector<std::uint32_t>& corners, Mesh& mesh) {
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    const std::array<std::uint32_t, 3> triangle{corners[0], corners[k], corners[k + 1]};
    ++triangles_;
    if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[0] == triangle[2]) {
      ++degenerate_;  // a corner repeated: no triangle (OpenMesh dropped these too)
      continue;
    }
    if (mesh.triangles.size() >= kMaxElements) return false;
    mesh.triangles.push_back(triangle);
  }
  return true;
}

void TriangleFans::finish(const std::string& path, const Mesh& mesh) const {
  if (triangles_ == 0) fail(ErrorKind::Input, path, ": no faces");
  if (mesh.triangles.empty()) fail(ErrorKind::Input, path, ": no faces could be read (all degenerate)");
  if (degenerate_ > 0)
    logWarning(path + ": " + std::to_string(degenerate_) + " of " + std::to_string(triangles_) +
               " triangles dropped by the reader (degenerate faces)");
}

}  // namespace aof::mesh_text
