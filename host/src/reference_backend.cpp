// The plain C++ double-precision reference path: coverage by ray casting every depth-cube
// texel centre against a BVH (an independent algorithm computing the same quantity as the
// rasteriser), and the fit through aof_math.h in double precision.
#include "ray_coverage.h"
#include "triangle_bvh.h"

#include <aof/bake.h>
#include <aof/kernel_math.h>

#include <algorithm>
#include <memory>
#include <thread>

namespace aof {
namespace {

class ReferenceBackend final : public BakeBackend {
 public:
  std::string deviceName() const override { return "reference (C++ double precision)"; }

  // Ray casting needs no culling: closedSurface and outsideHull are ignored, which keeps this
  // path an independent check of the kernels' use of them.
  void setOccluder(const std::vector<double>& triangles, const CubeTexelTable& table, bool) override {
    bvh_ = std::make_unique<TriangleBvh>(triangles);
    table_ = table;
  }

  void computeCoverage(const std::vector<double>& points, std::vector<double>& coverage, bool,
                       const std::function<void(std::uint64_t)>& pointsDone) override {
    rayCastCoverage(
        points, table_,
        [&](const glm::dvec3& origin, const glm::dvec3& direction) { return bvh_->occluded(origin, direction); },
        coverage);
    const std::size_t count = points.size() / 4;
    if (pointsDone) pointsDone(count);
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override {
    fitTexelsReference(problem, models);
  }

 private:
  std::unique_ptr<TriangleBvh> bvh_;
  CubeTexelTable table_;
};

}  // namespace

void fitTexelsReference(const FitProblem& problem, std::vector<TexelModel>& models) {
  models.resize(problem.tasks.size());
  for (std::size_t i = 0; i < problem.tasks.size(); ++i) {
    const auto& task = problem.tasks[i];
    double model[6];
    TexelModel& out = models[i];
    out.flags =
        mathd::aofFitTexel(task.rMin, task.rMax, model, &out.omegaRms, problem.fineIndex.data() + task.neighbourBegin,
                           problem.fineWeight.data() + task.neighbourBegin, task.neighbourEnd - task.neighbourBegin,
                           problem.radialCount, problem.points->data(), problem.coverage->data());
    out.a = model[0];
    out.b = model[1];
    out.c = model[2];
    std::copy(model + 3, model + 6, out.C0);
  }
}

std::unique_ptr<BakeBackend> makeReferenceBackend() { return std::make_unique<ReferenceBackend>(); }

}  // namespace aof
