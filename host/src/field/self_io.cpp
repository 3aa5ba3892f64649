#include <aof/error.h>
#include <aof/self_io.h>
#include "util/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <xxhash.h>

namespace aof {
namespace {

constexpr char kSelfMagic[8] = {'A', 'O', 'F', 'S', 'E', 'L', 'F', '\x1a'};
constexpr std::size_t kChecksumBytes = 8;

template <typename T>
void put(std::vector<std::uint8_t>& out, T value) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

template <typename T>
T get(const std::vector<std::uint8_t>& bytes, std::size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

}  // namespace

std::vector<std::uint8_t> encodeSelfOcclusion(const SelfOcclusion& file) {
  AOF_CHECK(file.occlusion.size() <= kMaxSelfVertices);
  std::vector<std::uint8_t> out(kSelfMagic, kSelfMagic + sizeof kSelfMagic);
  put<std::uint32_t>(out, kSelfFormatVersion);
  put<std::uint32_t>(out, kSelfHeaderBytes);
  put<std::uint64_t>(out, file.meshHash);
  put<std::uint32_t>(out, file.meshTriangles);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(file.occlusion.size()));
  put<std::uint32_t>(out, file.coverageFaceSize);
  put<float>(out, file.offset);
  AOF_CHECK(file.backOcclusion.empty() || file.backOcclusion.size() == file.occlusion.size());
  put<std::uint32_t>(out, file.backOcclusion.empty() ? 1u : 2u);
  out.resize(kSelfHeaderBytes, 0);  // reserved, zero
  for (const auto* side : {&file.occlusion, &file.backOcclusion})
    for (float A : *side)
      put<std::uint16_t>(out, static_cast<std::uint16_t>(std::lround(std::clamp(A, 0.0f, 1.0f) * 65535.0f)));
  put<std::uint64_t>(out, XXH3_64bits(out.data(), out.size()));
  return out;
}

SelfOcclusion decodeSelfOcclusion(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  if (bytes.size() < kSelfHeaderBytes + kChecksumBytes)
    fail(ErrorKind::Input, name, ": truncated self-occlusion file (", bytes.size(), " bytes; header and checksum need ",
         kSelfHeaderBytes + kChecksumBytes, ")");
  if (std::memcmp(bytes.data(), kSelfMagic, sizeof kSelfMagic) != 0)
    fail(ErrorKind::Input, name, ": not an aofield self-occlusion file (bad magic)");
  const auto version = get<std::uint32_t>(bytes, 8);
  if (version != kSelfFormatVersion)
    fail(ErrorKind::Input, name, ": unsupported self-occlusion format version ", version, " (this build reads ",
         kSelfFormatVersion, ")");
  const auto headerBytes = get<std::uint32_t>(bytes, 12);
  if (headerBytes != kSelfHeaderBytes)
    fail(ErrorKind::Input, name, ": header size ", headerBytes, " (expected ", kSelfHeaderBytes, ")");
  SelfOcclusion file;
  file.meshHash = get<std::uint64_t>(bytes, 16);
  file.meshTriangles = get<std::uint32_t>(bytes, 24);
  const auto count = get<std::uint32_t>(bytes, 28);
  file.coverageFaceSize = get<std::uint32_t>(bytes, 32);
  file.offset = get<float>(bytes, 36);
  const auto sides = get<std::uint32_t>(bytes, 40);
  if (count > kMaxSelfVertices)
    fail(ErrorKind::Input, name, ": ", count, " shading vertices (at most ", kMaxSelfVertices, ")");
  if (sides != 1 && sides != 2) fail(ErrorKind::Input, name, ": ", sides, " sides (1 or 2)");
  if (get<std::uint32_t>(bytes, 44) != 0) fail(ErrorKind::Input, name, ": reserved header bytes 44..47 are not zero");
  const std::uint64_t expected = kSelfHeaderBytes + 2ull * count * sides + kChecksumBytes;
  if (bytes.size() != expected)
    fail(ErrorKind::Input, name,
         bytes.size() < expected ? ": truncated self-occlusion file (" : ": trailing bytes in self-occlusion file (",
         bytes.size(), " bytes, expected ", expected, " for ", count, " vertices)");
  if (XXH3_64bits(bytes.data(), bytes.size() - kChecksumBytes) != get<std::uint64_t>(bytes, bytes.size() - kChecksumBytes))
    fail(ErrorKind::Input, name, ": checksum mismatch (file corrupted)");
  if (!(file.coverageFaceSize >= 4 && file.coverageFaceSize <= 64) ||
      !(file.offset > 0.0f && file.offset <= 0.1f))
    fail(ErrorKind::Input, name, ": invalid settings (depth cube ", file.coverageFaceSize, ", offset ",
         file.offset, ")");
  file.occlusion.resize(count);
  for (std::uint32_t i = 0; i < count; ++i)
    file.occlusion[i] = get<std::uint16_t>(bytes, kSelfHeaderBytes + 2ull * i) / 65535.0f;
  if (sides == 2) {
    file.backOcclusion.resize(count);
    for (std::uint32_t i = 0; i < count; ++i)
      file.backOcclusion[i] = get<std::uint16_t>(bytes, kSelfHeaderBytes + 2ull * (count + i)) / 65535.0f;
  }
  return file;
}

void writeSelfOcclusion(const std::string& path, const SelfOcclusion& file) {
  const auto bytes = encodeSelfOcclusion(file);
  writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

SelfOcclusion readSelfOcclusion(const std::string& path) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) fail(ErrorKind::Input, path, ": cannot read self-occlusion file (", error.message(), ")");
  if (size > kSelfHeaderBytes + 4ull * kMaxSelfVertices + kChecksumBytes)
    fail(ErrorKind::Input, path, ": ", size, " bytes is larger than any valid self-occlusion file");
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes(size);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    fail(ErrorKind::Input, path, ": cannot read self-occlusion file");
  return decodeSelfOcclusion(bytes, path);
}

std::string selfOcclusionPathFor(const std::string& fieldPath) {
  return std::filesystem::path(fieldPath).replace_extension(".aofself").string();
}

void checkSelfOcclusionMatches(const SelfOcclusion& file, const Mesh& mesh, std::size_t shadingVertexCount,
                               const std::string& name) {
  if (file.meshHash != meshHash(mesh))
    fail(ErrorKind::Input, name, ": baked from another mesh than ", mesh.source);
  if (file.occlusion.size() != shadingVertexCount)
    fail(ErrorKind::Input, name, ": ", file.occlusion.size(), " shading vertices, but ", mesh.source, " has ",
         shadingVertexCount);
}

}  // namespace aof
