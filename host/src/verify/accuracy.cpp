#include <aof/accuracy.h>
#include <aof/error.h>
#include "util/kernel_math.h"

#include "util/parallel.h"
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace aof {

ErrorStats errorStats(const std::vector<double>& differences, const std::vector<double>& references) {
  ErrorStats s;
  s.count = differences.size();
  if (differences.empty()) return s;
  std::vector<double> sorted(differences.size());
  for (std::size_t i = 0; i < differences.size(); ++i) {
    sorted[i] = std::fabs(differences[i]);
    s.mae += sorted[i];
    s.bias += differences[i];
    s.rmse += differences[i] * differences[i];
    s.meanReference += references[i];
  }
  std::sort(sorted.begin(), sorted.end());
  s.mae /= s.count;
  s.bias /= s.count;
  s.rmse = std::sqrt(s.rmse / s.count);
  s.meanReference /= s.count;
  s.p95 = sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * sorted.size())) - 1)];
  s.max = sorted.back();
  return s;
}

std::vector<double> groundTruthAt(const RayTracedOccluder& occluder, const std::vector<ReceiverPoint>& receivers,
                                  int rays, std::uint64_t seed) {
  std::vector<double> ao(receivers.size());
  parallelFor(receivers.size(), [&](std::size_t i) {
    ao[i] = occluder.ambientOcclusion(receivers[i].position, receivers[i].normal, rays, receiverSeed(seed, i));
  });
  return ao;
}

EvalReport traceGroundTruth(const RayTracedOccluder& occluder, const std::vector<ReceiverPoint>& receivers, int rays,
                            std::uint64_t seed) {
  EvalReport report;
  report.rays = rays;
  report.points.resize(receivers.size());
  parallelFor(receivers.size(), [&](std::size_t i) {
    const ReceiverPoint& r = receivers[i];
    const std::uint64_t pointSeed = receiverSeed(seed, i);
    PointEvaluation& e = report.points[i];
    e.reference = occluder.ambientOcclusion(r.position, r.normal, rays, pointSeed);
    e.referenceCheck = occluder.ambientOcclusion(r.position, r.normal, rays, checkSeed(pointSeed));
    const SolidAngle exact = occluder.solidAngle(r.position, 4 * rays, pointSeed ^ 0x5851F42D4C957F2Dull);
    e.capModel = exact.Omega > 0 ? mathd::aofAcap(exact.Omega, glm::dot(r.normal, exact.Upsilon)) : 0.0;
  });
  summarise(report);
  return report;
}

void evaluateField(EvalReport& report, const FieldEvaluator& field, const std::vector<ReceiverPoint>& receivers) {
  AOF_CHECK(report.points.size() == receivers.size());
  parallelFor(receivers.size(), [&](std::size_t i) {
    report.points[i].field = field.occlusion(receivers[i].position, receivers[i].normal);
  });
  summarise(report);
}

EvalReport evaluateAgainstGroundTruth(const RayTracedOccluder& occluder, const FieldEvaluator& field,
                                      const std::vector<ReceiverPoint>& receivers, int rays, std::uint64_t seed) {
  EvalReport report = traceGroundTruth(occluder, receivers, rays, seed);
  evaluateField(report, field, receivers);
  return report;
}

void summarise(EvalReport& report) {
  std::vector<double> model, baked, reference, modelNear, bakedNear, referenceNear;
  double noise = 0.0;
  std::size_t checked = 0;
  for (const auto& e : report.points) {
    model.push_back(e.capModel - e.reference);
    baked.push_back(e.field - e.reference);
    reference.push_back(e.reference);
    if (e.reference >= report.nearThreshold) {
      modelNear.push_back(model.back());
      bakedNear.push_back(baked.back());
      referenceNear.push_back(e.reference);
      if (e.referenceCheck >= 0.0) {
        noise += std::fabs(e.reference - e.referenceCheck);
        ++checked;
      }
    }
  }
  report.groundTruthNoiseNear = checked > 0 ? noise / checked / std::sqrt(2.0) : -1.0;
  report.capModel = errorStats(model, reference);
  report.field = errorStats(baked, reference);
  report.capModelNear = errorStats(modelNear, referenceNear);
  report.fieldNear = errorStats(bakedNear, referenceNear);
}

SimplificationEffect measureSimplificationEffect(const Mesh& full, const Mesh& simplified,
                                                 const std::vector<ReceiverPoint>& receivers, int rays,
                                                 std::uint64_t seed, double nearThreshold) {
  const RayTracedOccluder fullOccluder(full), simplifiedOccluder(simplified);
  std::vector<double> reference(receivers.size()), approximation(receivers.size());
  parallelFor(receivers.size(), [&](std::size_t i) {
    const std::uint64_t pointSeed = receiverSeed(seed, i);
    const glm::dvec3 position(receivers[i].position), normal(receivers[i].normal);
    reference[i] = fullOccluder.ambientOcclusion(position, normal, rays, pointSeed);
    approximation[i] = simplifiedOccluder.ambientOcclusion(position, normal, rays, pointSeed);
  });
  std::vector<double> errors, references;
  for (std::size_t i = 0; i < receivers.size(); ++i) {
    if (reference[i] < nearThreshold) continue;
    errors.push_back(approximation[i] - reference[i]);
    references.push_back(reference[i]);
  }
  SimplificationEffect effect;
  effect.near = errorStats(errors, references);
  return effect;
}

}  // namespace aof
