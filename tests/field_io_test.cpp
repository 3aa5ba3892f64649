// The .aof format: pinned byte for byte, and every corruption rejected with a clear error.
#include <aof/error.h>
#include <aof/field_evaluator.h>
#include <aof/field_io.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <xxhash.h>

#include "goldens.h"
#include "test_support.h"

namespace aof {
namespace {

using test::goldenField;

std::vector<std::uint8_t> readBytes(const std::string& path) {
  const std::string text = test::readText(path);
  return {text.begin(), text.end()};
}

void expectRejected(const std::vector<std::uint8_t>& bytes, const std::string& fragment) {
  try {
    decodeField(bytes, "bad.aof");
    ADD_FAILURE() << "accepted a field that should fail with '" << fragment << "'";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    EXPECT_EQ(std::string(error.what()).rfind("bad.aof: ", 0), 0u) << error.what();
  }
}

// Re-seals a modified file so the checksum passes and the field checks are reached.
void reseal(std::vector<std::uint8_t>& bytes) {
  const std::uint64_t checksum = XXH3_64bits(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &checksum, 8);
}

template <typename T>
void poke(std::vector<std::uint8_t>& bytes, std::size_t offset, T value) {
  std::memcpy(bytes.data() + offset, &value, sizeof(T));
  reseal(bytes);
}

TEST(FieldFormat, GoldenFilesPinnedByteForByte) {
  for (const auto& [format, name] : {std::pair{PayloadFormat::Float32, "golden_face1_fp32.aof"},
                                     std::pair{PayloadFormat::Float16, "golden_face1_fp16.aof"}}) {
    const auto encoded = encodeField(goldenField(), format);
    EXPECT_EQ(encoded, readBytes(test::testData(name)))
        << name << " differs: the format changed (bump its version; scripts/accept_goldens.sh rewrites it)";
    const Field decoded = decodeField(readBytes(test::testData(name)), name);
    EXPECT_EQ(decoded.abcr0, goldenField().abcr0);
    EXPECT_EQ(decoded.C0, goldenField().C0);
    EXPECT_EQ(decoded.C1, goldenField().C1);
    EXPECT_EQ(decoded.d, goldenField().d);
    EXPECT_EQ(decoded.e, goldenField().e);
    EXPECT_EQ(decoded.C2, goldenField().C2);
    EXPECT_EQ(decoded.centre, goldenField().centre);
    EXPECT_EQ(decoded.meshHash, goldenField().meshHash);
    EXPECT_FALSE(decoded.bake.distanceLevels);
  }
  EXPECT_EQ(readBytes(test::testData("golden_face1_fp32.aof")).size(), 144u + 90u * 4u + 12u + 8u);
  EXPECT_EQ(readBytes(test::testData("golden_face1_fp16.aof")).size(), 144u + 90u * 2u + 12u + 8u);
}

// A golden file of an older version, decoded (its version byte and fileVersion checked).
Field decodeGolden(const char* name, std::uint8_t version) {
  const auto bytes = readBytes(test::testData(name));
  EXPECT_EQ(bytes[8], version) << name;
  const Field decoded = decodeField(bytes, name);
  EXPECT_EQ(decoded.fileVersion, version) << name;
  EXPECT_EQ(decoded.centreDriftScale, 0.0f) << name << ": files before version 5 have the old drift";
  EXPECT_EQ(decoded.omegaNearScale, 0.0f) << name << ": files before version 6 have d / r";
  return decoded;
}

// Files of version 3 (before sheets' region edges) still read, their values as written, with
// no edges: the runtime takes a sheet's convex outline from r0 instead.
TEST(FieldFormat, Version3StillReads) {
  for (const char* name : {"golden_face1_fp32_v3.aof", "golden_face1_fp16_v3.aof"}) {
    const Field decoded = decodeGolden(name, 3);
    EXPECT_TRUE(decoded.sheetEdges.empty());
    EXPECT_EQ(decoded.centre, goldenField().centre);
    if (std::string(name).find("fp32") != std::string::npos) {
      EXPECT_EQ(decoded.abcr0, goldenField().abcr0);
      EXPECT_EQ(decoded.C1, goldenField().C1);
      EXPECT_EQ(decoded.d, goldenField().d);
    }
  }
}

// A version 4 file (golden_face1_*_v4.aof, written by the encoder of commit 50e9fad) reads with
// the centre drift of versions 3 and 4 (scale 0), a re-encoded one keeps it, and the evaluator
// applies the scale it reads: the same texels give another A under the bake's drift.
TEST(FieldFormat, Version4StillReadsWithItsDrift) {
  for (const char* name : {"golden_face1_fp32_v4.aof", "golden_face1_fp16_v4.aof"})
    EXPECT_EQ(decodeGolden(name, 4).C1.size(), goldenField().C1.size());
  EXPECT_EQ(decodeField(encodeField(goldenField(), PayloadFormat::Float32), "now.aof").centreDriftScale,
            kCentreDriftScale);
  // The same texels under both drifts: the receiver's A differs.
  Field oldDrift = goldenField(), newDrift = goldenField();
  oldDrift.centreDriftScale = 0.0f;
  for (Field* f : {&oldDrift, &newDrift})
    for (std::size_t t = 0; t < f->texelCount(); ++t) {
      f->C0[3 * t] = 0.3f, f->C0[3 * t + 1] = 0.0f, f->C0[3 * t + 2] = 0.0f;
      f->C1[3 * t] = -1.5f, f->C1[3 * t + 1] = 0.0f, f->C1[3 * t + 2] = 0.0f;
    }
  const Field reread = decodeField(encodeField(oldDrift, PayloadFormat::Float32), "old.aof");
  EXPECT_EQ(reread.centreDriftScale, 0.0f);  // re-encoded as version 5, it keeps its drift
  const glm::dvec3 point = oldDrift.centre + oldDrift.boundingRadius * glm::dvec3(0.0, 0.0, 1.6);
  const glm::dvec3 normal(-0.6, 0.0, -0.8);
  const float oldA = FieldEvaluator(reread).occlusion(point, normal);
  const float newA = FieldEvaluator(newDrift).occlusion(point, normal);
  EXPECT_GT(std::fabs(oldA - newA), 0.01f) << oldA << " " << newA;
}

// A version 5 file (golden_face1_*_v5.aof, written by the encoder of commit 8ea6e27) reads with
// the Omega model of versions 3 to 5 (near scale 0: d / r, e = 0) and one drift (C2 = 0), a
// re-encoded one keeps them, and the evaluator applies the near scale it reads: the same texels
// give another A under the near terms.
TEST(FieldFormat, Version5StillReadsWithItsOmegaModel) {
  for (const char* name : {"golden_face1_fp32_v5.aof", "golden_face1_fp16_v5.aof"}) {
    const auto bytes = readBytes(test::testData(name));
    EXPECT_EQ(bytes[8], 5) << name;
    const Field decoded = decodeField(bytes, name);
    EXPECT_EQ(decoded.omegaNearScale, 0.0f) << name;
    EXPECT_EQ(decoded.centreDriftScale, kCentreDriftScale) << name;
    EXPECT_EQ(decoded.e, std::vector<float>(decoded.texelCount(), 0.0f)) << name;
    EXPECT_EQ(decoded.C2, std::vector<float>(3 * decoded.texelCount(), 0.0f)) << name;
    if (std::string(name).find("fp32") != std::string::npos) EXPECT_EQ(decoded.d, goldenField().d);
  }
  EXPECT_EQ(decodeField(encodeField(goldenField(), PayloadFormat::Float32), "now.aof").omegaNearScale, kOmegaNearScale);
  Field oldModel = goldenField(), nearModel = goldenField();
  oldModel.omegaNearScale = 0.0f;
  for (Field* f : {&oldModel, &nearModel})
    for (std::size_t t = 0; t < f->texelCount(); ++t) {
      f->abcr0[4 * t] = 0.5f, f->abcr0[4 * t + 1] = 0.0f, f->abcr0[4 * t + 2] = 0.3f, f->abcr0[4 * t + 3] = 1.0f;
      f->d[t] = 2.0f, f->e[t] = 0.0f;
    }
  const Field reread = decodeField(encodeField(oldModel, PayloadFormat::Float32), "old.aof");
  EXPECT_EQ(reread.omegaNearScale, 0.0f);  // re-encoded as version 6, it keeps its model
  const glm::dvec3 point = oldModel.centre + oldModel.boundingRadius * glm::dvec3(0.0, 0.0, 1.1);
  const glm::dvec3 normal(0.0, 0.0, -1.0);
  const float oldA = FieldEvaluator(reread).occlusion(point, normal);
  const float nearA = FieldEvaluator(nearModel).occlusion(point, normal);
  EXPECT_GT(std::fabs(oldA - nearA), 0.25f * std::max(oldA, nearA)) << oldA << " " << nearA;
}

// A sheet's region follows the payload (a u32 edge count, its f32 half-thickness, then fp32
// ax, ay, bx, by per edge, in fp16 files too) and survives the round trip; hostile counts and
// values are refused by name.
TEST(FieldFormat, SheetEdgesAfterThePayload) {
  Field field = goldenField();
  field.sheetNormal = glm::vec3(0.0f, 0.0f, 1.0f);
  field.sheetEdges = {{-0.5f, -0.5f, 0.5f, -0.5f}, {0.5f, -0.5f, 0.0f, 0.7f}, {0.0f, 0.7f, -0.5f, -0.5f}};
  field.sheetHalfThickness = 0.004f;
  for (const PayloadFormat format : {PayloadFormat::Float32, PayloadFormat::Float16}) {
    const auto bytes = encodeField(field, format);
    const Field decoded = decodeField(bytes, "sheet.aof");
    EXPECT_EQ(decoded.sheetEdges, field.sheetEdges);
    EXPECT_EQ(decoded.sheetHalfThickness, 0.004f);
    const std::size_t payload = (format == PayloadFormat::Float32 ? 4u : 2u) * 90u;
    ASSERT_EQ(bytes.size(), 144u + payload + 8u + 3u * 16u + 4u + 8u);
    std::uint32_t count;
    std::memcpy(&count, bytes.data() + 144 + payload, 4);
    EXPECT_EQ(count, 3u);
    auto bad = bytes;
    poke<std::uint32_t>(bad, 144 + payload, 100000);  // absurd: refused before reading on
    expectRejected(bad, "100000 sheet edges (at most 128)");
    bad = bytes, poke<std::uint32_t>(bad, 144 + payload, 4);
    expectRejected(bad, "truncated field file");
    bad = bytes, poke<float>(bad, 144 + payload + 4, 0.5f);
    expectRejected(bad, "invalid sheet half-thickness 0.5 (0 to 0.11)");
    bad = bytes, poke<float>(bad, 144 + payload + 8 + 4, NAN);
    expectRejected(bad, "invalid sheet edge 0");
    bad = bytes, poke<float>(bad, 144 + payload + 8 + 16, 3.0f);
    expectRejected(bad, "invalid sheet edge 1: coordinate 3 outside [-1.01, 1.01]");
    bad = bytes, poke<float>(bad, 132, 0.0f);  // not a sheet any more, but edges
    expectRejected(bad, "sheet edges in a field that is not a sheet's");
  }
}

// Files of version 1 (before sheets, 128-byte header) and 2 (before C1, two payload planes)
// still read: as fields that are not sheets (1) and whose direction model has C1 = 0.
TEST(FieldFormat, OlderVersionsStillRead) {
  for (const char* name : {"golden_face1_fp32_v1.aof", "golden_face1_fp16_v1.aof", "golden_face1_fp32_v2.aof",
                           "golden_face1_fp16_v2.aof"}) {
    const auto bytes = readBytes(test::testData(name));
    const std::uint32_t version = std::string(name).find("_v1") != std::string::npos ? 1u : 2u;
    ASSERT_EQ(bytes[8], version) << name;
    EXPECT_EQ(bytes.size(), (version == 1 ? 128u : 144u) + 42u * (std::string(name).find("fp32") != std::string::npos ? 4u : 2u) + 8u) << name;
    const Field decoded = decodeField(bytes, name);
    EXPECT_EQ(decoded.fileVersion, version);
    EXPECT_EQ(decoded.C1, std::vector<float>(18, 0.0f)) << name;
    EXPECT_EQ(decoded.d, std::vector<float>(6, 0.0f)) << name;
    EXPECT_EQ(decoded.sheetNormal, glm::vec3(0.0f));
    EXPECT_EQ(decoded.centre, goldenField().centre);
    EXPECT_EQ(decoded.meshHash, goldenField().meshHash);
    EXPECT_EQ(decoded.faceSize, 1u);
    if (std::string(name).find("fp32") != std::string::npos) {
      EXPECT_EQ(decoded.abcr0, goldenField().abcr0);
      EXPECT_EQ(decoded.C0, goldenField().C0);
    }
  }
}

// A sheet's normal is the three f32 at offset 124 and survives the round trip; 0 for others.
TEST(FieldFormat, SheetNormalAtOffset124) {
  Field field = goldenField();
  field.sheetNormal = glm::vec3(0.0f, 0.6f, 0.8f);
  const auto bytes = encodeField(field, PayloadFormat::Float16);
  float stored[3];
  std::memcpy(stored, bytes.data() + 124, sizeof stored);
  EXPECT_EQ(stored[1], 0.6f);
  EXPECT_EQ(stored[2], 0.8f);
  EXPECT_EQ(decodeField(bytes, "sheet.aof").sheetNormal, field.sheetNormal);
  EXPECT_EQ(decodeField(encodeField(goldenField(), PayloadFormat::Float32), "plain.aof").sheetNormal, glm::vec3(0.0f));
}

// The level-of-detail setting is the u32 at offset 120: 1 for on, and nothing else moves.
TEST(FieldFormat, DistanceLevelsFlagAtOffset120) {
  Field field = goldenField();
  field.bake.distanceLevels = true;
  const auto on = encodeField(field, PayloadFormat::Float32);
  const auto off = encodeField(goldenField(), PayloadFormat::Float32);
  ASSERT_EQ(on.size(), off.size());
  EXPECT_EQ(on[120], 1);
  EXPECT_EQ(off[120], 0);
  std::size_t differing = 0;
  for (std::size_t i = 0; i + 8 < on.size(); ++i) differing += on[i] != off[i];  // before the checksum
  EXPECT_EQ(differing, 1u);
  EXPECT_TRUE(decodeField(on, "on.aof").bake.distanceLevels);
  // Any other value is rejected, with the field named.
  auto bad = on;
  bad[120] = 2;
  const std::uint64_t checksum = XXH3_64bits(bad.data(), bad.size() - 8);
  std::memcpy(bad.data() + bad.size() - 8, &checksum, 8);
  try {
    decodeField(bad, "bad.aof");
    ADD_FAILURE() << "a level-of-detail setting of 2 was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("bad.aof: unknown lod 2 (0 or 1)"), std::string::npos)
        << error.what();
  }
}

// A layered sheet's layers follow the sheet section (a u32 count; the layers' normal; per
// layer its offset, half-thickness, u32 edge count and fp32 edges) and survive the round trip;
// hostile counts and values are refused by name.
TEST(FieldFormat, SheetLayersAfterTheRegion) {
  Field field = goldenField();
  field.layerNormal = glm::vec3(0.0f, 1.0f, 0.0f);
  for (const float offset : {-0.2f, 0.3f}) {
    FieldLayer layer;
    layer.offset = offset;
    layer.halfThickness = 0.002f;
    layer.edges = {{-0.5f, -0.5f, 0.5f, -0.5f}, {0.5f, -0.5f, 0.0f, 0.7f}, {0.0f, 0.7f, -0.5f, -0.5f}};
    field.layers.push_back(layer);
  }
  const auto bytes = encodeField(field, PayloadFormat::Float16);
  const Field decoded = decodeField(bytes, "layers.aof");
  ASSERT_EQ(decoded.layers.size(), 2u);
  EXPECT_EQ(decoded.layerNormal, field.layerNormal);
  EXPECT_EQ(decoded.layers[1].offset, 0.3f);
  EXPECT_EQ(decoded.layers[1].halfThickness, 0.002f);
  EXPECT_EQ(decoded.layers[1].edges, field.layers[1].edges);
  const std::size_t section = 144 + 90 * 2 + 8;  // the layer count, after a region of no edges
  ASSERT_EQ(bytes.size(), section + 4 + 12 + 2 * (12 + 3 * 16) + 8);
  auto bad = bytes;
  poke<std::uint32_t>(bad, section, 100000);
  expectRejected(bad, "100000 sheet layers (0 or 2 to 4)");
  bad = bytes, poke<std::uint32_t>(bad, section, 1);
  expectRejected(bad, "1 sheet layers");
  bad = bytes, poke<float>(bad, section + 4, 0.5f);
  expectRejected(bad, "invalid layer normal (0.5, 1, 0)");
  bad = bytes, poke<std::uint32_t>(bad, section + 16 + 8, 100000);
  expectRejected(bad, "layer 0 has 100000 edges (3 to 32)");
  bad = bytes, poke<float>(bad, section + 16 + 4, -1.0f);
  expectRejected(bad, "invalid layer 0: offset -0.2, half-thickness -1");
  bad = bytes, poke<float>(bad, section + 16 + 12 + 8, INFINITY);
  expectRejected(bad, "invalid layer 0 edge coordinate inf");
  bad = bytes, poke<float>(bad, 124, 1.0f);  // a sheet cannot also be layered
  expectRejected(bad, "sheet layers in a sheet's field");
}

TEST(FieldFormat, Fp16RoundTripIsWithinHalfPrecision) {
  Field field = goldenField();
  for (std::size_t i = 0; i < field.abcr0.size(); ++i) field.abcr0[i] = 0.1f + 0.37f * static_cast<float>(i);
  for (std::size_t i = 0; i < field.C0.size(); ++i) field.C0[i] = -1.3f + 0.11f * static_cast<float>(i);
  for (std::size_t i = 0; i < field.C1.size(); ++i) field.C1[i] = 1.7f - 0.13f * static_cast<float>(i);
  for (std::size_t i = 0; i < field.d.size(); ++i) field.d[i] = 9.3f - 3.1f * static_cast<float>(i);
  PayloadFormat format;
  const Field decoded = decodeField(encodeField(field, PayloadFormat::Float16), "f16.aof", &format);
  EXPECT_EQ(format, PayloadFormat::Float16);
  for (std::size_t i = 0; i < field.abcr0.size(); ++i)
    EXPECT_NEAR(decoded.abcr0[i], field.abcr0[i], std::ldexp(std::fabs(field.abcr0[i]), -11));
  for (std::size_t i = 0; i < field.C0.size(); ++i)
    EXPECT_NEAR(decoded.C0[i], field.C0[i], std::ldexp(std::fabs(field.C0[i]), -11));
  for (std::size_t i = 0; i < field.C1.size(); ++i)
    EXPECT_NEAR(decoded.C1[i], field.C1[i], std::ldexp(std::fabs(field.C1[i]), -11));
  for (std::size_t i = 0; i < field.d.size(); ++i)
    EXPECT_NEAR(decoded.d[i], field.d[i], std::ldexp(std::fabs(field.d[i]), -11));
  field.abcr0[2] = 1e6f;  // beyond fp16's range
  EXPECT_THROW(encodeField(field, PayloadFormat::Float16), Error);
}

// `aof bake`'s default payload: fp16, and fp32 (saying why) for a field fp16 cannot hold,
// whose values then come back exactly.
TEST(FieldFormat, CompactWriterFallsBackToFp32ForValuesBeyondFp16) {
  test::TempDir dir;
  Field field = goldenField();
  std::string fallback;
  EXPECT_EQ(writeFieldCompact(dir.path("small.aof"), field, &fallback), PayloadFormat::Float16);
  EXPECT_EQ(fallback, "");
  PayloadFormat format = PayloadFormat::Float32;
  readField(dir.path("small.aof"), &format);
  EXPECT_EQ(format, PayloadFormat::Float16);
  field.abcr0[2] = 1e6f;  // beyond fp16's range
  EXPECT_EQ(writeFieldCompact(dir.path("wide.aof"), field, &fallback), PayloadFormat::Float32);
  EXPECT_NE(fallback.find("not representable in fp16"), std::string::npos) << fallback;
  const Field decoded = readField(dir.path("wide.aof"), &format);
  EXPECT_EQ(format, PayloadFormat::Float32);
  EXPECT_EQ(decoded.abcr0, field.abcr0);
}

TEST(FieldFormat, RejectsEveryTruncation) {
  const auto bytes = encodeField(goldenField(), PayloadFormat::Float32);
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    try {
      decodeField(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + size), "cut.aof");
      ADD_FAILURE() << "accepted a file truncated to " << size << " bytes";
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::Input);
    }
  }
  auto longer = bytes;
  longer.push_back(0);
  expectRejected(longer, "trailing bytes");
}

