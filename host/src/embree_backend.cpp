// A peer for the OpenCL depth cubes (issue 5): the same sample points and the same fit, with
// Omega and Upsilon from Embree rays through every depth-cube texel centre, what an engineer
// would write instead of rasterising.
#include <aof/bake.h>
#include <aof/ground_truth.h>
#include <aof/kernel_math.h>

#include "ray_coverage.h"

#include <algorithm>
#include <memory>

namespace aof {
namespace {

class EmbreeBackend final : public BakeBackend {
 public:
  std::string deviceName() const override { return "Embree 3 ray casting (CPU)"; }

  void setOccluder(const std::vector<double>& triangles, const CubeTexelTable& table, bool) override {
    Mesh soup;
    soup.source = "occluder";
    for (std::size_t i = 0; i < triangles.size() / 3; ++i)
      soup.positions.push_back({triangles[3 * i], triangles[3 * i + 1], triangles[3 * i + 2]});
    for (std::uint32_t t = 0; t < triangles.size() / 9; ++t) soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    occluder_ = std::make_unique<RayTracedOccluder>(soup);
    table_ = table;
  }

  void computeCoverage(const std::vector<double>& points, std::vector<double>& coverage, bool,
                       const std::function<void(std::uint64_t)>& pointsDone) override {
    rayCastCoverage(
        points, table_,
        [&](const glm::dvec3& origin, const glm::dvec3& direction) { return occluder_->occluded(origin, direction); },
        coverage);
    const std::size_t count = points.size() / 4;
    if (pointsDone) pointsDone(count);
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override {
    fitTexelsReference(problem, models);
  }

 private:
  std::unique_ptr<RayTracedOccluder> occluder_;
  CubeTexelTable table_;
};

}  // namespace

std::unique_ptr<BakeBackend> makeEmbreeBackend() { return std::make_unique<EmbreeBackend>(); }

}  // namespace aof
