// The field pass's cost must not depend on the occluder's triangle count: the same torus at
// ~1k and ~70k triangles, rendered over a ground plane; median GPU times of the G-buffer
// pass (which does depend on triangles) and of the field pass (which should not).
//   field_pass_bench [frames]
#include <aof/scene.h>
#include <aof/prepared_scene.h>
#include <aof_gl/renderer.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

std::string scene(int segments) {
  // segments^2 triangles: 32 -> 1024, 264 -> 69696.
  return R"({"image": {"width": 1024, "height": 768},
    "camera": {"eye": [0.0, 2.2, 3.2], "target": [0.0, 0.3, 0.0], "fovY": 45},
    "objects": [{"mesh": "builtin:torus:major=0.6,minor=0.25,segments=)" +
         std::to_string(segments) + R"(", "restOn": "ground",
      "bake": {"faceSize": 16, "radialSamples": 3, "depthCube": 8}}]})";
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::max(5, std::atoi(argv[1])) : 40;
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  std::printf("%-10s %10s %14s %14s\n", "triangles", "frames", "G-buffer ms", "field pass ms");
  double fieldMs[2] = {0, 0};
  int row = 0;
  for (int segments : {32, 264}) {
    const aof::PreparedScene prepared = aof::prepareScene(aof::parseScene(scene(segments), "bench.json"), "");
    aof::gl::SceneRenderer renderer(prepared);
    aof::gl::RenderOptions options;
    options.frames = 5;
    renderer.render(options);  // warm-up: shader compilation, texture upload, caches
    options.frames = frames;
    const aof::gl::RenderOutput out = renderer.render(options);
    fieldMs[row++] = median(out.fieldMs);
    std::printf("%-10zu %10d %14.3f %14.3f   (%s)\n", prepared.meshes[0].triangles.size(), frames,
                median(out.gbufferMs), median(out.fieldMs), out.renderer.c_str());
  }
  std::printf("field pass, 70k / 1k triangles: %.3f\n", fieldMs[1] / fieldMs[0]);
  return 0;
}
