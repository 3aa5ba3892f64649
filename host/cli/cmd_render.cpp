#include <aof/log.h>
#include <aof/scene.h>
#include <aof_gl/renderer.h>

#include <algorithm>
#include <cstdio>

#include "commands.h"

namespace aof {
namespace {
double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}
}  // namespace

void runRender(const RenderCommand& command) {
  const Scene scene = loadScene(command.scene);
  const PreparedScene prepared = prepareScene(scene, command.device);
  gl::SceneRenderer renderer(prepared);
  gl::RenderOptions options;
  options.capIntegral = command.lookupTable ? gl::CapIntegral::LookupTable : gl::CapIntegral::ClosedForm;
  options.halfFloatFields = command.halfFloatTextures;
  options.frames = command.frames;
  const gl::RenderOutput out = renderer.render(options);
  gl::writePng(command.output, out.width, out.height, out.rgba);
  if (!command.aoOutput.empty()) gl::writePfm(command.aoOutput, out.width, out.height, out.occlusion);
  std::size_t casters = 0;
  for (const auto& field : prepared.fields) casters += field.has_value();
  logInfo("rendered " + command.scene + ": " + std::to_string(out.width) + "x" + std::to_string(out.height) + ", " +
          std::to_string(casters) + " occluders -> " + command.output + " (" + out.renderer + ")");
  if (command.stats) {
    std::printf("%d frames at %dx%d on %s (%s, EGL %s): G-buffer %.3f ms, fields %.3f ms (median per frame, GPU timer queries)\n",
                static_cast<int>(out.fieldMs.size()), out.width, out.height, out.renderer.c_str(), out.version.c_str(),
                out.platform.c_str(), median(out.gbufferMs), median(out.fieldMs));
  }
}

}  // namespace aof
