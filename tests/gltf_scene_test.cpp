// glTF 2.0 scenes: nodes become scene objects placed by their world transforms, instances of
// a mesh share one field, a glTF scene bakes the same fields as the equivalent scene file, and
// a malformed or hostile file is one line naming the file and the element.
#include <aof/batch.h>
#include <aof/error.h>
#include <aof/mesh.h>
#include <aof/scene.h>

#include <gtest/gtest.h>

#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace aof {
namespace {

using Json = nlohmann::json;

// A glTF document with one buffer holding the meshes given (float positions, uint32 indices);
// the caller adds nodes and scenes.
struct GltfDocument {
  Json json;
  std::string buffer;
  std::string bufferUri;  // for writeText with an external buffer: this URI instead of the .bin

  void addMesh(const Mesh& mesh, const std::string& name) {
    const std::size_t positionsAt = buffer.size();
    for (const auto& p : mesh.positions)
      for (int i = 0; i < 3; ++i) {
        const float value = static_cast<float>(p[i]);
        buffer.append(reinterpret_cast<const char*>(&value), 4);
      }
    const std::size_t indicesAt = buffer.size();
    for (const auto& t : mesh.triangles) buffer.append(reinterpret_cast<const char*>(t.data()), 12);
    const std::size_t views = json["bufferViews"].size(), accessors = json["accessors"].size();
    json["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", positionsAt}, {"byteLength", indicesAt - positionsAt}});
    json["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", indicesAt}, {"byteLength", buffer.size() - indicesAt}});
    const MeshBounds box = meshBounds(mesh);
    json["accessors"].push_back({{"bufferView", views},
                                 {"componentType", 5126},
                                 {"count", mesh.positions.size()},
                                 {"type", "VEC3"},
                                 {"min", {float(box.low.x), float(box.low.y), float(box.low.z)}},
                                 {"max", {float(box.high.x), float(box.high.y), float(box.high.z)}}});
    json["accessors"].push_back(
        {{"bufferView", views + 1}, {"componentType", 5125}, {"count", 3 * mesh.triangles.size()}, {"type", "SCALAR"}});
    json["meshes"].push_back(
        {{"name", name}, {"primitives", {{{"attributes", {{"POSITION", accessors}}}, {"indices", accessors + 1}}}}});
  }

  // Text glTF with the buffer beside it (external .bin) or as a data URI.
  void writeText(const std::string& path, bool externalBuffer) {
    Json document = header();
    if (externalBuffer) {
      const std::string bin = std::filesystem::path(path).replace_extension(".bin").string();
      std::ofstream(bin, std::ios::binary) << buffer;
      const std::string uri = bufferUri.empty() ? std::filesystem::path(bin).filename().string() : bufferUri;
      document["buffers"] = {{{"byteLength", buffer.size()}, {"uri", uri}}};
    } else {
      document["buffers"] = {
          {{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
    }
    test::writeText(path, document.dump(1));
  }

  void writeBinary(const std::string& path) {
    Json document = header();
    document["buffers"] = {{{"byteLength", buffer.size()}}};
    std::string text = document.dump();
    while (text.size() % 4) text += ' ';
    std::string bin = buffer;
    while (bin.size() % 4) bin += '\0';
    std::string out = "glTF";
    auto word = [&](std::uint32_t value) { out.append(reinterpret_cast<const char*>(&value), 4); };
    word(2);
    word(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    word(static_cast<std::uint32_t>(text.size()));
    word(0x4E4F534A);
    out += text;
    word(static_cast<std::uint32_t>(bin.size()));
    word(0x004E4942);
    out += bin;
    std::ofstream(path, std::ios::binary) << out;
  }

 private:
  Json header() const {
    Json document = json;
    document["asset"] = {{"version", "2.0"}};
    return document;
  }
  static std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
      std::uint32_t chunk = static_cast<unsigned char>(bytes[i]) << 16;
      if (i + 1 < bytes.size()) chunk |= static_cast<unsigned char>(bytes[i + 1]) << 8;
      if (i + 2 < bytes.size()) chunk |= static_cast<unsigned char>(bytes[i + 2]);
      out += digits[(chunk >> 18) & 63];
      out += digits[(chunk >> 12) & 63];
      out += i + 1 < bytes.size() ? digits[(chunk >> 6) & 63] : '=';
      out += i + 2 < bytes.size() ? digits[chunk & 63] : '=';
    }
    return out;
  }
};

// The mesh as a glTF stores it: positions rounded to float.
Mesh asFloats(Mesh mesh) {
  for (auto& p : mesh.positions) p = glm::dvec3(glm::vec3(p));
  return mesh;
}

// A torus used by three nodes (two rigid with uniform scale, one a child of a moved parent,
// one stretched), a floor quad that only receives, a sphere far away, and a camera.
GltfDocument makeTestScene() {
  GltfDocument doc;
  doc.addMesh(makeBuiltinMesh("builtin:torus"), "torus");
  Mesh floor;
  floor.positions = {{-6, 0, -6}, {6, 0, -6}, {6, 0, 6}, {-6, 0, 6}};
  floor.triangles = {{{0, 2, 1}}, {{0, 3, 2}}};
  doc.addMesh(floor, "floor");
  doc.addMesh(makeBuiltinMesh("builtin:sphere:subdivisions=2"), "ball");
  const double s = std::sqrt(0.5);
  doc.json["nodes"] = {{{"name", "torus a"},
                        {"mesh", 0},
                        {"translation", {-2, 0.3, 0}},
                        {"extras", {{"aof", {{"bake", {{"preset", "draft"}}}}}}}},
                       {{"name", "parent"}, {"translation", {2, 0, 0}}, {"children", {2}}},
                       {{"name", "torus b"},
                        {"mesh", 0},
                        {"translation", {0, 0.3, 0}},
                        {"rotation", {0, s, 0, s}},
                        {"scale", {0.5, 0.5, 0.5}},
                        {"extras", {{"aof", {{"bake", {{"preset", "draft"}}}}}, {"blender", "ignored"}}}},
                       {{"name", "stretched"},
                        {"mesh", 0},
                        {"translation", {0, 0.3, -2.5}},
                        {"scale", {1, 2, 1}},
                        {"extras", {{"aof", {{"bake", {{"preset", "draft"}}}}}}}},
                       {{"name", "floor"}, {"mesh", 1}, {"extras", {{"aof", {{"casts", false}}}}}},
                       {{"name", "far ball"},
                        {"mesh", 2},
                        {"translation", {400, 30, 0}},
                        {"extras", {{"aof", {{"bake", {{"preset", "draft"}}}}}}}},
                       {{"name", "camera"}, {"camera", 0}, {"translation", {0, 3, 8}}}};
  doc.json["cameras"] = {
      {{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}, {"aspectRatio", 2.0}}}}};
  doc.json["scenes"] = {{{"nodes", {0, 1, 3, 4, 5, 6}}, {"extras", {{"aof", {{"ambient", {1, 1, 1}}}}}}}};
  doc.json["scene"] = 0;
  return doc;
}

