// The main job on an embedded default: bake the built-in demo scene's occluders and render
// it, so that it runs from a fresh clone alone.
#include <aof/error.h>
#include <aof/field_io.h>
#include <aof/self_io.h>
#include "util/log.h"
#include <aof/scene.h>
#include <aof/prepared_scene.h>
#include <aof_gl/renderer.h>

#include <cstdio>
#include <filesystem>

#include "commands.h"

namespace aof {

const char* const kDemoSceneJson = R"json({
  "image": {"width": 800, "height": 500},
  "camera": {"eye": [0.6, 2.6, 5.2], "target": [0.2, 0.45, 0.0], "up": [0, 1, 0], "fovY": 40},
  "ambient": [0.85, 0.88, 0.95],
  "light": {"direction": [-0.5, -1.0, -0.35], "colour": [0.25, 0.24, 0.22]},
  "ground": {"height": 0.0, "size": 14, "colour": [0.78, 0.76, 0.72]},
  "objects": [
    {"name": "sphere", "mesh": "builtin:sphere:subdivisions=3", "translation": [-1.5, 0.55, 0.2], "scale": 0.55,
     "colour": [0.75, 0.32, 0.25]},
    {"name": "torus", "mesh": "builtin:torus:major=0.55,minor=0.2", "translation": [0.1, 0.2, 0.6],
     "rotation": {"axis": [0, 1, 0], "degrees": 20}, "colour": [0.3, 0.55, 0.75]},
    {"name": "box", "mesh": "builtin:box:x=0.9,y=0.9,z=0.9", "translation": [1.45, 0.45, -0.5],
     "rotation": {"axis": [0, 1, 0], "degrees": 30}, "colour": [0.85, 0.72, 0.35]},
    {"name": "ball on the box", "mesh": "builtin:sphere:subdivisions=3", "translation": [1.45, 1.2, -0.5], "scale": 0.3,
     "colour": [0.45, 0.7, 0.4]}
  ]
})json";

void runDemo(const std::string& outputDirectory, const std::string& device) {
  std::error_code error;
  std::filesystem::create_directories(outputDirectory, error);
  if (error) fail(ErrorKind::Output, outputDirectory, ": cannot create folder (", error.message(), ")");
  const Scene scene = parseScene(kDemoSceneJson, (std::filesystem::path(outputDirectory) / "demo.json").string());
  const PreparedScene prepared = prepareScene(scene, device);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string path = (std::filesystem::path(outputDirectory) / ("field" + std::to_string(i) + ".aof")).string();
    writeField(path, prepared.fields[i]->field(), PayloadFormat::Float16);
    if (prepared.selfOcclusion[i]) writeSelfOcclusion(selfOcclusionPathFor(path), *prepared.selfOcclusion[i]);
    logInfo("baked " + scene.objects[i].name + " (" + std::to_string(prepared.meshes[i].triangles.size()) +
            " triangles) -> " + path);
  }
  gl::SceneRenderer renderer(prepared);
  const gl::RenderOutput out = renderer.render({});
  const std::string image = (std::filesystem::path(outputDirectory) / "demo.png").string();
  gl::writePng(image, out.width, out.height, out.rgba);
  gl::writePfm((std::filesystem::path(outputDirectory) / "demo-ao.pfm").string(), out.width, out.height,
                 out.completeOcclusion());
  std::printf("rendered the demo scene (%zu occluders on a ground plane, %dx%d, %s) -> %s\n", scene.objects.size(),
              out.width, out.height, out.renderer.c_str(), image.c_str());
}

}  // namespace aof
