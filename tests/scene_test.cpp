// Scene files: the repository's scenes parse, bad scenes give one-line errors naming the key.
#include <aof/error.h>
#include <aof/scene.h>
#include <aof/prepared_scene.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../host/cli/commands.h"
#include "test_support.h"

namespace aof {
namespace {

void expectSceneError(const std::string& json, const std::string& fragment) {
  try {
    parseScene(json, "bad.json");
    ADD_FAILURE() << "accepted: " << json;
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.kind(), ErrorKind::Input);
    EXPECT_EQ(message.rfind("bad.json: ", 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Scene, RepositoryScenesParse) {
  for (const char* name : {"demo.json", "bunny.json", "paper.json", "coplanar.json"}) {
    const Scene scene = loadScene(std::string(AOF_SOURCE_DIR) + "/scenes/" + name);
    EXPECT_FALSE(scene.objects.empty()) << name;
  }
  EXPECT_EQ(loadScene(std::string(AOF_SOURCE_DIR) + "/scenes/paper.json").objects.size(), 6u);
  // The glTF example (scenes/make_tabletop_gltf.py): four nodes with meshes, three tori of
  // which two share a mesh and the stretched one has its own.
  Scene tabletop = loadScene(std::string(AOF_SOURCE_DIR) + "/scenes/tabletop.gltf");
  ASSERT_EQ(tabletop.objects.size(), 4u);
  EXPECT_FALSE(tabletop.objects[0].casts);
  EXPECT_EQ(tabletop.objects[1].mesh, tabletop.objects[2].mesh);
  EXPECT_NE(tabletop.objects[1].mesh, tabletop.objects[3].mesh);
  EXPECT_EQ(loadSceneMeshes(tabletop)[1].triangles.size(), 2304u);
}

TEST(Scene, DemoFileMatchesTheEmbeddedDemo) {
  const auto embedded = nlohmann::json::parse(kDemoSceneJson);
  const auto file = nlohmann::json::parse(test::readText(std::string(AOF_SOURCE_DIR) + "/scenes/demo.json"));
  EXPECT_EQ(embedded, file) << "scenes/demo.json and the demo command's scene differ";
}

TEST(Scene, BadScenesNameTheKey) {
  const std::string object = R"({"mesh": "builtin:box"})";
  expectSceneError("{", "not valid JSON");
  expectSceneError("1e594050682422", "not valid JSON");  // number overflow: found by fuzz_scene_parser
  expectSceneError("[]", "expected a JSON object");
  expectSceneError("{}", "objects: expected a non-empty array");
  expectSceneError(R"({"objects": []})", "objects: expected a non-empty array");
  expectSceneError(R"({"objects": [{}]})", "objects[0].mesh: expected a non-empty string");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "scale": -1}]})", "objects[0].scale: value -1");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "scale": "big"}]})", "objects[0].scale: expected a number");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "translation": [1, 2]}]})",
                   "objects[0].translation: expected an array of 3");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "rotation": {"axis": [0, 0, 0]}}]})",
                   "objects[0].rotation.axis: zero-length");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "colour": [1, -1, 0]}]})", "objects[0].colour");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "bake": {"faceSize": 0}}]})", "objects[0].bake.faceSize");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "restOn": "table"}]})", "objects[0].restOn");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "bake": {"preset": "fastest"}}]})",
                   "objects[0].bake.preset: unknown preset 'fastest'");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "bake": {"simplify": -3}}]})", "objects[0].bake.simplify");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "spin": 3}]})", "objects[0].spin: unknown key");
  expectSceneError(R"({"image": {"width": 100000}, "objects": [)" + object + "]}", "image.width");
  // 8192 x 8192 took 3.3 GB to render (issue 15): at most 4096 x 4096 pixels in all
  expectSceneError(R"({"image": {"width": 8192, "height": 8192}, "objects": [)" + object + "]}",
                   "image.width: 8192 x 8192 pixels is more than a render holds");
  EXPECT_NO_THROW(parseScene(R"({"image": {"width": 8192, "height": 2048}, "objects": [)" + object + "]}", "s.json"));
  expectSceneError(R"({"camera": {"eye": [1, 1, 1], "target": [1, 1, 1]}, "objects": [)" + object + "]}",
                   "camera.target");
  expectSceneError(R"({"camera": {"eye": [0, 5, 0], "target": [0, 0, 0]}, "objects": [)" + object + "]}",
                   "camera.up: parallel");
  expectSceneError(R"({"frobnicate": 1, "objects": [)" + object + "]}", "frobnicate: unknown key");
  // counts with a fraction were truncated without a word (issue 15)
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "bake": {"faceSize": 8.5}}]})",
                   "objects[0].bake.faceSize: value 8.5 is not a whole number");
  expectSceneError(R"({"image": {"width": 320.5}, "objects": [)" + object + "]}", "image.width: expected a whole number");
  expectSceneError(R"({"objects": [{"mesh": "builtin:box", "scale": 1, "scale": 5}]})", "key 'scale' given twice");
}