const SceneObject& named(const Scene& scene, const std::string& name) {
  for (const auto& object : scene.objects)
    if (object.name == name) return object;
  throw std::runtime_error("no object " + name);
}

TEST(GltfScene, NodesBecomeObjectsPlacedByTheirWorldTransforms) {
  test::TempDir dir;
  makeTestScene().writeBinary(dir.path("scene.glb"));
  Scene scene = loadScene(dir.path("scene.glb"));
  ASSERT_EQ(scene.objects.size(), 5u);
  EXPECT_FALSE(scene.hasGround);
  EXPECT_EQ(scene.ambient, glm::vec3(1.0f));
  EXPECT_EQ(scene.width, 640);
  EXPECT_EQ(scene.height, 320) << "the camera's aspect ratio";
  EXPECT_NEAR(scene.fovYDegrees, glm::degrees(0.7), 1e-9);
  EXPECT_NEAR(glm::length(scene.eye - glm::dvec3(0, 3, 8)), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(glm::normalize(scene.target - scene.eye) - glm::dvec3(0, 0, -1)), 0.0, 1e-12);
  EXPECT_EQ(scene.clipNear, 0.1) << "the camera's znear";
  EXPECT_EQ(scene.clipFar, 0.0) << "no zfar: infinite, the renderer's default";
  EXPECT_GT(glm::length(scene.target - scene.eye), 1.0) << "aimed at the objects' depth, not 1 unit ahead";
  EXPECT_FALSE(named(scene, "floor").casts);
  EXPECT_TRUE(named(scene, "floor").receives);
  EXPECT_EQ(named(scene, "torus a").bake.faceSize, 8u) << "extras.aof.bake: the draft preset";

  const SceneMeshes meshes = loadSceneMeshes(scene);
  const Mesh torus = asFloats(makeBuiltinMesh("builtin:torus"));
  // torus b: parent translation (2, 0, 0), then its own T * R(90 degrees about y) * S(0.5).
  const SceneObject& b = named(scene, "torus b");
  const glm::dmat4 expected = glm::translate(glm::dmat4(1.0), glm::dvec3(2, 0.3, 0)) *
                              glm::rotate(glm::dmat4(1.0), glm::radians(90.0), glm::dvec3(0, 1, 0)) *
                              glm::scale(glm::dmat4(1.0), glm::dvec3(0.5));
  EXPECT_EQ(b.mesh, named(scene, "torus a").mesh) << "instances share one mesh";
  EXPECT_NEAR(b.scale, 0.5, 1e-12);
  for (std::size_t i = 0; i < torus.positions.size(); i += 97)
    EXPECT_NEAR(glm::length(b.toWorld(torus.positions[i]) - glm::dvec3(expected * glm::dvec4(torus.positions[i], 1.0))),
                0.0, 1e-12);
  // The stretched node: its scale is in its own copy of the vertices.
  const SceneObject& stretched = named(scene, "stretched");
  EXPECT_NE(stretched.mesh, named(scene, "torus a").mesh);
  EXPECT_EQ(stretched.scale, 1.0);
  const std::size_t k = &stretched - scene.objects.data();
  for (std::size_t i = 0; i < torus.positions.size(); i += 97) {
    const glm::dvec3 want = glm::dvec3(0, 0.3, -2.5) + torus.positions[i] * glm::dvec3(1, 2, 1);
    EXPECT_NEAR(glm::length(stretched.toWorld(meshes[k].positions[i]) - want), 0.0, 1e-12);
  }
  EXPECT_EQ(meshHash(meshes[0]), meshHash(torus)) << "the glTF's triangles, as stored";
}

