// A peer for the OpenCL depth cubes (issue 5): the same sample points and the same fit, with
// Omega and Upsilon from Embree rays through every depth-cube texel centre, what an engineer
// would write instead of rasterising.
#include <aof/bake.h>
#include <aof/ground_truth.h>
#include <aof/kernel_math.h>
#include <aof/parallel.h>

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
    for (std::size_t i = 0; i < triangles.size() / 3; ++i) soup.positions.push_back({triangles[3 * i], triangles[3 * i + 1], triangles[3 * i + 2]});
    for (std::uint32_t t = 0; t < triangles.size() / 9; ++t) soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    occluder_ = std::make_unique<RayTracedOccluder>(soup);
    table_ = table;
  }

  void computeCoverage(const std::vector<double>& points, std::vector<double>& coverage, bool,
                       const std::function<void(std::uint64_t)>& pointsDone) override {
    const std::size_t count = points.size() / 4;
    coverage.assign(4 * count, 0.0);
    parallelFor(count, [&](std::size_t i) {
      const glm::dvec3 origin(points[4 * i], points[4 * i + 1], points[4 * i + 2]);
      double sum[4] = {0, 0, 0, 0};
      for (std::size_t t = 0; t < table_.solidAngle.size(); ++t) {
        if (!occluder_->occluded(origin, table_.centreDirection[t])) continue;
        sum[0] += table_.solidAngle[t];
        for (int k = 0; k < 3; ++k) sum[1 + k] += table_.solidAngle[t] * table_.meanDirection[t][k];
      }
      std::copy(sum, sum + 4, coverage.begin() + 4 * i);
    });
    if (pointsDone) pointsDone(count);
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override { fitTexelsReference(problem, models); }

 private:
  std::unique_ptr<RayTracedOccluder> occluder_;
  CubeTexelTable table_;
};

}  // namespace

std::unique_ptr<BakeBackend> makeEmbreeBackend() { return std::make_unique<EmbreeBackend>(); }

}  // namespace aof
