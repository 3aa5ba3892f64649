// Internal: coverage by casting a ray through every depth-cube texel centre, the way the
// reference path and the Embree peer compute what the rasteriser computes.
#pragma once

#include <algorithm>
#include <vector>

#include <aof/cube_map.h>
#include <aof/parallel.h>

namespace aof {

// points: 4 per sample (x, y, z, r); coverage: 4 per sample (Omega, integral of w dw).
// occluded(origin, direction) says whether the ray hits the occluder.
template <typename Occluded>
void rayCastCoverage(const std::vector<double>& points, const CubeTexelTable& table, Occluded occluded,
                     std::vector<double>& coverage) {
  const std::size_t count = points.size() / 4;
  coverage.assign(4 * count, 0.0);
  parallelFor(count, [&](std::size_t i) {
    const glm::dvec3 origin(points[4 * i], points[4 * i + 1], points[4 * i + 2]);
    double sum[4] = {0, 0, 0, 0};
    for (std::size_t t = 0; t < table.solidAngle.size(); ++t) {
      if (!occluded(origin, table.centreDirection[t])) continue;
      sum[0] += table.solidAngle[t];
      for (int k = 0; k < 3; ++k) sum[1 + k] += table.solidAngle[t] * table.meanDirection[t][k];
    }
    std::copy(sum, sum + 4, coverage.begin() + 4 * i);
  });
}

}  // namespace aof