// A camera far from the objects (issue 16: 2CylinderEngine's is ~1580 units away) keeps its
// znear and zfar, and the renderer's depth range follows the objects' depth, not a target 1
// unit ahead (which clipped everything beyond 1000 units). A ground given as an object turns
// the ground on.
TEST(GltfScene, FarCamerasKeepTheirClipPlanesAndGroundObjectsTurnTheGroundOn) {
  test::TempDir dir;
  GltfDocument doc = makeTestScene();
  doc.json["nodes"][6]["translation"] = {0, 3, 1580};
  doc.json["cameras"][0]["perspective"]["zfar"] = 5000.0;
  doc.json["scenes"][0]["extras"]["aof"]["ground"] = {{"height", -0.5}, {"size", 40}};
  doc.writeBinary(dir.path("far.glb"));
  const Scene scene = loadScene(dir.path("far.glb"));
  EXPECT_EQ(scene.clipNear, 0.1);
  EXPECT_EQ(scene.clipFar, 5000.0);
  const double depth = glm::length(scene.target - scene.eye);
  EXPECT_GT(depth, 1500.0) << "the target at the objects' depth";
  EXPECT_LT(depth, 1700.0);
  EXPECT_TRUE(scene.hasGround) << "extras.aof.ground as an object";
  EXPECT_EQ(scene.groundHeight, -0.5);
  EXPECT_EQ(scene.groundSize, 40.0);
}

TEST(GltfScene, BinaryTextAndExternalBufferReadTheSame) {
  test::TempDir dir;
  GltfDocument doc = makeTestScene();
  doc.writeBinary(dir.path("a.glb"));
  doc.writeText(dir.path("b.gltf"), false);
  doc.writeText(dir.path("c.gltf"), true);
  std::vector<std::vector<std::uint64_t>> hashes;
  for (const char* name : {"a.glb", "b.gltf", "c.gltf"}) {
    Scene scene = loadScene(dir.path(name));
    std::vector<std::uint64_t> row;
    const SceneMeshes meshes = loadSceneMeshes(scene);
    for (std::size_t k = 0; k < meshes.size(); ++k) row.push_back(meshHash(meshes[k]));
    hashes.push_back(row);
  }
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
}

