// Internal: coverage by casting a ray through every depth-cube texel centre, the way the
// reference path and the Embree peer compute what the rasteriser computes.
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <aof/bake.h>
#include <aof/cube_map.h>
#include "util/parallel.h"

#include <glm/geometric.hpp>

namespace aof {

// points: 4 per sample (x, y, z, r); coverage: 4 per sample (Omega, integral of w dw).
// occluded(point index, origin, direction) says whether the ray hits the occluder.
// normals: empty, or 3 per sample: only the hemisphere n . w > 0 of the texel centres counts.
template <typename Occluded>
void rayCastCoverage(const std::vector<double>& points, const CubeTexelTable& table, Occluded occluded,
                     std::vector<double>& coverage, const std::vector<double>& normals = {}) {
  const std::size_t count = points.size() / 4;
  coverage.assign(4 * count, 0.0);
  parallelFor(count, [&](std::size_t i) {
    const glm::dvec3 origin(points[4 * i], points[4 * i + 1], points[4 * i + 2]);
    const glm::dvec3 normal = normals.empty() ? glm::dvec3(0.0)
                                              : glm::dvec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    double sum[4] = {0, 0, 0, 0};
    for (std::size_t t = 0; t < table.solidAngle.size(); ++t) {
      if (!normals.empty() && !(glm::dot(normal, table.centreDirection[t]) > 0.0)) continue;
      if (!occluded(i, origin, table.centreDirection[t])) continue;
      sum[0] += table.solidAngle[t];
      for (int k = 0; k < 3; ++k) sum[1 + k] += table.solidAngle[t] * table.meanDirection[t][k];
    }
    std::copy(sum, sum + 4, coverage.begin() + 4 * i);
  });
}

// A bake backend whose coverage comes from rayCastCoverage over some ray caster and whose
// fit is the double-precision reference fit. Culling hints are ignored: ray casting needs
// none, which keeps such backends independent checks of the kernels' use of them.
class RayCastBackend final : public BakeBackend {
 public:
  using Occluded = std::function<bool(const glm::dvec3& origin, const glm::dvec3& direction)>;
  // Builds the caster for a triangle soup (9 doubles per triangle, field frame).
  using CasterFactory = std::function<Occluded(const std::vector<double>& triangles)>;

  RayCastBackend(std::string name, CasterFactory factory) : name_(std::move(name)), factory_(std::move(factory)) {}

  std::string deviceName() const override { return name_; }

  void setOccluderLevels(const std::vector<OccluderGeometry>& levels, const CubeTexelTable& table) override {
    casters_.clear();
    for (const OccluderGeometry& level : levels) casters_.push_back(factory_(level.soup()));
    table_ = table;
  }

  void computeCoverage(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                       std::vector<double>& coverage, bool, const PointsDone& pointsDone) override {
    rayCastCoverage(points, table_, [&](std::size_t point, const glm::dvec3& origin, const glm::dvec3& direction) {
      return casters_[levels.empty() ? 0 : levels[point]](origin, direction);
    }, coverage);
    if (pointsDone) pointsDone(points.size() / 4);
  }

  void computeHemisphereCoverage(const std::vector<double>& points, const std::vector<double>& normals,
                                 std::vector<double>& coverage, const PointsDone& pointsDone) override {
    rayCastCoverage(points, table_, [&](std::size_t, const glm::dvec3& origin, const glm::dvec3& direction) {
      return casters_[0](origin, direction);
    }, coverage, normals);
    if (pointsDone) pointsDone(points.size() / 4);
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override {
    fitTexelsReference(problem, models);
  }

 private:
  std::string name_;
  CasterFactory factory_;
  std::vector<Occluded> casters_;  // per level
  CubeTexelTable table_;
};

}  // namespace aof
