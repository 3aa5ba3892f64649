// A peer for the OpenCL depth cubes (issue 5): the same sample points and the same fit, with
// Omega and Upsilon from Embree rays through every depth-cube texel centre, what an engineer
// would write instead of rasterising.
#include <aof/bake.h>
#include <aof/ground_truth.h>

#include <memory>

#include "ray_coverage.h"

namespace aof {

std::unique_ptr<BakeBackend> makeEmbreeBackend() {
  return std::make_unique<RayCastBackend>("Embree 3 ray casting (CPU)", [](const std::vector<double>& triangles) {
    Mesh soup;
    soup.source = "occluder";
    for (std::size_t i = 0; i < triangles.size() / 3; ++i)
      soup.positions.push_back({triangles[3 * i], triangles[3 * i + 1], triangles[3 * i + 2]});
    for (std::uint32_t t = 0; t < triangles.size() / 9; ++t) soup.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    std::shared_ptr<const RayTracedOccluder> occluder = std::make_shared<RayTracedOccluder>(soup);
    return RayCastBackend::Occluded([occluder](const glm::dvec3& origin, const glm::dvec3& direction) {
      return occluder->occluded(origin, direction);
    });
  });
}

}  // namespace aof
