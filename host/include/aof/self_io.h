// The self-occlusion file (.aofself, docs/FORMAT.md): a sidecar to the field, since it depends
// only on the mesh and its own settings (not on the field's ranges or preset), and an object
// whose field no receiver needs still shades itself. Little-endian header, A per shading
// vertex as unorm16, XXH3-64 checksum.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <aof/mesh.h>
#include <aof/self_occlusion.h>

namespace aof {

constexpr std::uint32_t kSelfFormatVersion = 1;
constexpr std::uint32_t kSelfHeaderBytes = 48;
constexpr std::uint32_t kMaxSelfVertices = 1u << 26;  // 128 MB of values: no mesh this tool reads has more

std::vector<std::uint8_t> encodeSelfOcclusion(const SelfOcclusion& file);
// Throws aof::Error (Input) naming the problem (magic, version, sizes, truncation, checksum).
SelfOcclusion decodeSelfOcclusion(const std::vector<std::uint8_t>& bytes, const std::string& name);
void writeSelfOcclusion(const std::string& path, const SelfOcclusion& file);  // atomically
SelfOcclusion readSelfOcclusion(const std::string& path);

// The sidecar's path beside a field file: "bunny.aof" -> "bunny.aofself".
std::string selfOcclusionPathFor(const std::string& fieldPath);

// Throws aof::Error (Input) unless `file` was baked from `mesh` (hash and shading vertices).
void checkSelfOcclusionMatches(const SelfOcclusion& file, const Mesh& mesh, std::size_t shadingVertexCount,
                               const std::string& name);

}  // namespace aof