// The same objects as a scene file (the torus written as an OBJ of the glTF's float
// positions) bake byte-identical fields: the key is the mesh content, not where it came from.
TEST(GltfScene, BakesTheFieldsTheEquivalentSceneFileBakes) {
  test::TempDir dir;
  makeTestScene().writeBinary(dir.path("scene.glb"));
  const Scene gltf = loadScene(dir.path("scene.glb"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  const SceneBakeReport report = bakeScene(gltf, options);
  ASSERT_EQ(report.items.size(), 2u) << "the two rigid tori share a field; the stretched one has its own";
  ASSERT_EQ(report.skipped.size(), 2u);
  std::set<std::string> skipped;
  for (const auto& skip : report.skipped) skipped.insert(skip.name);
  EXPECT_EQ(skipped, (std::set<std::string>{"floor", "far ball"}));

  const Mesh torus = asFloats(makeBuiltinMesh("builtin:torus"));
  std::FILE* obj = std::fopen(dir.path("torus.obj").c_str(), "w");
  // 17 digits: the OBJ reader reads doubles, so the text must hold the glTF's floats exactly.
  for (const auto& p : torus.positions) std::fprintf(obj, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
  for (const auto& t : torus.triangles) std::fprintf(obj, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
  std::fclose(obj);
  const Scene json = parseScene(R"({"ground": false, "objects": [
      {"name": "torus a", "mesh": "torus.obj", "translation": [-2, 0.3, 0], "bake": {"preset": "draft"}},
      {"name": "floor", "mesh": "builtin:box:x=12,y=0.01,z=12", "casts": false}]})",
                                dir.path("scene.json"));
  const SceneBakeReport same = bakeScene(json, options);
  ASSERT_EQ(same.items.size(), 1u);
  EXPECT_EQ(same.items[0].status, SceneBakeItem::Status::Cached) << "the glTF's torus field, found by content";
  bool found = false;
  for (const auto& item : report.items) found = found || item.cacheKey == same.items[0].cacheKey;
  EXPECT_TRUE(found);
}

// Edits a valid document, writes it and expects a one-line input error that names the file
// and contains `needle`.
void expectRejected(const std::string& what, const std::function<void(GltfDocument&)>& edit, const std::string& needle,
                    bool binary = false) {
  test::TempDir dir;
  GltfDocument doc = makeTestScene();
  edit(doc);
  const std::string path = dir.path(binary ? "bad.glb" : "bad.gltf");
  binary ? doc.writeBinary(path) : doc.writeText(path, true);
  try {
    Scene scene = loadScene(path);
    (void)loadSceneMeshes(scene);
    ADD_FAILURE() << what << ": accepted";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::Input) << what;
    EXPECT_EQ(message.rfind(path, 0), 0u) << what << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
    EXPECT_NE(message.find(needle), std::string::npos) << what << ": " << message;
  }
}