TEST(FieldFormat, RejectsCorruptHeaderFields) {
  const auto good = encodeField(goldenField(), PayloadFormat::Float32);
  auto bytes = good;
  bytes[0] = 'X';
  expectRejected(bytes, "bad magic");
  bytes = good, poke<std::uint32_t>(bytes, 8, 7);
  expectRejected(bytes, "unsupported field format version 7 (this build reads 1 to 6)");
  bytes = good, poke<std::uint32_t>(bytes, 8, 0);
  expectRejected(bytes, "unsupported field format version 0");
  bytes = good, poke<std::uint32_t>(bytes, 8, 5);  // a version 5 payload has four planes
  expectRejected(bytes, "payload size 360 does not match face size 1 (264)");
  bytes = good, poke<std::uint32_t>(bytes, 8, 2);  // a version 2 payload has two planes
  expectRejected(bytes, "payload size 360 does not match face size 1 (168)");
  bytes = good, poke<std::uint32_t>(bytes, 8, 1);  // a version 1 header is 128 bytes
  expectRejected(bytes, "header size 144 (expected 128 for version 1)");
  bytes = good, poke<std::uint32_t>(bytes, 12, 64);
  expectRejected(bytes, "header size");
  bytes = good, poke<std::uint32_t>(bytes, 16, 0);
  expectRejected(bytes, "face size 0");
  bytes = good, poke<std::uint32_t>(bytes, 16, 100000);  // absurd: rejected before allocating
  expectRejected(bytes, "face size 100000");
  bytes = good, poke<std::uint32_t>(bytes, 16, 2);
  expectRejected(bytes, "payload size");
  bytes = good, poke<std::uint32_t>(bytes, 20, 7);
  expectRejected(bytes, "unknown payload format 7");
  bytes = good, poke<double>(bytes, 24, NAN);
  expectRejected(bytes, "invalid field frame");
  bytes = good, poke<double>(bytes, 48, -1.0);
  expectRejected(bytes, "invalid field frame");
  bytes = good, poke<float>(bytes, 60, -8.0f);
  expectRejected(bytes, "invalid radii");
  bytes = good, poke<float>(bytes, 64, 1.5f);
  expectRejected(bytes, "inside-hull");
  bytes = good, poke<std::uint64_t>(bytes, 104, 1ull << 40);
  expectRejected(bytes, "payload size");
  bytes = good, poke<std::uint32_t>(bytes, 116, 2);
  expectRejected(bytes, "unknown simplifier 2");
  bytes = good, poke<float>(bytes, 136, -0.04f);
  expectRejected(bytes, "invalid centre drift scale -0.04 (0 to 1)");
  bytes = good, poke<float>(bytes, 136, NAN);
  expectRejected(bytes, "invalid centre drift scale nan");
  bytes = good, poke<float>(bytes, 140, 1.5f);
  expectRejected(bytes, "invalid Omega near scale 1.5 (0 to 1)");
  bytes = good, poke<float>(bytes, 140, NAN);
  expectRejected(bytes, "invalid Omega near scale nan");
  bytes = good, poke<float>(bytes, 124, 0.5f);  // a sheet's normal is 0 or unit
  expectRejected(bytes, "invalid sheet normal (0.5, 0, 0)");
  bytes = good, poke<float>(bytes, 128, NAN);
  expectRejected(bytes, "invalid sheet normal");
}

