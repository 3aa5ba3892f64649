#include "util/parallel.h"
#include <aof/scene_ground_truth.h>
#include <aof/prepared_scene.h>
#include <aof_gl/render_truth.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace aof::gl {

std::vector<std::size_t> receiverPixels(const RenderOutput& out) {
  std::vector<std::size_t> pixels;
  const std::size_t count = out.position.size() / 4;
  for (std::size_t i = 0; i < count; ++i)
    if (out.receives(i)) pixels.push_back(i);
  return pixels;
}

std::vector<float> referenceOcclusion(const PreparedScene& prepared, const RenderOutput& out, int rays,
                                      std::uint64_t seed, const BakeProgress& progress) {
  const bool complete = prepared.scene.selfOcclusion;
  const SceneGroundTruth truth(prepared);
  std::vector<float> occlusion(out.position.size() / 4, 0.0f);
  parallelForInChunks(occlusion.size(), 8192, progress, [&](std::size_t i) {
    if (!out.receives(i)) return;
    const glm::dvec3 p = out.worldPosition(i), n = out.worldNormal(i);
    const int receiver = out.receiverObject(i);
    const std::uint64_t pixelSeed = receiverSeed(seed, i);
    occlusion[i] = static_cast<float>(complete ? truth.completeOcclusion(p, n, receiver, rays, pixelSeed)
                                               : truth.occlusion(p, n, receiver, rays, pixelSeed));
  });
  return occlusion;
}

EvalReport evaluateRender(const PreparedScene& prepared, const RenderOutput& out, int rays, std::uint64_t seed,
                          const BakeProgress& progress) {
  const SceneGroundTruth truth(prepared);
  const std::vector<std::size_t> pixels = receiverPixels(out);
  EvalReport report;
  report.rays = rays;
  report.points.resize(pixels.size());
  parallelForInChunks(pixels.size(), 4096, progress, [&](std::size_t k) {
    const std::size_t i = pixels[k];
    const glm::dvec3 p = out.worldPosition(i), n = glm::normalize(out.worldNormal(i));
    const int receiver = out.receiverObject(i);
    const std::uint64_t pixelSeed = receiverSeed(seed, i);
    PointEvaluation& e = report.points[k];
    e.reference = truth.occlusion(p, n, receiver, rays, pixelSeed);
    e.referenceCheck = truth.occlusion(p, n, receiver, rays, checkSeed(pixelSeed));
    e.capModel = truth.exactCapModel(p, n, receiver, 4 * rays, pixelSeed ^ 0x5851F42D4C957F2Dull);
    e.field = out.occlusion[i];
  });
  summarise(report);
  return report;
}

RenderError renderError(const RenderOutput& out, const std::vector<float>& shown, const std::vector<float>& reference) {
  RenderError result;
  result.error.resize(reference.size());
  result.mask.resize(reference.size());
  double sum = 0, referenceSum = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    result.mask[i] = out.receives(i);
    result.error[i] = shown[i] - reference[i];
    if (!result.mask[i]) continue;
    sum += std::fabs(result.error[i]);
    result.maxAbs = std::max(result.maxAbs, double(std::fabs(result.error[i])));
    referenceSum += reference[i];
    ++result.pixels;
  }
  if (result.pixels) {
    result.meanAbs = sum / result.pixels;
    result.meanReference = referenceSum / result.pixels;
  }
  return result;
}

}  // namespace aof::gl