TEST(GltfScene, RejectsMalformedAndHostileFiles) {
  expectRejected(
      "accessor past its view", [](GltfDocument& d) { d.json["accessors"][0]["count"] = 100000; }, "overrun");
  expectRejected(
      "accessor offset past its view", [](GltfDocument& d) { d.json["accessors"][1]["byteOffset"] = 1u << 30; },
      "overrun");
  expectRejected(
      "view past its buffer", [](GltfDocument& d) { d.json["bufferViews"][0]["byteLength"] = 1u << 30; },
      "buffer view 0 lies outside its buffer");
  expectRejected(
      "index out of range",
      [](GltfDocument& d) {
        std::uint32_t big = 1u << 30;
        std::memcpy(&d.buffer[d.json["bufferViews"][1]["byteOffset"].get<std::size_t>()], &big, 4);
      },
      "vertices");
  expectRejected(
      "missing accessor", [](GltfDocument& d) { d.json["meshes"][0]["primitives"][0]["indices"] = 99; },
      "indices accessor out of bounds");
  // Found by fuzzing: a negative accessor index was checked as if it were 0.
  expectRejected(
      "negative POSITION accessor",
      [](GltfDocument& d) { d.json["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = -1; }, "POSITION: accessor -1 does not exist");
  expectRejected(
      "float indices", [](GltfDocument& d) { d.json["accessors"][1]["componentType"] = 5126; }, "unsigned integers");
  expectRejected(
      "integer positions", [](GltfDocument& d) { d.json["accessors"][0]["componentType"] = 5125; },
      "component type 5125, expected FLOAT or (KHR_mesh_quantization) byte or short");
  expectRejected(
      "sparse accessor",
      [](GltfDocument& d) {
        d.json["accessors"][0]["sparse"] = {
            {"count", 1}, {"indices", {{"bufferView", 1}, {"componentType", 5125}}}, {"values", {{"bufferView", 0}}}};
      },
      "sparse");
  expectRejected(
      "node cycle", [](GltfDocument& d) { d.json["nodes"][2]["children"] = {1}; }, "not a tree");
  // read as 2.0 or composed silently before (issue 15)
  expectRejected(
      "projective matrix",
      [](GltfDocument& d) {
        d.json["nodes"][0].erase("translation");
        d.json["nodes"][0].erase("rotation");
        d.json["nodes"][0].erase("scale");
        d.json["nodes"][0]["matrix"] = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
      },
      "projective");
  expectRejected(
      "matrix with TRS",
      [](GltfDocument& d) {
        d.json["nodes"][0]["matrix"] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};  // not the identity
        d.json["nodes"][0]["translation"] = {1, 2, 3};
      },
      "given with translation, rotation or scale");
  expectRejected(
      "negative mesh", [](GltfDocument& d) { d.json["nodes"][0]["mesh"] = -1; }, "nodes[0].mesh -1 is not an index");
  expectRejected(
      "missing node", [](GltfDocument& d) { d.json["scenes"][0]["nodes"].push_back(42); }, "nodes[42] does not exist");
  expectRejected(
      "required extension",
      [](GltfDocument& d) {
        d.json["extensionsRequired"] = {"EXT_meshopt_compression"};
        d.json["extensionsUsed"] = {"EXT_meshopt_compression"};
      },
      "extensionsRequired: 'EXT_meshopt_compression' is not supported");
  expectRejected(
      "unknown aof key", [](GltfDocument& d) { d.json["nodes"][0]["extras"]["aof"]["shadow"] = 1; },
      "nodes[0].extras.aof.shadow: unknown key");
  expectRejected(
      "absurd bake setting", [](GltfDocument& d) { d.json["nodes"][0]["extras"]["aof"]["bake"]["faceSize"] = 1e9; },
      "faceSize");
  expectRejected(
      "singular transform",
      [](GltfDocument& d) {
        d.json["nodes"][0]["scale"] = {0, 0, 0};
      },
      "singular world transform");
  expectRejected(
      "huge translation",
      [](GltfDocument& d) {
        d.json["nodes"][0]["translation"] = {1e300, 0, 0};
      },
      "translation: a non-finite or huge number");
  expectRejected(
      "Draco primitive whose buffer view is not Draco data",
      [](GltfDocument& d) {
        d.json["meshes"][0]["primitives"][0]["extensions"] = {
            {"KHR_draco_mesh_compression", {{"bufferView", 0}, {"attributes", {{"POSITION", 0}}}}}};
      },
      "meshes[0].primitives[0].extensions.KHR_draco_mesh_compression: Draco could not decode it");
  expectRejected(
      "Draco primitive without a buffer view",
      [](GltfDocument& d) {
        d.json["meshes"][0]["primitives"][0]["extensions"] = {
            {"KHR_draco_mesh_compression", {{"bufferView", 9}, {"attributes", {{"POSITION", 0}}}}}};
      },
      "KHR_draco_mesh_compression: buffer view 9 does not exist");
  expectRejected(
      "external buffer is a folder", [](GltfDocument& d) { d.bufferUri = "."; }, "not a regular file");
  expectRejected(
      "external buffer is a device", [](GltfDocument& d) { d.bufferUri = "/dev/zero"; },
      "not found : /dev/zero");  // URIs resolve against the file's folder
  expectRejected(
      "external buffer missing", [](GltfDocument& d) { d.bufferUri = "nowhere.bin"; }, "not found : nowhere.bin");
  expectRejected(
      "no scene",
      [](GltfDocument& d) {
        d.json.erase("scenes");
        d.json.erase("scene");
      },
      "scene");

  // The container itself.
  test::TempDir dir;
  const std::string glb = dir.path("x.glb");
  makeTestScene().writeBinary(glb);
  const std::string good = test::readText(glb);
  auto rejects = [&](const std::string& what, std::string bytes, const std::string& needle) {
    std::ofstream(glb, std::ios::binary | std::ios::trunc) << bytes;
    try {
      (void)loadScene(glb);
      ADD_FAILURE() << what << ": accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(glb, 0), 0u) << what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << what << ": " << e.what();
    }
  };
  rejects("truncated", good.substr(0, good.size() / 2), "length");
  rejects("header only", good.substr(0, 10), "truncated");
  std::string version = good;
  version[4] = 1;
  rejects("version 1", version, "version");
  std::string chunk = good;
  chunk[12] = char(0xff), chunk[13] = char(0xff), chunk[14] = char(0xff);
  rejects("JSON chunk overruns", chunk, "chunk");
  rejects("not glTF", "{ not json", "parse error");
  rejects("empty", "", "too short");
  // extras nested 20000 deep: tinygltf's recursive walk overflowed the stack (issue 15); the
  // same brackets inside a string are only text
  const std::string deep = std::string(20000, '[') + std::string(20000, ']');
  rejects("version 3", R"({"asset": {"version": "3.0"}, "scenes": [{"nodes": []}]})", "asset.version '3.0'");
  rejects("glTF 1.0, no asset", R"({"nodes": {"node_1": {"meshes": ["mesh_1"]}}, "scene": "defaultScene"})",
          "glTF 1.0: only glTF 2.0 is read");
  rejects("glTF 1.0 by version", R"({"asset": {"version": "1.0"}, "meshes": {}})", "glTF 1.0");
  rejects("deep extras", R"({"asset": {"version": "2.0", "extras": )" + deep + "}}", "nested deeper than 256");
  std::string textual = R"({"asset": {"version": "2.0", "extras": ")" + deep + R"("}, "scenes": [{"nodes": []}]})";
  try {
    parseGltfScene(textual, "string.gltf");
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()).find("nested deeper"), std::string::npos) << error.what();
  }
}