TEST(FieldFormat, RejectsChecksumMismatchAndNonFinitePayload) {
  const auto good = encodeField(goldenField(), PayloadFormat::Float32);
  auto bytes = good;
  bytes[140] ^= 0x01;
  expectRejected(bytes, "checksum mismatch");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 5, INFINITY);
  expectRejected(bytes, "invalid payload value a,b,c,r0[5]");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 3, -0.5f);  // negative r0
  expectRejected(bytes, "invalid payload value a,b,c,r0[3]");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 24, NAN);
  expectRejected(bytes, "invalid payload value C0[0]");
  // finite but past what a fit writes: NaN at run time (found by an outside attack, issue 15)
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 24, 3e38f);
  expectRejected(bytes, "|C0| of texel 0 is");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 42, INFINITY);  // plane 2, C1
  expectRejected(bytes, "invalid payload value C1[0]");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 45, 16.5f);
  expectRejected(bytes, "|C1| of texel 1 is");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 62, -65.0f);  // plane 3, d
  expectRejected(bytes, "invalid payload value d[2] = -65 (|d| at most 64)");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 67, 70.0f);  // plane 4, e
  expectRejected(bytes, "invalid payload value e[1] = 70 (|e| at most 64)");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 75, 17.0f);  // plane 5, C2
  expectRejected(bytes, "|C2| of texel 1 is");
  bytes = good, poke<float>(bytes, kFieldHeaderBytes + 4 * 72, NAN);
  expectRejected(bytes, "invalid payload value C2[0]");
}

