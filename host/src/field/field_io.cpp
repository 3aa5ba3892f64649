#include <aof/error.h>
#include <aof/field_io.h>
#include "bake/bake_settings_table.h"
#include "util/atomic_file.h"
#include "util/kernel_math.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <type_traits>

#include <xxhash.h>
#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the field format is little-endian");

namespace aof {
static_assert(aof::kCentreDriftScale == static_cast<float>(AOF_CENTRE_DRIFT_SCALE),
              "the field's default drift scale is the bake's");
static_assert(aof::kCentreDriftFarScale == static_cast<float>(AOF_CENTRE_DRIFT_FAR_SCALE),
              "the second drift's reach is the bake's");
static_assert(aof::kOmegaNearScale == static_cast<float>(AOF_OMEGA_NEAR_SCALE),
              "the field's default near scale is the bake's");

namespace {

constexpr char kMagic[8] = {'A', 'O', 'F', 'I', 'E', 'L', 'D', '\x1a'};
constexpr std::size_t kChecksumBytes = 8;

// From version 4 the payload is followed by a sheet's region (an edge count, the half-thickness
// (f32), then (ax, ay, bx, by) fp32 per edge) and by a layer count and, for a layered sheet, the
// layers' normal and per layer its offset, half-thickness, edge count and edges. The largest:
constexpr std::uint64_t kLargestSheetSectionBytes =
    8 + 16 * AOF_SHEET_MAX_EDGES + 4 + 12 + kMaxFieldLayers * (12 + 16 * kMaxFieldLayerEdges);

// Values per texel in a file of `version`: planes 2 and 3 (C1, d) came with version 3, plane 4
// (e) with version 6.
std::uint64_t texelValuesFor(std::uint32_t version) {
  return version >= 6 ? kTexelValues : (version >= 3 ? 11u : 7u);
}

std::uint64_t payloadBytesFor(std::uint32_t faceSize, PayloadFormat format, std::uint32_t version) {
  const std::uint64_t values = texelValuesFor(version) * 6ull * faceSize * faceSize;
  return values * (format == PayloadFormat::Float16 ? 2u : 4u);
}

class ByteWriter {
 public:
  template <typename T>
  void put(T value) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    data.insert(data.end(), bytes, bytes + sizeof(T));
  }
  template <typename T>
  void putAt(std::size_t offset, const T& value) {
    std::memcpy(data.data() + offset, &value, sizeof(T));
  }
  std::vector<std::uint8_t> data;
};

class ByteReader {
 public:
  ByteReader(const std::vector<std::uint8_t>& bytes, std::size_t offset) : bytes_(bytes), at_(offset) {}
  template <typename T>
  T get() {
    T value;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  template <typename T>
  T getAt(std::size_t offset) const {
    T value;
    std::memcpy(&value, bytes_.data() + offset, sizeof(T));
    return value;
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t at_;
};

}  // namespace

std::vector<std::uint8_t> encodeField(const Field& field, PayloadFormat format) {
  AOF_CHECK(field.faceSize >= 1 && field.faceSize <= kMaxFieldFaceSize);
  AOF_CHECK(field.abcr0.size() == 4ull * field.texelCount());
  AOF_CHECK(field.C0.size() == 3ull * field.texelCount());
  AOF_CHECK(field.C1.size() == 3ull * field.texelCount());
  AOF_CHECK(field.d.size() == field.texelCount());
  AOF_CHECK(field.e.size() == field.texelCount());
  AOF_CHECK(field.C2.size() == 3ull * field.texelCount());
  AOF_CHECK(field.sheetEdges.size() <= AOF_SHEET_MAX_EDGES);
  AOF_CHECK(field.sheetEdges.empty() || field.sheetNormal != glm::vec3(0.0f));
  ByteWriter out;
  out.data.assign(kFieldHeaderBytes, 0);  // reserved bytes stay zero
  out.putAt(0, kMagic);
  out.putAt<std::uint32_t>(8, kFieldFormatVersion);
  out.putAt<std::uint32_t>(12, kFieldHeaderBytes);
  out.putAt<std::uint32_t>(20, static_cast<std::uint32_t>(format));
  out.putAt<double>(24, field.centre.x);
  out.putAt<double>(32, field.centre.y);
  out.putAt<double>(40, field.centre.z);
  out.putAt<double>(48, field.boundingRadius);
  out.putAt<float>(64, field.A0);
  out.putAt<std::uint32_t>(92, field.meshTriangles);
  out.putAt<std::uint64_t>(96, field.meshHash);
  out.putAt<std::uint64_t>(104, payloadBytesFor(field.faceSize, format, kFieldFormatVersion));
  AOF_CHECK(field.centreDriftScale >= 0.0f && field.centreDriftScale <= 1.0f);
  out.putAt<float>(136, field.centreDriftScale);
  AOF_CHECK(field.omegaNearScale >= 0.0f && field.omegaNearScale <= 1.0f);
  out.putAt<float>(140, field.omegaNearScale);
  out.putAt<float>(124, field.sheetNormal.x);
  out.putAt<float>(128, field.sheetNormal.y);
  out.putAt<float>(132, field.sheetNormal.z);
  // The bake's settings where the settings table puts them (bake_settings_table.h).
  const BakeSettings settings = bakeSettingsOf(field);
  forEachBakeSetting(settings, [&](const BakeSettingInfo& info, const auto& member) {
    if (info.headerOffset != 0) out.putAt(info.headerOffset, storedSetting(member));
  });
  auto putValue = [&](float value, const char* what, std::size_t index) {
    if (format == PayloadFormat::Float16) {
      const std::uint16_t half = glm::packHalf1x16(value);
      if (!std::isfinite(glm::unpackHalf1x16(half)))
        fail(ErrorKind::Usage, what, "[", index, "] = ", value, " is not representable in fp16");
      out.put<std::uint16_t>(half);
    } else {
      out.put<float>(value);
    }
  };
  for (std::size_t i = 0; i < field.abcr0.size(); ++i) putValue(field.abcr0[i], "a,b,c,r0", i);
  for (std::size_t i = 0; i < field.C0.size(); ++i) putValue(field.C0[i], "C0", i);
  for (std::size_t i = 0; i < field.C1.size(); ++i) putValue(field.C1[i], "C1", i);
  for (std::size_t i = 0; i < field.d.size(); ++i) putValue(field.d[i], "d", i);
  for (std::size_t i = 0; i < field.e.size(); ++i) putValue(field.e[i], "e", i);
  for (std::size_t i = 0; i < field.C2.size(); ++i) putValue(field.C2[i], "C2", i);
  out.put<std::uint32_t>(static_cast<std::uint32_t>(field.sheetEdges.size()));
  out.put<float>(field.sheetNormal == glm::vec3(0.0f) ? 0.0f : std::max(field.sheetHalfThickness, 0.0f));
  for (const glm::vec4& edge : field.sheetEdges)
    for (int k = 0; k < 4; ++k) out.put<float>(edge[k]);
  AOF_CHECK(field.layers.empty() || (field.sheetNormal == glm::vec3(0.0f) && field.layers.size() >= 2 &&
                                     field.layers.size() <= kMaxFieldLayers));
  out.put<std::uint32_t>(static_cast<std::uint32_t>(field.layers.size()));
  if (!field.layers.empty()) {
    for (int k = 0; k < 3; ++k) out.put<float>(field.layerNormal[k]);
    for (const FieldLayer& layer : field.layers) {
      AOF_CHECK(layer.edges.size() >= 3 && layer.edges.size() <= kMaxFieldLayerEdges);
      out.put<float>(layer.offset);
      out.put<float>(layer.halfThickness);
      out.put<std::uint32_t>(static_cast<std::uint32_t>(layer.edges.size()));
      for (const glm::vec4& edge : layer.edges)
        for (int k = 0; k < 4; ++k) out.put<float>(edge[k]);
    }
  }
  out.put<std::uint64_t>(XXH3_64bits(out.data.data(), out.data.size()));
  return std::move(out.data);
}

Field decodeField(const std::vector<std::uint8_t>& bytes, const std::string& name, PayloadFormat* formatOut) {
  const std::size_t minimum = 128 + kChecksumBytes;  // the smallest header (version 1)
  if (bytes.size() < minimum)
    fail(ErrorKind::Input, name, ": truncated field file (", bytes.size(), " bytes; header and checksum need ", minimum,
         ")");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail(ErrorKind::Input, name, ": not an aofield file (bad magic)");
  ByteReader in(bytes, sizeof kMagic);
  const auto version = in.get<std::uint32_t>();
  if (version < 1 || version > kFieldFormatVersion)
    fail(ErrorKind::Input, name, ": unsupported field format version ", version, " (this build reads 1 to ",
         kFieldFormatVersion, ")");
  const std::uint32_t expectedHeader = version == 1 ? 128u : kFieldHeaderBytes;
  const auto headerBytes = in.get<std::uint32_t>();
  if (headerBytes != expectedHeader)
    fail(ErrorKind::Input, name, ": header size ", headerBytes, " (expected ", expectedHeader, " for version ",
         version, ")");
  if (bytes.size() < headerBytes + kChecksumBytes)
    fail(ErrorKind::Input, name, ": truncated field file (", bytes.size(), " bytes; header and checksum need ",
         headerBytes + kChecksumBytes, ")");
  Field field;
  field.fileVersion = version;
  // The bake's settings where the settings table puts them (bake_settings_table.h).
  BakeSettings settings;
  forEachBakeSetting(settings, [&](const BakeSettingInfo& info, auto& member) {
    if (info.headerOffset == 0) return;
    using Member = std::decay_t<decltype(member)>;
    const auto value = in.getAt<StoredSetting<Member>>(info.headerOffset);
    if constexpr (std::is_same_v<Member, bool> || std::is_enum_v<Member>)
      if (value > 1)
        fail(ErrorKind::Input, name, ": unknown ", info.key, " ", value,
             info.kind == SettingKind::Decimater ? " (0 OpenMesh, 1 meshoptimizer)" : " (0 or 1)");
    member = static_cast<Member>(value);
  });
  field.faceSize = settings.faceSize;
  field.rNear = settings.rNear;
  field.rFar = settings.rFar;
  field.p = settings.p;
  field.bake = settings.sampling;  // lod: 0 in files from before levels of detail
  if (field.faceSize < 1 || field.faceSize > kMaxFieldFaceSize)
    fail(ErrorKind::Input, name, ": face size ", field.faceSize, " outside [1, ", kMaxFieldFaceSize, "]");
  const auto formatCode = in.getAt<std::uint32_t>(20);
  if (formatCode > 1) fail(ErrorKind::Input, name, ": unknown payload format ", formatCode);
  const auto format = static_cast<PayloadFormat>(formatCode);
  field.centre.x = in.getAt<double>(24);
  field.centre.y = in.getAt<double>(32);
  field.centre.z = in.getAt<double>(40);
  field.boundingRadius = in.getAt<double>(48);
  field.A0 = in.getAt<float>(64);
  field.meshTriangles = in.getAt<std::uint32_t>(92);
  field.meshHash = in.getAt<std::uint64_t>(96);
  const auto payloadBytes = in.getAt<std::uint64_t>(104);
  if (version >= 2) {
    field.sheetNormal.x = in.getAt<float>(124);
    field.sheetNormal.y = in.getAt<float>(128);
    field.sheetNormal.z = in.getAt<float>(132);
    const float length = glm::length(field.sheetNormal);
    if (!(field.sheetNormal == glm::vec3(0.0f) || std::fabs(length - 1.0f) < 1e-4f))
      fail(ErrorKind::Input, name, ": invalid sheet normal (", field.sheetNormal.x, ", ", field.sheetNormal.y, ", ",
           field.sheetNormal.z, "): neither 0 nor unit");
  }
  // Version 5's drift scale; 0, the drift of versions 3 and 4, before (and in a file re-encoded
  // from one of them).
  field.centreDriftScale = version >= 5 ? in.getAt<float>(136) : 0.0f;
  if (!(field.centreDriftScale >= 0.0f && field.centreDriftScale <= 1.0f))
    fail(ErrorKind::Input, name, ": invalid centre drift scale ", field.centreDriftScale, " (0 to 1)");
  // Version 6's near scale; 0, the near variable 1 / r of versions 3 to 5, before.
  field.omegaNearScale = version >= 6 ? in.getAt<float>(140) : 0.0f;
  if (!(field.omegaNearScale >= 0.0f && field.omegaNearScale <= 1.0f))
    fail(ErrorKind::Input, name, ": invalid Omega near scale ", field.omegaNearScale, " (0 to 1)");
  const std::uint64_t expectedPayload = payloadBytesFor(field.faceSize, format, version);
  if (payloadBytes != expectedPayload)
    fail(ErrorKind::Input, name, ": payload size ", payloadBytes, " does not match face size ", field.faceSize, " (",
         expectedPayload, ")");
  // Version 4's sheet section, read with a bound before every step (counts first, so that
  // nothing is allocated for a hostile one).
  std::uint64_t at = headerBytes + expectedPayload;
  const std::uint64_t end = bytes.size() >= kChecksumBytes ? bytes.size() - kChecksumBytes : 0;
  auto need = [&](std::uint64_t size, const char* what) {
    if (at + size > end) fail(ErrorKind::Input, name, ": truncated field file (", bytes.size(), " bytes; no ", what, ")");
  };
  std::uint64_t sheetEdgeCount = 0, sheetSectionAt = at;
  std::vector<std::uint64_t> layerEdgesAt;
  if (version >= 4) {
    need(8, "sheet edge count");
    sheetEdgeCount = in.getAt<std::uint32_t>(at);
    if (sheetEdgeCount > AOF_SHEET_MAX_EDGES)
      fail(ErrorKind::Input, name, ": ", sheetEdgeCount, " sheet edges (at most ", AOF_SHEET_MAX_EDGES, ")");
    if (sheetEdgeCount > 0 && field.sheetNormal == glm::vec3(0.0f))
      fail(ErrorKind::Input, name, ": sheet edges in a field that is not a sheet's");
    at += 8;
    need(16 * sheetEdgeCount + 4, "layer count");
    at += 16 * sheetEdgeCount;
    const std::uint32_t layerCount = in.getAt<std::uint32_t>(at);
    at += 4;
    if (layerCount == 1 || layerCount > kMaxFieldLayers)
      fail(ErrorKind::Input, name, ": ", layerCount, " sheet layers (0 or 2 to ", kMaxFieldLayers, ")");
    if (layerCount > 0 && field.sheetNormal != glm::vec3(0.0f))
      fail(ErrorKind::Input, name, ": sheet layers in a sheet's field");
    if (layerCount > 0) {
      need(12, "layer normal");
      for (int k = 0; k < 3; ++k) field.layerNormal[k] = in.getAt<float>(at + 4 * k);
      at += 12;
      if (!(std::fabs(glm::length(field.layerNormal) - 1.0f) < 1e-4f))
        fail(ErrorKind::Input, name, ": invalid layer normal (", field.layerNormal.x, ", ", field.layerNormal.y, ", ",
             field.layerNormal.z, ")");
      field.layers.resize(layerCount);
      for (std::uint32_t l = 0; l < layerCount; ++l) {
        need(12, "layer header");
        FieldLayer& layer = field.layers[l];
        layer.offset = in.getAt<float>(at);
        layer.halfThickness = in.getAt<float>(at + 4);
        const std::uint32_t edgeCount = in.getAt<std::uint32_t>(at + 8);
        at += 12;
        if (!(std::fabs(layer.offset) <= 1.01f) || !(layer.halfThickness >= 0.0f && layer.halfThickness <= 0.011f))
          fail(ErrorKind::Input, name, ": invalid layer ", l, ": offset ", layer.offset, ", half-thickness ",
               layer.halfThickness);
        if (edgeCount < 3 || edgeCount > kMaxFieldLayerEdges)
          fail(ErrorKind::Input, name, ": layer ", l, " has ", edgeCount, " edges (3 to ", kMaxFieldLayerEdges, ")");
        need(16 * edgeCount, "layer edges");
        layerEdgesAt.push_back(at);
        layer.edges.resize(edgeCount);
        at += 16 * edgeCount;
      }
    }
  }
  const std::uint64_t expectedSize = version >= 4 ? at + kChecksumBytes : headerBytes + expectedPayload + kChecksumBytes;
  if (bytes.size() != expectedSize)
    fail(ErrorKind::Input, name,
         bytes.size() < expectedSize ? ": truncated field file (" : ": trailing bytes in field file (", bytes.size(),
         " bytes, expected ", expectedSize, ")");
  std::uint64_t storedChecksum;
  std::memcpy(&storedChecksum, bytes.data() + bytes.size() - kChecksumBytes, kChecksumBytes);
  if (XXH3_64bits(bytes.data(), bytes.size() - kChecksumBytes) != storedChecksum)
    fail(ErrorKind::Input, name, ": checksum mismatch (file corrupted)");
  // Header values a writer of this format could not have produced.
  const bool frameOk = std::isfinite(field.centre.x) && std::isfinite(field.centre.y) &&
                       std::isfinite(field.centre.z) && std::isfinite(field.boundingRadius) &&
                       field.boundingRadius > 0.0;
  if (!frameOk) fail(ErrorKind::Input, name, ": invalid field frame (centre or bounding radius)");
  if (!(field.rFar > 0.0f && field.rFar <= 1e4f && field.rNear >= 0.0f && field.rNear <= field.rFar))
    fail(ErrorKind::Input, name, ": invalid radii r_near ", field.rNear, ", r_far ", field.rFar);
  if (!(field.A0 >= 0.0f && field.A0 <= 1.0f) || !(field.p > 0.0f && field.p <= 1e3f))
    fail(ErrorKind::Input, name, ": invalid inside-hull parameters A0 ", field.A0, ", p ", field.p);

  const std::size_t texels = field.texelCount();
  ByteReader payload(bytes, headerBytes);
  field.abcr0.resize(4 * texels);
  field.C0.resize(3 * texels);
  field.C1.assign(3 * texels, 0.0f);
  field.d.assign(texels, 0.0f);
  field.e.assign(texels, 0.0f);
  field.C2.assign(3 * texels, 0.0f);
  auto getValue = [&]() -> float {
    return format == PayloadFormat::Float16 ? glm::unpackHalf1x16(payload.get<std::uint16_t>()) : payload.get<float>();
  };
  for (std::size_t i = 0; i < field.abcr0.size(); ++i) {
    field.abcr0[i] = getValue();
    if (!std::isfinite(field.abcr0[i]) || (i % 4 == 3 && field.abcr0[i] < 0.0f))
      fail(ErrorKind::Input, name, ": invalid payload value a,b,c,r0[", i, "] = ", field.abcr0[i]);
  }
  auto readFinite = [&](std::vector<float>& plane, const char* what) {
    for (std::size_t i = 0; i < plane.size(); ++i) {
      plane[i] = getValue();
      if (!std::isfinite(plane[i]))
        fail(ErrorKind::Input, name, ": invalid payload value ", what, "[", i, "] = ", plane[i]);
    }
  };
  readFinite(field.C0, "C0");
  if (version >= 3) {
    readFinite(field.C1, "C1");
    // Fits keep |d|, |e| <= 64 (AOF_D_MAX); beyond, the near terms swamp the rest (and before
    // version 6, d / r near o).
    auto readNearTerm = [&](std::vector<float>& plane, const char* what) {
      for (std::size_t t = 0; t < texels; ++t) {
        plane[t] = getValue();
        if (!(std::fabs(plane[t]) <= 64.0f))
          fail(ErrorKind::Input, name, ": invalid payload value ", what, "[", t, "] = ", plane[t], " (|", what,
               "| at most 64)");
      }
    };
    readNearTerm(field.d, "d");
    if (version >= 6) readNearTerm(field.e, "e");
    if (version >= 6) readFinite(field.C2, "C2");
  }
  // Fits keep |C0| <= 16 and |C1| <= 16 (AOF_C0_MAX_RADIUS, AOF_C1_MAX_LENGTH; 4 before
  // version 3); far past that the run-time formula's normalise overflows in float (C0 = 3e38
  // gave NaN): a writer of this format could not have produced it. The margin covers fp16's
  // rounding of 16.
  auto checkLengths = [&](const std::vector<float>& vectors, const char* what) {
    for (std::size_t t = 0; t < texels; ++t) {
      const double length = std::sqrt(double(vectors[3 * t]) * vectors[3 * t] +
                                      double(vectors[3 * t + 1]) * vectors[3 * t + 1] +
                                      double(vectors[3 * t + 2]) * vectors[3 * t + 2]);
      if (!(length <= 16.01))
        fail(ErrorKind::Input, name, ": invalid payload: |", what, "| of texel ", t, " is ", length, " (at most 16)");
    }
  };
  checkLengths(field.C0, "C0");
  checkLengths(field.C1, "C1");
  checkLengths(field.C2, "C2");
  // A sheet's region lies within its outline, inside the bounding sphere (field units).
  if (version >= 4) {
    const float halfThickness = in.getAt<float>(sheetSectionAt + 4);
    if (!(halfThickness >= 0.0f && halfThickness <= 0.11f))
      fail(ErrorKind::Input, name, ": invalid sheet half-thickness ", halfThickness, " (0 to 0.11)");
    if (field.sheetNormal != glm::vec3(0.0f)) field.sheetHalfThickness = halfThickness;
  }
  ByteReader edges(bytes, sheetSectionAt + 8);
  field.sheetEdges.resize(sheetEdgeCount);
  for (std::uint64_t e = 0; e < sheetEdgeCount; ++e)
    for (int k = 0; k < 4; ++k) {
      const float value = edges.get<float>();
      if (!(std::fabs(value) <= 1.01f))
        fail(ErrorKind::Input, name, ": invalid sheet edge ", e, ": coordinate ", value, " outside [-1.01, 1.01]");
      field.sheetEdges[e][k] = value;
    }
  for (std::size_t l = 0; l < field.layers.size(); ++l) {
    ByteReader layerEdges(bytes, layerEdgesAt[l]);
    for (glm::vec4& edge : field.layers[l].edges)
      for (int k = 0; k < 4; ++k) {
        edge[k] = layerEdges.get<float>();
        if (!(std::fabs(edge[k]) <= 1.01f))
          fail(ErrorKind::Input, name, ": invalid layer ", l, " edge coordinate ", edge[k], " outside [-1.01, 1.01]");
      }
  }
  if (formatOut) *formatOut = format;
  return field;
}

void writeField(const std::string& path, const Field& field, PayloadFormat format) {
  const auto bytes = encodeField(field, format);
  writeFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

PayloadFormat writeFieldCompact(const std::string& path, const Field& field, std::string* fallback) {
  try {
    writeField(path, field, PayloadFormat::Float16);  // encodes before it writes anything
    return PayloadFormat::Float16;
  } catch (const Error& error) {
    if (error.kind() != ErrorKind::Usage) throw;  // only "not representable in fp16" falls back
    if (fallback) *fallback = error.what();
  }
  writeField(path, field, PayloadFormat::Float32);
  return PayloadFormat::Float32;
}

Field readField(const std::string& path, PayloadFormat* format) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) fail(ErrorKind::Input, path, ": cannot read field file (", error.message(), ")");
  const std::uint64_t largest =
      kFieldHeaderBytes + payloadBytesFor(kMaxFieldFaceSize, PayloadFormat::Float32, kFieldFormatVersion) +
      kLargestSheetSectionBytes + kChecksumBytes;
  if (size > largest) fail(ErrorKind::Input, path, ": ", size, " bytes is larger than any valid field file");
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes(size);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    fail(ErrorKind::Input, path, ": cannot read field file");
  return decodeField(bytes, path, format);
}

}  // namespace aof