TEST(GltfScene, CommandLineBakesAndRendersAGlb) {
  test::TempDir dir;
  makeTestScene().writeBinary(dir.path("scene.glb"));
  const auto bake = test::runAof("bake " + dir.path("scene.glb") + " --cache " + dir.path("cache"));
  ASSERT_EQ(bake.exitCode, 0) << bake.err;
  EXPECT_NE(bake.err.find("far ball: no receiver within r_far"), std::string::npos) << bake.err;
  EXPECT_NE(bake.err.find("[1/"), std::string::npos) << "each field's line counts: " << bake.err;
  const auto render = test::runAof("render " + dir.path("scene.glb") + " --cache " + dir.path("cache") +
                                   " --size 160x80 -o " + dir.path("scene.png"));
  ASSERT_EQ(render.exitCode, 0) << render.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path("scene.png")));
}

// KHR_mesh_quantization (what gltfpack writes): positions as normalised shorts, scaled back
// by the node; the same triangles as the float file within the quantisation step.
TEST(GltfScene, QuantizedPositionsReadAsTheirFloats) {
  test::TempDir dir;
  const Mesh box = makeBuiltinMesh("builtin:box:x=2,y=1,z=0.5");  // corners within +-1
  GltfDocument doc;
  doc.addMesh(box, "box");
  // Replace the float positions by normalised shorts in a view of their own.
  const std::size_t at = doc.buffer.size();
  for (const auto& p : box.positions)
    for (int i = 0; i < 4; ++i) {  // 4 shorts per vertex: glTF aligns each element to 4 bytes
      const std::int16_t value = i < 3 ? static_cast<std::int16_t>(std::lround(p[i] * 32767.0)) : 0;
      doc.buffer.append(reinterpret_cast<const char*>(&value), 2);
    }
  doc.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", doc.buffer.size() - at},
                                     {"byteStride", 8}});
  doc.json["accessors"][0] = {{"bufferView", 2}, {"componentType", 5122}, {"normalized", true},
                              {"count", box.positions.size()}, {"type", "VEC3"}, {"min", {-1, -0.5, -0.25}},
                              {"max", {1, 0.5, 0.25}}};
  doc.json["extensionsUsed"] = {"KHR_mesh_quantization"};
  doc.json["extensionsRequired"] = {"KHR_mesh_quantization"};
  doc.json["nodes"] = {{{"name", "box"}, {"mesh", 0}, {"scale", {3, 3, 3}}}};
  doc.json["scenes"] = {{{"nodes", {0}}}};
  doc.writeBinary(dir.path("quantized.glb"));
  Scene scene = loadScene(dir.path("quantized.glb"));
  const SceneMeshes meshes = loadSceneMeshes(scene);
  ASSERT_EQ(meshes[0].positions.size(), box.positions.size());
  for (std::size_t i = 0; i < box.positions.size(); ++i)
    EXPECT_NEAR(glm::length(scene.objects[0].toWorld(meshes[0].positions[i]) - 3.0 * box.positions[i]), 0.0,
                3.0 * 1.0 / 32767.0)
        << i;
}

