// Mesh input: every shared mesh reads with the counts its README states, every format reads,
// and malformed or hostile files give one clear error naming the file.
#include <aof/error.h>
#include <aof/mesh.h>

#include <gtest/gtest.h>

#include <filesystem>

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <string>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "test_support.h"

namespace aof {
namespace {

TEST(MeshIo, ReadsEverySharedMeshWithItsTriangleCount) {
  // Triangle counts from ../shared/meshes/README.md (suzanne: 468 quads + 32 triangles).
  const std::pair<const char*, std::size_t> meshes[] = {
      {"stanford-bunny.obj", 69451}, {"spot.obj", 5856},     {"cow.obj", 5804},         {"teapot.obj", 6320},
      {"suzanne.obj", 968},          {"fandisk.obj", 12946}, {"rocker-arm.obj", 20088}, {"homer.obj", 12000},
      {"beetle.obj", 2053},          {"woody.obj", 1267}};
  for (const auto& [name, triangles] : meshes) {
    const Mesh mesh = loadMesh(test::sharedMesh(name));
    EXPECT_EQ(mesh.triangles.size(), triangles) << name;
    for (const auto& tri : mesh.triangles)
      for (auto v : tri) ASSERT_LT(v, mesh.positions.size()) << name;
  }
}

TEST(MeshIo, ReadsOffPlyAndStl) {
  test::TempDir dir;
  const std::string quad = "4 0 1 2 3\n";
  test::writeText(dir.path("tetra.off"),
                  "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  test::writeText(dir.path("square.ply"),
                  "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n" +
                      quad);
  // Binary STL: 80-byte header, count, then 50 bytes per triangle.
  std::string stl(80, ' ');
  const std::uint32_t count = 2;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  const float triangles[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (const auto& tri : triangles) {
    stl.append(reinterpret_cast<const char*>(tri), sizeof tri);
    stl.append(2, '\0');
  }
  test::writeText(dir.path("square.stl"), stl);
  EXPECT_EQ(loadMesh(dir.path("tetra.off")).triangles.size(), 4u);
  EXPECT_EQ(loadMesh(dir.path("square.ply")).triangles.size(), 2u);  // quad fan-triangulated
  EXPECT_EQ(loadMesh(dir.path("square.stl")).triangles.size(), 2u);
}

// The OBJ reader reads geometry only, in one pass, at full precision: it never opens what an
// OBJ names (a FIFO or /dev/zero would block or grow without end), triangulates a polygon of
// 100000 corners as a fan (OpenMesh took 5.6 s: quadratic), allows indices that refer ahead,
// keeps every digit of a coordinate, and drops faces with a repeated corner.
TEST(MeshIo, ObjReaderReadsGeometryOnly) {
  test::TempDir dir;
  test::writeText(dir.path("mtl.obj"), "mtllib /dev/zero\nusemtl x\nvt 0 0\nvn 0 0 1\ng part\ns 1\n"
                                       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1 2/1/1 3/1/1\nl 1 2\n");
  EXPECT_EQ(loadMesh(dir.path("mtl.obj")).triangles.size(), 1u);

  std::string polygon;
  const int corners = 100000;
  for (int k = 0; k < corners; ++k)
    polygon += "v " + std::to_string(std::cos(k * 6.283185307179586 / corners)) + " " +
               std::to_string(std::sin(k * 6.283185307179586 / corners)) + " 0\n";
  polygon += "f";
  for (int k = 1; k <= corners; ++k) polygon += " " + std::to_string(k);
  polygon += "\n";
  test::writeText(dir.path("polygon.obj"), polygon);
  const Mesh fan = loadMesh(dir.path("polygon.obj"));
  ASSERT_EQ(fan.triangles.size(), static_cast<std::size_t>(corners - 2));
  EXPECT_EQ(fan.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(fan.triangles.back(), (std::array<std::uint32_t, 3>{0, corners - 2, corners - 1}));

  test::writeText(dir.path("ahead.obj"), "f 1 2 3\nf -1 -2 -3\nv 1000000.0000000001 0 0\nv 0 1 0\nv 0 0 1\n");
  try {
    loadMesh(dir.path("ahead.obj"));
    ADD_FAILURE() << "a negative index before any vertex was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("ahead.obj:2: vertex index -1 out of range (0 vertices so far)"),
              std::string::npos)
        << error.what();
  }
  test::writeText(dir.path("ahead.obj"), "f 1 2 3\nv 1000000.0000000001 0 0\nv 0 1 0\nv 0 0 1\nf 3 2 2\n");
  const Mesh ahead = loadMesh(dir.path("ahead.obj"));
  ASSERT_EQ(ahead.triangles.size(), 1u) << "the face with a repeated corner is dropped";
  EXPECT_EQ(ahead.positions[0].x, 1000000.0000000001);  // not rounded to float (1000000)
  EXPECT_NE(ahead.positions[0].x, 1000000.0);
}

TEST(MeshIo, OffReaderReadsVariantsLineByLine) {
  test::TempDir dir;
  // counts on the magic line, comments, blank lines, colours after x y z and after a face,
  // a quad (fanned), a '+' sign, a coordinate with more digits than a float holds
  test::writeText(dir.path("coloured.off"), "# a comment\n\nCOFF 5 2 0 # counts here\n"
                                            "1000000.0000000001 0 0 255 0 0 255\n+1 0 0 0 255 0 255\n"
                                            "0 1 0 0 0 255 255\n1 1 0 9 9 9 9\n\n0 0 1 1 1 1 1\n"
                                            "4 0 1 3 2 255 255 255\n3 0 1 4\n");
  const Mesh coloured = loadMesh(dir.path("coloured.off"));
  ASSERT_EQ(coloured.positions.size(), 5u);
  ASSERT_EQ(coloured.triangles.size(), 3u);
  EXPECT_EQ(coloured.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 3}));
  EXPECT_EQ(coloured.triangles[1], (std::array<std::uint32_t, 3>{0, 3, 2}));
  EXPECT_EQ(coloured.positions[0].x, 1000000.0000000001);  // not rounded to float (1000000)
  EXPECT_NE(coloured.positions[0].x, 1000000.0);
  EXPECT_EQ(coloured.positions[1].x, 1.0);
  for (const char* magic : {"OFF", "NOFF", "CNOFF", "STOFF", "STCNOFF"}) {
    test::writeText(dir.path("variant.off"), std::string(magic) + "\n3 1\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
    EXPECT_EQ(loadMesh(dir.path("variant.off")).triangles.size(), 1u) << magic;
  }
}

TEST(MeshIo, BuiltinPrimitives) {
  EXPECT_EQ(loadMesh("builtin:sphere").triangles.size(), 5120u);
  EXPECT_EQ(loadMesh("builtin:sphere:subdivisions=2").triangles.size(), 320u);
  EXPECT_EQ(loadMesh("builtin:box").triangles.size(), 12u);
  EXPECT_GT(loadMesh("builtin:torus:major=2,minor=0.5").triangles.size(), 100u);
  for (const char* bad :
       {"builtin:cone", "builtin:sphere:subdivisions=99", "builtin:box:w=2", "builtin:torus:minor=x"}) {
    try {
      loadMesh(bad);
      ADD_FAILURE() << bad;
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::Usage) << bad;
    }
  }
}

struct HostileCase {
  const char* name;
  std::string content;
  const char* fragment;
};

// The file is refused with a one-line input error that starts with its path and says why.
void expectRejected(const test::TempDir& dir, const HostileCase& c) {
  const std::string path = dir.path(c.name);
  test::writeText(path, c.content);
  try {
    loadMesh(path);
    ADD_FAILURE() << c.name << " was accepted";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.kind(), ErrorKind::Input) << c.name;
    EXPECT_NE(message.find(c.fragment), std::string::npos) << c.name << ": " << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << "message must start with the file: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

TEST(MeshIo, RejectsMalformedAndHostileFiles) {
  test::TempDir dir;
  std::string hugeStl(80, 'x');
  const std::uint32_t billion = 1000000000u;
  hugeStl.append(reinterpret_cast<const char*>(&billion), 4);
  hugeStl.append(50, '\0');
  const HostileCase cases[] = {
      {"empty.obj", "", "empty file"},
      {"noface.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj:2: vertex has a missing or non-finite"},
      {"inf.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "inf.obj:2:"},
      {"short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "short.obj:2:"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9001\n",
       "range.obj:4: vertex index 9001 out of range (3 vertices)"},
      {"negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -7\n", "out of range"},
      {"twocorner.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "face with 2 vertices"},
      {"badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "bad vertex index"},
      {"indented.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n  f 1 2 4311\n", "vertex index 4311 out of range"},  // fuzzing: an OpenMesh assertion
      {"huge.off", "OFF\n1000000 2000000 0\n0 0 0\n", "declares 1000000 vertices"},
      {"nocounts.off", "OFF\nhello\n", "no vertex and face counts"},
      {"corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2222222222222 0 1 2\n", "declares 2222222222222 corners"},  // fuzzing
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "out-of-range vertex index"},
      {"short.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "truncated: 1 of 2 faces"},
      // fuzzing: OpenMesh read the body token by token and grew a face without bound (12 GB)
      {"split.off", "OFF\n4 4 00\n 0 0\n1 0 0\n001 0\n0 0 1.\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n-01 x\n",
       "split.off:3: vertex 0 needs three finite coordinates on its line"},
      {"vertices.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n# long enough for the size check\n", "truncated: 2 of 3 vertices"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "face 0 declares -3 corners"},
      {"homogeneous.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", "OFF variant '4OFF' is not supported"},
      {"binary.off", "OFF BINARY\n3 1 0\n", "binary OFF is not supported"},
      {"notoff.off", "ply\n3 1 0\n", "not an OFF file"},
      {"garbage.ply", std::string("\x7f\x45\x4c\x46\x02\x01\x01\x00garbage", 15), "not a PLY file"},
      {"huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
       "declares 4000000000 vertices"},
      {"noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header"},
      {"version.ply", "ply\nformat ascii $.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "unsupported format line"},  // made OpenMesh hang: found by fuzz_mesh_loader
      {"orphan.ply", "ply\nformat ascii 1.0\nproperty float y\nelement face 1\nproperty list uchar int vertex_indices\n"
                     "end_header\n3 0 1 2\n",
       "property before any element"},  // crashed OpenMesh: found by fuzz_mesh_loader
      {"listtype.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "bad list property"},
      {"body.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\x10" "1 0 0\n0 1 0\n3 0 1 2\n",
       "vertex"},  // took OpenMesh 74 s: found by fuzz_mesh_loader
      {"twice.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4345545049894345\nformat ascii 1.0\n"
                    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "a second format line"},  // OpenMesh read the first, this scan the second: 15 GB, found by fuzz_mesh_loader
      {"vertextwice.ply", "ply\nformat ascii 1.0\nelement vertex 4345545049894345\nelement vertex 3\nproperty float x\n"
                          "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                          "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "a second 'vertex' element"},
      {"nocoords.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nelement face 1\n"
                       "property list uchar int vertex_indices\nend_header\n0\n1\n2\n3 0 1 2\n",
       "lacks x, y, z"},
      {"huge.stl", hugeStl, "declares 1000000000 triangles"},
      {"tiny.stl", "abc", "too short"},
      {"mesh.xyz", "1 2 3\n", "unsupported mesh format '.xyz'"},
  };
  for (const auto& c : cases) expectRejected(dir, c);
  EXPECT_THROW(loadMesh(dir.path("absent.obj")), Error);
  EXPECT_THROW(loadMesh(dir.root()), Error);  // a folder
}

}  // namespace
}  // namespace aof

namespace aof {
namespace {

// Binary PLY bodies are walked before OpenMesh trusts them: counts, indices, coordinates.
std::string binaryPly(bool bigEndian, float secondX, std::uint8_t corners, std::int32_t lastIndex, bool truncate) {
  std::string body;
  auto put = [&](const void* data, std::size_t size) {
    std::string bytes(static_cast<const char*>(data), size);
    if (bigEndian) std::reverse(bytes.begin(), bytes.end());
    body += bytes;
  };
  const float positions[] = {0, 0, 0, secondX, 0, 0, 0, 1, 0, 0, 0, 1};
  for (const float p : positions) put(&p, 4);
  const std::int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, lastIndex}};
  for (const auto& face : faces) {
    body += static_cast<char>(corners);
    for (int k = 0; k < std::min<int>(corners, 3); ++k) put(&face[k], 4);
  }
  if (truncate) body.resize(body.size() - 3);
  return std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
         "property list uchar int vertex_indices\nend_header\n" + body;
}

TEST(MeshIo, BinaryPlyBodiesAreChecked) {
  test::TempDir dir;
  for (const bool bigEndian : {false, true}) {
    const std::string path = dir.path(bigEndian ? "big.ply" : "little.ply");
    test::writeText(path, binaryPly(bigEndian, 1.0f, 3, 3, false));
    const Mesh mesh = loadMesh(path);
    EXPECT_EQ(mesh.positions.size(), 4u);
    EXPECT_EQ(mesh.triangles.size(), 4u);
  }
  const HostileCase cases[] = {
      {"index.ply", binaryPly(false, 1.0f, 3, 9001, false), "face 3 has an out-of-range vertex index 9001"},
      {"negative.ply", binaryPly(true, 1.0f, 3, -5, false), "out-of-range vertex index -5"},
      {"nan.ply", binaryPly(false, NAN, 3, 3, false), "vertex 1 has a non-finite x"},
      {"corners.ply", binaryPly(false, 1.0f, 200, 3, false), "bad vertex_indices count 200"},
      {"truncated.ply", binaryPly(true, 1.0f, 3, 3, true), "truncated: face 3 of 4"},
      {"order.ply", "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
                        std::string(40, '\0'),
       "face 0 has a bad vertex_indices count 0"},
  };
  for (const auto& c : cases) expectRejected(dir, c);
}

// Coordinates arrive exactly as written: a mesh far from the origin (offset 1e6) written with
// 17 significant digits to OBJ, OFF, ASCII PLY and binary PLY (doubles; faces before the
// vertices, an extra element and property skipped) reads back bit for bit, at scales 1e-4
// and 1e4 (OpenMesh's PLY reader rounded to float: 0.07 off at this offset).
TEST(MeshIo, CoordinatesArriveAtFullPrecision) {
  test::TempDir dir;
  const Mesh base = loadMesh(test::sharedMesh("suzanne.obj"));
  for (const double scale : {1e-4, 1.0, 1e4}) {
    Mesh mesh = base;
    for (auto& p : mesh.positions) p = scale * p + glm::dvec3(1e6, -2e6, 5e5);
    std::string obj, off = "OFF\n" + std::to_string(mesh.positions.size()) + " " + std::to_string(mesh.triangles.size()) + " 0\n";
    std::string plyVertices, plyFaces, binaryVertices, binaryFaces;
    char line[128];
    for (const auto& p : mesh.positions) {
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
      obj += std::string("v ") + line;
      off += line;
      plyVertices += std::string(line).insert(std::strlen(line) - 1, " 7");  // an extra property
      for (const double c : {p.x, p.y, p.z}) binaryVertices.append(reinterpret_cast<const char*>(&c), 8);
      const float extra = 7.0f;
      binaryVertices.append(reinterpret_cast<const char*>(&extra), 4);
    }
    for (const auto& t : mesh.triangles) {
      obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
      off += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
      plyFaces += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
      binaryFaces += static_cast<char>(3);
      for (const std::uint32_t v : t) binaryFaces.append(reinterpret_cast<const char*>(&v), 4);
    }
    const std::string counts = std::to_string(mesh.positions.size()) + "\n";
    const std::string vertexHeader = "element vertex " + counts +
                                     "property double x\nproperty double y\nproperty double z\nproperty float w\n";
    const std::string faceHeader =
        "element face " + std::to_string(mesh.triangles.size()) + "\nproperty list uchar uint vertex_indices\n";
    test::writeText(dir.path("m.obj"), obj);
    test::writeText(dir.path("m.off"), off);
    test::writeText(dir.path("m.ply"), "ply\nformat ascii 1.0\n" + vertexHeader + faceHeader +
                                           "element note 1\nproperty int n\nend_header\n" + plyVertices + plyFaces + "5\n");
    test::writeText(dir.path("b.ply"), "ply\nformat binary_little_endian 1.0\n" + faceHeader + vertexHeader +
                                           "end_header\n" + binaryFaces + binaryVertices);
    for (const char* name : {"m.obj", "m.off", "m.ply", "b.ply"}) {
      const Mesh read = loadMesh(dir.path(name));
      ASSERT_EQ(read.positions.size(), mesh.positions.size()) << name;
      ASSERT_EQ(read.triangles, mesh.triangles) << name;
      for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        ASSERT_EQ(read.positions[v], mesh.positions[v]) << name << " vertex " << v << " scale " << scale;
    }
  }
}

// STL through the project's own reader: corners welded into shared vertices (a closed
// tetrahedron stays closed), ASCII coordinates in double precision, and what OpenMesh took
// silently refused with a line (issue 15): NaN coordinates (binary and text), a facet with two
// vertices, a word for a number, a file cut off mid-facet.
std::string asciiStl(const std::vector<std::array<glm::dvec3, 3>>& facets) {
  std::string text = "solid t\n";
  char line[160];
  for (const auto& f : facets) {
    text += "facet normal 0 0 0\nouter loop\n";
    for (const auto& p : f) {
      std::snprintf(line, sizeof line, "vertex %.17g %.17g %.17g\n", p.x, p.y, p.z);
      text += line;
    }
    text += "endloop\nendfacet\n";
  }
  return text + "endsolid t\n";
}

TEST(MeshIo, StlReaderWeldsCornersAndRefusesWhatOpenMeshTook) {
  test::TempDir dir;
  const glm::dvec3 offset(1e6, -2e6, 5e5);
  const glm::dvec3 a = offset, b = offset + glm::dvec3(1e-4, 0, 0), c = offset + glm::dvec3(0, 1e-4, 0),
                   d = offset + glm::dvec3(0, 0, 1e-4);
  const std::vector<std::array<glm::dvec3, 3>> tetrahedron = {{a, c, b}, {a, b, d}, {a, d, c}, {b, c, d}};
  test::writeText(dir.path("t.stl"), asciiStl(tetrahedron));
  const Mesh mesh = loadMesh(dir.path("t.stl"));
  ASSERT_EQ(mesh.positions.size(), 4u) << "12 corners welded into 4 vertices";
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_TRUE(isClosedOrientedSurface(mesh));
  for (const glm::dvec3& p : mesh.positions)
    EXPECT_TRUE(p == a || p == b || p == c || p == d) << "coordinates bit for bit";
  std::string binary(80, ' ');
  const std::uint32_t count = 4;
  binary.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : tetrahedron) {
    float record[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int axis = 0; axis < 3; ++axis) record[3 + 3 * k + axis] = static_cast<float>(f[k][axis] - offset[axis]);
    binary.append(reinterpret_cast<const char*>(record), sizeof record);
    binary.append(2, '\0');
  }
  test::writeText(dir.path("b.stl"), binary);
  EXPECT_TRUE(isClosedOrientedSurface(loadMesh(dir.path("b.stl"))));
  std::string nanBinary = binary;
  const float nan = NAN;
  std::memcpy(&nanBinary[84 + 50 + 12], &nan, 4);
  const std::string text = asciiStl(tetrahedron);
  std::string twoVertices = text;
  twoVertices.erase(twoVertices.find("vertex", twoVertices.find("vertex") + 1),
                    twoVertices.find('\n', twoVertices.find("vertex", twoVertices.find("vertex") + 1)) -
                        twoVertices.find("vertex", twoVertices.find("vertex") + 1) + 1);
  const HostileCase cases[] = {
      {"nan.stl", nanBinary, "triangle 1 has a non-finite or huge coordinate"},
      {"nantext.stl", "solid t\nfacet normal 0 0 0\nouter loop\nvertex nan 0 0\n", "three finite coordinates"},
      {"words.stl", "solid t\nfacet normal 0 0 0\nouter loop\nvertex one zero zero\n", "three finite coordinates"},
      {"two.stl", twoVertices, "a facet with 2 vertices"},
      {"cut.stl", text.substr(0, text.find("endfacet", text.find("endfacet") + 1) - 10), "truncated"},
  };
  for (const auto& c : cases) expectRejected(dir, c);
}

// A UTF-8 byte order mark before the first line is not content (it turned an OBJ's first
// vertex into an unknown keyword: "vertex index 4 out of range", issue 15), and a PLY header
// may hold any number of comments.
TEST(MeshIo, ByteOrderMarkAndLongHeadersAreRead) {
  test::TempDir dir;
  test::writeText(dir.path("bom.obj"), "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_EQ(loadMesh(dir.path("bom.obj")).positions.size(), 4u);
  test::writeText(dir.path("bom.off"), "\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadMesh(dir.path("bom.off")).triangles.size(), 1u);
  // a valid PLY with more header comments than the old reader's 10000-line guard
  std::string comments;
  for (int i = 0; i < 12000; ++i) comments += "comment line " + std::to_string(i) + "\n";
  test::writeText(dir.path("comments.ply"), "ply\nformat ascii 1.0\n" + comments +
                                                "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                                "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                                "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadMesh(dir.path("comments.ply")).triangles.size(), 1u);
}

// NUL bytes in a text mesh are refused from the file's start, before the whole file is
// allocated (gigabytes of them reached 2 GB of memory, issue 15).
TEST(MeshIo, NulBytesInTextMeshesAreRefusedEarly) {
  test::TempDir dir;
  const HostileCase cases[] = {
      {"zeros.obj", std::string(200000, '\0'), "binary data in a text mesh file (a NUL byte at offset 0)"},
      {"late.off", "OFF\n3 1 0\n" + std::string(100, '\0'), "a NUL byte at offset 10"},
  };
  for (const auto& c : cases) expectRejected(dir, c);
}

// A valid text header (OBJ, OFF, ASCII PLY) followed by gigabytes of anything is refused by its
// size before a byte is allocated for it (issue 15 item 8); the file here is sparse, so it costs
// no disk.
TEST(MeshIo, TextMeshesOverTheSizeCapAreRefusedUnread) {
  test::TempDir dir;
  const std::pair<const char*, const char*> files[] = {
      {"huge.obj", "v 0 0 0\n"},
      {"huge.off", "OFF\n3 1 0\n"},
      {"huge.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n"}};
  for (const auto& [name, header] : files) {
    const std::string path = dir.path(name);
    test::writeText(path, header);
    std::filesystem::resize_file(path, (1ull << 30) + 1);
    try {
      loadMesh(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find("1073741825 bytes, more than the 1 GiB a text mesh may be"),
                std::string::npos)
          << error.what();
    }
  }
}

// A binary PLY is read only as far as its header's elements can reach (a uchar-counted face
// list: at most 255 corners, any list at most 10^6), so gigabytes after a valid body are never
// read: the mesh loads, and the process does not grow by the file's size (issue 15 item 8).
TEST(MeshIo, BinaryPlyIsReadOnlyAsFarAsItsHeaderReaches) {
  test::TempDir dir;
  for (const std::string countType : {"uchar", "int"}) {  // an int-counted list: at most 10^6 entries
    const std::string path = dir.path("padded-" + countType + ".ply");
    std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list " + countType + " int vertex_indices\nend_header\n";
    const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    bytes.append(reinterpret_cast<const char*>(corners), sizeof corners);
    const std::int32_t three = 3;
    bytes.append(reinterpret_cast<const char*>(&three), countType == "uchar" ? 1 : 4);
    const std::int32_t face[3] = {0, 1, 2};
    bytes.append(reinterpret_cast<const char*>(face), sizeof face);
    test::writeText(path, bytes);
    std::filesystem::resize_file(path, (2ull << 30) + 7);  // sparse: 2 GiB of zeros after the body
    const Mesh mesh = loadMesh(path);
    EXPECT_EQ(mesh.positions.size(), 3u) << countType;
    EXPECT_EQ(mesh.triangles.size(), 1u) << countType;
  }
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  EXPECT_LT(usage.ru_maxrss, 1024 * 1024) << "peak KB: a file's 2 GiB were read";
}

TEST(MeshTopology, ClosedOrientedSurfaces) {
  EXPECT_TRUE(isClosedOrientedSurface(loadMesh("builtin:sphere")));
  EXPECT_TRUE(isClosedOrientedSurface(loadMesh("builtin:torus")));
  EXPECT_TRUE(isClosedOrientedSurface(loadMesh(test::sharedMesh("spot.obj"))));
  EXPECT_FALSE(isClosedOrientedSurface(loadMesh(test::sharedMesh("teapot.obj"))));          // open patches
  EXPECT_FALSE(isClosedOrientedSurface(loadMesh(test::sharedMesh("stanford-bunny.obj"))));  // holes in the base
  Mesh box = loadMesh("builtin:box");
  ASSERT_TRUE(isClosedOrientedSurface(box));
  std::swap(box.triangles[3][0], box.triangles[3][1]);  // one face flipped: orientation inconsistent
  EXPECT_FALSE(isClosedOrientedSurface(box));
  box = loadMesh("builtin:box");
  box.triangles.pop_back();  // a hole
  EXPECT_FALSE(isClosedOrientedSurface(box));
}

}  // namespace
}  // namespace aof
