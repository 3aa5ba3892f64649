// The plain C++ double-precision reference path: coverage by ray casting every depth-cube
// texel centre against a BVH (an independent algorithm computing the same quantity as the
// rasteriser), and the fit through aof_math.h in double precision.
#include "bake/cpu/ray_coverage.h"
#include "mesh/triangle_bvh.h"

#include <aof/bake.h>
#include "util/kernel_math.h"

#include <algorithm>
#include <memory>
#include <thread>

namespace aof {

void fitTexelsReference(const FitProblem& problem, std::vector<TexelModel>& models) {
  models.resize(problem.tasks.size());
  for (std::size_t i = 0; i < problem.tasks.size(); ++i) {
    const auto& task = problem.tasks[i];
    double model[14];
    TexelModel& out = models[i];
    out.flags =
        mathd::aofFitTexel(task.rMin, task.rMax, task.r0, problem.extendedModel ? (problem.secondDrift ? 2 : 1) : 0, model, &out.omegaRms, problem.fineIndex.data() + task.neighbourBegin,
                           problem.fineWeight.data() + task.neighbourBegin, task.neighbourEnd - task.neighbourBegin,
                           problem.radialCount, problem.points->data(), problem.coverage->data());
    out.a = model[0];
    out.b = model[1];
    out.c = model[2];
    std::copy(model + 3, model + 6, out.C0);
    std::copy(model + 6, model + 9, out.C1);
    out.d = model[9];
    out.e = model[10];
    std::copy(model + 11, model + 14, out.C2);
  }
}

std::unique_ptr<BakeBackend> makeReferenceBackend() {
  return std::make_unique<RayCastBackend>("reference (C++ double precision)", [](const std::vector<double>& triangles) {
    std::shared_ptr<const TriangleBvh> bvh = std::make_shared<TriangleBvh>(triangles);
    return RayCastBackend::Occluded(
        [bvh](const glm::dvec3& origin, const glm::dvec3& direction) { return bvh->occluded(origin, direction); });
  });
}

}  // namespace aof