// KHR_draco_mesh_compression (Debian's libdraco decodes it): a torus encoded with Draco, its
// accessors describing the decoded data only (no buffer view), reads as the same triangles,
// positions within the encoder's 16-bit quantisation; a cut-off Draco buffer is one line.
TEST(GltfScene, DracoCompressedMeshesAreDecoded) {
  test::TempDir dir;
  const Mesh torus = makeBuiltinMesh("builtin:torus");
  draco::TriangleSoupMeshBuilder builder;
  builder.Start(static_cast<int>(torus.triangles.size()));
  const int position = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  for (std::size_t f = 0; f < torus.triangles.size(); ++f) {
    float corner[3][3];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) corner[k][i] = static_cast<float>(torus.positions[torus.triangles[f][k]][i]);
    builder.SetAttributeValuesForFace(position, draco::FaceIndex(static_cast<std::uint32_t>(f)), corner[0], corner[1],
                                      corner[2]);
  }
  const std::unique_ptr<draco::Mesh> soup = builder.Finalize();
  ASSERT_TRUE(soup);
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 16);
  draco::EncoderBuffer encoded;
  ASSERT_TRUE(encoder.EncodeMeshToBuffer(*soup, &encoded).ok());

  auto write = [&](std::size_t bytes, const std::string& path) {
    GltfDocument doc;
    doc.buffer.assign(encoded.data(), bytes);
    doc.json["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", bytes}}};
    const MeshBounds box = meshBounds(torus);
    doc.json["accessors"] = {{{"componentType", 5126}, {"count", torus.positions.size()}, {"type", "VEC3"},
                              {"min", {box.low.x, box.low.y, box.low.z}}, {"max", {box.high.x, box.high.y, box.high.z}}},
                             {{"componentType", 5125}, {"count", 3 * torus.triangles.size()}, {"type", "SCALAR"}}};
    doc.json["meshes"] = {{{"name", "torus"},
                           {"primitives",
                            {{{"attributes", {{"POSITION", 0}}},
                              {"indices", 1},
                              {"extensions",
                               {{"KHR_draco_mesh_compression",
                                 {{"bufferView", 0}, {"attributes", {{"POSITION", soup->attribute(position)->unique_id()}}}}}}}}}}}};
    doc.json["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    doc.json["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    doc.json["nodes"] = {{{"name", "torus"}, {"mesh", 0}}};
    doc.json["scenes"] = {{{"nodes", {0}}}};
    doc.writeBinary(path);
  };
  write(encoded.size(), dir.path("draco.glb"));
  Scene scene = loadScene(dir.path("draco.glb"));
  const SceneMeshes meshes = loadSceneMeshes(scene);
  ASSERT_EQ(meshes.size(), 1u);
  const Mesh& decoded = meshes[0];
  EXPECT_EQ(decoded.triangles.size(), torus.triangles.size());
  // Draco reorders the points: compare every decoded triangle with the nearest original one
  // through their centroids, and the bounds.
  const MeshBounds original = meshBounds(torus), read = meshBounds(decoded);
  EXPECT_NEAR(glm::length(original.low - read.low), 0.0, 1e-4);
  EXPECT_NEAR(glm::length(original.high - read.high), 0.0, 1e-4);
  std::vector<glm::dvec3> centroids;
  for (const auto& t : torus.triangles)
    centroids.push_back((torus.positions[t[0]] + torus.positions[t[1]] + torus.positions[t[2]]) / 3.0);
  double worst = 0;
  for (const auto& t : decoded.triangles) {
    const glm::dvec3 c = (decoded.positions[t[0]] + decoded.positions[t[1]] + decoded.positions[t[2]]) / 3.0;
    double nearest = 1e9;
    for (const glm::dvec3& o : centroids) nearest = std::min(nearest, glm::length(c - o));
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 1e-4) << "every decoded triangle is an original one (16-bit quantisation of a ~2.6 wide torus)";

  write(encoded.size() / 2, dir.path("cut.glb"));
  EXPECT_THROW(
      {
        try {
          Scene cut = loadScene(dir.path("cut.glb"));
          loadSceneMeshes(cut);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("KHR_draco_mesh_compression: Draco could not decode it"), std::string::npos)
              << e.what();
          throw;
        }
      },
      Error);
}

