// Internal: what the project's text mesh readers (obj_reader.cpp, off_reader.cpp) share: the
// file read whole, lines split into tokens without copies, coordinates parsed in double
// precision, and polygons fanned into triangles with repeated corners dropped.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <aof/mesh.h>

namespace aof::mesh_text {

// More vertices or triangles than this in one file is refused (a hostile count, not a mesh).
constexpr std::uint64_t kMaxElements = 100'000'000;

inline bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// A text mesh file (OBJ, OFF, ASCII PLY) is read whole, so its size is capped before anything is
// allocated: 1 GiB, like a glTF file, holds some 30 million OBJ vertices; larger meshes come
// as binary PLY or STL. (A valid header followed by gigabytes of junk was read whole.)
constexpr std::uint64_t kMaxTextMeshBytes = 1ull << 30;
// Refuses (aof::Error, Input) a text mesh file larger than that.
void checkTextMeshSize(const std::string& path, std::uint64_t fileSize);

// The whole of a regular file of fileSize bytes; throws aof::Error (Input) naming it. With
// `text`, a file over kMaxTextMeshBytes, or a NUL byte in its first 64 KiB, is refused before
// the whole is allocated.
std::string readWholeFile(const std::string& path, std::uint64_t fileSize, bool text = false);
// Its first `bytes` bytes (at most the file).
std::string readFilePrefix(const std::string& path, std::uint64_t fileSize, std::uint64_t bytes);

// The text without a leading UTF-8 byte order mark (editors on Windows write one; it made
// an OBJ's first vertex line unreadable, so that every index was off by one).
inline std::string_view withoutByteOrderMark(std::string_view text) {
  return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

// Lines of a text, one at a time, numbered from 1.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  // The next line (without its '\n'), false at the end.
  bool next(std::string_view& line);
  std::uint64_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
  std::uint64_t number_ = 0;
};

// Whitespace-separated tokens of one line, from offset `from`.
class Tokens {
 public:
  explicit Tokens(std::string_view line, std::size_t from = 0) : line_(line), at_(from) {}
  std::string_view next();  // empty at the end of the line

 private:
  std::string_view line_;
  std::size_t at_;
};

// A whole token as a finite coordinate of magnitude at most 1e30.
bool parseCoordinate(std::string_view token, double& value);

// Polygons as fans of triangles (as OpenMesh's TriMesh triangulates them); a triangle with a
// repeated corner is counted and dropped.
class TriangleFans {
 public:
  // Appends the fan of `corners` (at least 3) to mesh.triangles; false when the file would
  // exceed kMaxElements triangles.
  bool add(const std::vector<std::uint32_t>& corners, Mesh& mesh);
  // Throws when the file had no faces or only degenerate ones; warns of those dropped.
  void finish(const std::string& path, const Mesh& mesh) const;

 private:
  std::uint64_t triangles_ = 0, degenerate_ = 0;
};

}  // namespace aof::mesh_text