TEST(Scene, RestOnPlacesObjectsOnTheGroundAndOnEachOther) {
  const Scene scene = parseScene(R"({"ground": {"height": 0.5}, "objects": [
      {"name": "low", "mesh": "builtin:box:x=1,y=1,z=1", "translation": [0, 7, 0], "restOn": "ground", "casts": false},
      {"name": "top", "mesh": "builtin:box:x=1,y=2,z=1", "translation": [0, -3, 0], "restOn": "low", "casts": false}]})",
                                 "rest.json");
  const PreparedScene prepared = prepareScene(scene, "");
  EXPECT_DOUBLE_EQ(prepared.scene.objects[0].translation.y, 1.0);  // box of height 1 on y = 0.5
  EXPECT_DOUBLE_EQ(prepared.scene.objects[1].translation.y, 2.5);  // height 2 on top at 1.5
}

// Instances of one mesh share one field and one self-occlusion, baked once per scene and held
// once (a copy per object held 2.85 GB for 4096 instances, issue 17), and one copy of the mesh (issue 15 item 8: 1024 instances baked 1024 fields; 256 instances of the
// bunny held 641 MB of mesh copies); the renderer and the ray tracer share the mesh's buffers
// and Embree scene too.
TEST(Scene, InstancesOfOneMeshShareOneBake) {
  std::string objects;
  for (int i = 0; i < 40; ++i)
    objects += std::string(i ? "," : "") + R"({"mesh": "builtin:torus:major=0.3,minor=0.1", "translation": [)" +
               std::to_string((i % 8) * 0.9) + ", 0.1, " + std::to_string((i / 8) * 0.9) +
               R"(], "bake": {"preset": "draft"}})";
  const Scene scene = parseScene(R"({"ground": {"height": 0, "size": 20}, "objects": [)" + objects + "]}", "many.json");
  std::size_t bakesFinished = 0;
  const PreparedScene prepared =
      prepareScene(scene, "", [&](std::uint64_t done, std::uint64_t total) { bakesFinished += done == total; });
  EXPECT_EQ(bakesFinished, 1u) << "one field for 40 instances";
  for (std::size_t k = 1; k < prepared.fields.size(); ++k) {
    ASSERT_TRUE(prepared.fields[k]);
    EXPECT_EQ(prepared.fields[k], prepared.fields[0]) << "one field in memory, shared (not a copy per instance)";
    EXPECT_EQ(prepared.selfOcclusion[k], prepared.selfOcclusion[0]) << "one self-occlusion, shared";
    EXPECT_EQ(&prepared.meshes[k], &prepared.meshes[0]) << "one mesh in memory, shared";
    EXPECT_EQ(prepared.meshes.hash(k), meshHash(prepared.meshes[0]));
  }
}

}  // namespace
}  // namespace aof