// EXT_mesh_gpu_instancing: each instance is an object placed by node x instance transform;
// rigid instances share one mesh, and so one field.
TEST(GltfScene, GpuInstancesBecomeObjectsSharingTheirMesh) {
  test::TempDir dir;
  GltfDocument doc;
  doc.addMesh(makeBuiltinMesh("builtin:box"), "box");
  const std::size_t at = doc.buffer.size();
  const float translations[3][3] = {{0, 0, 0}, {2, 0, 0}, {0, 0, 3}};
  const float scales[3][3] = {{1, 1, 1}, {0.5, 0.5, 0.5}, {2, 2, 2}};
  doc.buffer.append(reinterpret_cast<const char*>(translations), sizeof translations);
  doc.buffer.append(reinterpret_cast<const char*>(scales), sizeof scales);
  doc.json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", sizeof translations}});
  doc.json["bufferViews"].push_back(
      {{"buffer", 0}, {"byteOffset", at + sizeof translations}, {"byteLength", sizeof scales}});
  doc.json["accessors"].push_back({{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  doc.json["accessors"].push_back({{"bufferView", 3}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}});
  doc.json["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  doc.json["nodes"] = {{{"name", "crates"},
                        {"mesh", 0},
                        {"translation", {0, 1, 0}},
                        {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", 2}, {"SCALE", 3}}}}}}}}};
  doc.json["scenes"] = {{{"nodes", {0}}}};
  doc.writeBinary(dir.path("instances.glb"));
  const Scene scene = loadScene(dir.path("instances.glb"));
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(scene.objects[2].name, "crates [2]");
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(scene.objects[i].mesh, scene.objects[0].mesh) << "one mesh for every rigid instance";
    EXPECT_NEAR(glm::length(scene.objects[i].translation -
                            glm::dvec3(translations[i][0], 1.0 + translations[i][1], translations[i][2])),
                0.0, 1e-9)
        << i;
    EXPECT_NEAR(scene.objects[i].scale, scales[i][0], 1e-9) << i;
  }
}

// Without a camera, the view frames the objects' box: a long model fills the image (every
// corner inside it, and the widest at least 60% of the way to its edge), not the middle of
// its bounding sphere's view.
TEST(GltfScene, WithoutACameraALongModelFillsTheImage) {
  test::TempDir dir;
  GltfDocument doc;
  doc.addMesh(makeBuiltinMesh("builtin:box:x=10,y=0.5,z=0.5"), "beam");
  doc.json["nodes"] = {{{"name", "beam"}, {"mesh", 0}}};
  doc.json["scenes"] = {{{"nodes", {0}}}};
  doc.writeBinary(dir.path("beam.glb"));
  const Scene scene = loadScene(dir.path("beam.glb"));
  const glm::dmat4 clip = glm::perspective(glm::radians(scene.fovYDegrees), double(scene.width) / scene.height,
                                           0.01, 1000.0) *
                          glm::lookAt(scene.eye, scene.target, scene.up);
  double widest = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec4 p = clip * glm::dvec4((corner & 1) ? 5 : -5, (corner & 2) ? 0.25 : -0.25, (corner & 4) ? 0.25 : -0.25, 1);
    const double x = p.x / p.w, y = p.y / p.w;
    EXPECT_LT(std::fabs(x), 1.0) << corner;
    EXPECT_LT(std::fabs(y), 1.0) << corner;
    widest = std::max({widest, std::fabs(x), std::fabs(y)});
  }
  EXPECT_GT(widest, 0.6) << "the beam fills the view";
}

// A file with one model and nothing it could shadow (most assets): a ground is added at its
// lowest point and said so; --no-ground leaves it without, and the skip names the fix.
TEST(GltfScene, ALoneModelStandsOnAnAddedGround) {
  test::TempDir dir;
  GltfDocument doc = makeTestScene();
  doc.json["scenes"][0]["nodes"] = {0};  // torus a alone, its lowest point at 0.3 - 0.25
  doc.writeBinary(dir.path("lone.glb"));
  const Scene scene = loadScene(dir.path("lone.glb"));
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_TRUE(scene.hasGround);
  EXPECT_TRUE(scene.groundAdded);
  const Mesh torus = makeBuiltinMesh("builtin:torus");
  double lowest = 1e30;
  for (const auto& p : torus.positions) lowest = std::min(lowest, scene.objects[0].toWorld(p).y);
  EXPECT_NEAR(scene.groundHeight, lowest, 1e-6);  // the glTF stores floats
  EXPECT_GT(scene.groundSize, 2.0 * 2.0) << "reaches past the model at x = -2";

  const auto bake = test::runAof("bake " + dir.path("lone.glb") + " --cache " + dir.path("cache"));
  ASSERT_EQ(bake.exitCode, 0) << bake.err;
  EXPECT_NE(bake.err.find("added a ground under it"), std::string::npos) << bake.err;
  EXPECT_EQ(bake.err.find("skipped objects[0]"), std::string::npos) << bake.err;
  const auto bare = test::runAof("bake " + dir.path("lone.glb") + " --no-ground --cache " + dir.path("cache"));
  ASSERT_EQ(bare.exitCode, 0) << bare.err;
  EXPECT_NE(bare.err.find("no receiver in the scene (give it a ground"), std::string::npos) << bare.err;
  // A file that says what it wants about the ground gets nothing added.
  doc.json["scenes"][0]["extras"]["aof"]["ground"] = false;
  doc.writeBinary(dir.path("without.glb"));
  EXPECT_FALSE(loadScene(dir.path("without.glb")).hasGround);
}

}  // namespace
}  // namespace aof