TEST(FieldFormat, WritesAtomically) {
  test::TempDir dir;
  writeField(dir.path("field.aof"), goldenField(), PayloadFormat::Float16);
  EXPECT_EQ(readField(dir.path("field.aof")).C0, goldenField().C0);
  std::size_t entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.root())) entries += !entry.path().empty();
  EXPECT_EQ(entries, 1u) << "a temporary file was left behind";
  try {
    writeField(dir.path("missing/field.aof"), goldenField(), PayloadFormat::Float32);
    ADD_FAILURE() << "wrote into a missing folder";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::Output);
  }
  EXPECT_THROW(readField(dir.path("absent.aof")), Error);
}

// What a write killed between writing and renaming left (SIGKILL: no handler runs) is removed
// by the next write of the same file on this host, once its process is gone; a live
// process's temporary and another host's (a cache shared over a network) stay. A 250-character
// name still fits its temporary within NAME_MAX (issue 15).
TEST(FieldFormat, NextWriteRemovesDebrisOfKilledWrites) {
  test::TempDir dir;
  char host[64] = {};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  for (char* c = host; *c; ++c)
    if (*c == '/' || *c == '-') *c = '_';
  const std::string prefix = ".field.aof.tmp-" + std::string(host) + "-";
  const std::string dead = dir.path(prefix + "999999999-abcdef");  // beyond any pid_max
  const std::string alive = dir.path(prefix + std::to_string(::getpid()) + "-abcdef");
  const std::string elsewhere = dir.path(".field.aof.tmp-some_other_host-999999999-abcdef");
  for (const auto& path : {dead, alive, elsewhere}) test::writeText(path, "partial");
  writeField(dir.path("field.aof"), goldenField(), PayloadFormat::Float32);
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive));
  EXPECT_TRUE(std::filesystem::exists(elsewhere));
  const std::string longName = dir.path(std::string(250, 'n') + ".aof");
  writeField(longName, goldenField(), PayloadFormat::Float32);
  EXPECT_EQ(readField(longName).C0, goldenField().C0);
}

}  // namespace
}  // namespace aof
