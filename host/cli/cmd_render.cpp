#include <aof/field_io.h>
#include <aof/error.h>
#include <aof/field_cache.h>
#include "util/log.h"
#include "util/parallel.h"
#include <aof/scene.h>
#include <aof/prepared_scene.h>
#include <aof_gl/render_truth.h>
#include <aof_gl/renderer.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <cstdio>
#include <functional>
#include <thread>

#include "commands.h"
#include "progress_display.h"
#include "util/atomic_file.h"

namespace aof {
namespace {

// out.png + "-error" -> out-error.png
std::string withSuffix(const std::string& path, const std::string& suffix) {
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix;
  return path.substr(0, dot) + suffix + path.substr(dot);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}
}  // namespace

void applyGroundOption(Scene& scene, bool noGround) {
  if (noGround) {
    scene.hasGround = false;
    scene.groundAdded = false;
  } else if (scene.groundAdded) {
    std::ostringstream line;
    line << scene.path << ": no object receives another's occlusion: added a ground under it (height "
         << scene.groundHeight << ", size " << scene.groundSize << "; --no-ground: none)";
    logInfo(line.str());
  }
}

void applyImageSize(Scene& scene, const std::string& size) {
  int width = 0, height = 0;
  char extra = 0;
  if (std::sscanf(size.c_str(), "%dx%d%c", &width, &height, &extra) != 2 || width < 1 || height < 1 ||
      width > kMaxImageSide || height > kMaxImageSide)
    fail(ErrorKind::Usage, "--size '", size, "': expected WxH, each 1..", kMaxImageSide);
  if (static_cast<long long>(width) * height > kMaxImagePixels)
    fail(ErrorKind::Usage, "--size '", size, "': more pixels than a render holds (4096 x 4096 in all)");
  scene.width = width;
  scene.height = height;
}

void runRender(const RenderCommand& command) {
  checkOutputPaths({command.output, command.aoOutput}, {command.scene});
  std::vector<std::string> modes;
  for (std::size_t at = 0; at <= command.mode.size();) {
    const std::size_t comma = std::min(command.mode.find(',', at), command.mode.size());
    modes.push_back(command.mode.substr(at, comma - at));
    const std::string& mode = modes.back();
    if (mode != "shaded" && mode != "reference" && mode != "error" && mode != "ao" && mode != "ao-fields" &&
        mode != "ao-self")
      fail(ErrorKind::Usage, "--mode: unknown mode '", mode, "' (shaded, ao, ao-fields, ao-self, reference, error)");
    at = comma + 1;
  }
  Scene scene = loadScene(command.scene);
  applyGroundOption(scene, command.noGround);
  if (command.noSelf) scene.selfOcclusion = false;
  if (!command.size.empty()) applyImageSize(scene, command.size);
  std::optional<FieldCache> cache;
  if (!command.cache.empty()) cache.emplace(command.cache);
  if (command.maxError > 0 && !cache) fail(ErrorKind::Usage, "--max-error needs --cache (the fields aof bake chose)");
  const PreparedScene prepared = prepareScene(scene, command.device, {}, cache ? &*cache : nullptr, command.maxError);
  gl::SceneRenderer renderer(prepared);
  gl::RenderOptions options;
  options.capIntegral = command.lookupTable ? gl::CapIntegral::LookupTable : gl::CapIntegral::ClosedForm;
  options.halfFloatFields = command.halfFloatTextures;
  options.frames = command.frames;
  const gl::RenderOutput out = renderer.render(options);
  const std::vector<float> complete = out.completeOcclusion();
  std::vector<float> reference, occlusion = complete;
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const std::string& mode = modes[m];
    const std::string path = m == 0 ? command.output : withSuffix(command.output, "-" + mode);
    if ((mode == "reference" || mode == "error") && reference.empty())
      reference = [&] {
        ProgressDisplay progress("ray tracing the reference", "pixels");
        return gl::referenceOcclusion(prepared, out, command.rays, command.seed, std::ref(progress));
      }();
    if (mode == "shaded") {
      gl::writePng(path, out.width, out.height, out.rgba);
    } else if (mode == "ao" || mode == "ao-fields" || mode == "ao-self") {
      const std::vector<float>& shown = mode == "ao" ? complete : mode == "ao-fields" ? out.occlusion : out.selfOcclusion;
      gl::writePng(path, out.width, out.height, gl::occlusionImage(out.width, out.height, shown, out.position));
      if (m == 0) occlusion = shown;
    } else if (mode == "reference") {
      gl::writePng(path, out.width, out.height, renderer.shadeWithOcclusion(reference));
      if (m == 0) occlusion = reference;
    } else {
      const gl::RenderError error = gl::renderError(out, complete, reference);
      gl::writePng(path, out.width, out.height,
                   gl::errorHeatMap(out.width, out.height, error.error, error.mask, command.errorScale));
      std::printf(
          "|%s - reference| over %zu receiver pixels (%d rays each, mean reference AO %.4f): mean %.4f, max %.4f; "
          "colour bar 0 .. %.3g -> %s\n",
          prepared.scene.selfOcclusion ? "fields and self" : "field", error.pixels, command.rays, error.meanReference,
          error.meanAbs, error.maxAbs, command.errorScale, path.c_str());
      if (m == 0) occlusion = error.error;
    }
  }
  if (!command.aoOutput.empty()) gl::writePfm(command.aoOutput, out.width, out.height, occlusion);
  std::size_t casters = 0;
  for (const auto& field : prepared.fields) casters += field != nullptr;
  logInfo("rendered " + command.scene + ": " + std::to_string(out.width) + "x" + std::to_string(out.height) + ", " +
          std::to_string(casters) + " occluders -> " + command.output + " (" + out.renderer + ")");
  if (command.stats) {
    std::printf(
        "%d frames at %dx%d on %s (%s, EGL %s): G-buffer %.3f ms, fields %.3f ms (median per frame, GPU timer "
        "queries)\n",
        static_cast<int>(out.fieldMs.size()), out.width, out.height, out.renderer.c_str(), out.version.c_str(),
        out.platform.c_str(), median(out.gbufferMs), median(out.fieldMs));
  }
}

}  // namespace aof
