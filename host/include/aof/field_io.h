// The .aof field file (docs/FORMAT.md): little-endian header, payload, XXH3-64 checksum.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <aof/field.h>

namespace aof {

// Version 2 added a sheet's normal, version 3 the payload's third plane (C1, the direction
// model's drift), version 4 a sheet's region and layers, version 5 the drift's scale, version 6
// the Omega model's second near term (plane 4, e) and its near scale; older versions still read
// (C1 = 0 in versions 1 and 2, the drift 1 / (1 + r) in 3 and 4, the near term d / r and e = 0
// before 6).
constexpr std::uint32_t kFieldFormatVersion = 6;
constexpr std::uint32_t kFieldHeaderBytes = 144;
// A layered sheet's most layers and edges per layer (docs/FORMAT.md).
constexpr std::uint32_t kMaxFieldLayers = 4;
constexpr std::uint32_t kMaxFieldLayerEdges = 32;
constexpr std::uint32_t kMaxFieldFaceSize = 1024;

// Serialises a field; fp16 rounds every payload value to the nearest half (throws
// aof::Error (Usage) if one is not representable).
std::vector<std::uint8_t> encodeField(const Field& field, PayloadFormat format);

// Parses and validates a field file's bytes; `name` is used in messages. Throws aof::Error
// (Input) naming the problem: magic, version, sizes, truncation, checksum, non-finite values.
Field decodeField(const std::vector<std::uint8_t>& bytes, const std::string& name, PayloadFormat* format = nullptr);

// Writes atomically: a temporary file beside the target, then rename.
void writeField(const std::string& path, const Field& field, PayloadFormat format);
// Writes fp16 where it holds every payload value, else fp32 (`aof bake`'s default payload);
// returns the format written and, where it fell back, why (encodeField's message) in *fallback.
PayloadFormat writeFieldCompact(const std::string& path, const Field& field, std::string* fallback = nullptr);
Field readField(const std::string& path, PayloadFormat* format = nullptr);

}  // namespace aof
