#include <aof/cube_map.h>
#include <aof/kernel_math.h>
#include <aof/error.h>
#include <aof/self_occlusion.h>
#include <aof/shading_vertices.h>
#include <aof/parallel.h>
#include <aof/simplify.h>

#include "occluder_clusters.h"

#include <array>
#include <cmath>
#include <map>

#include <algorithm>
#include <chrono>

#include <glm/geometric.hpp>

namespace aof {

void SelfOcclusionSettings::validate() const {
  if (!(coverageFaceSize >= 4 && coverageFaceSize <= AOF_MAX_COVERAGE_FACE))
    fail(ErrorKind::Usage, "self-occlusion depth cube = ", coverageFaceSize, " is outside [4, ", AOF_MAX_COVERAGE_FACE,
         "]");
  if (!(offset > 0.0 && offset <= 0.1))
    fail(ErrorKind::Usage, "self-occlusion offset = ", offset, " bounding radii is outside (0, 0.1]");
}

double selfOcclusionFromCoverage(const double* coverage, const glm::dvec3& normal) {
  const double A = glm::dot(normal, glm::dvec3(coverage[1], coverage[2], coverage[3])) / 3.141592653589793;
  return std::clamp(A, 0.0, 1.0);
}

namespace {

// A level of detail and the distances from a vertex it serves, in bounding radii.
struct RingLevel {
  OccluderGeometry geometry;
  double ringStart = 0.0, deviation = 0.0;
  double longestEdge = 0.0;
};

double longestEdge(const OccluderGeometry& geometry) {
  double longest = 0.0;
  for (const auto& t : geometry.triangles)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, glm::length(geometry.positions[t[k]] - geometry.positions[t[(k + 1) % 3]]));
  return longest;
}

// Level 0 the mesh; level k serves distances from kRingFirstStart * kRingRatio^(k-1) bounding
// radii on, and is simplified as far as it deviates at most kLevelTexelFraction / coverageFaceSize
// of that distance: a quarter of a depth-cube texel at a face centre, as the field's levels
// (simplify.h). A level that saves under a quarter of the triangles is not made.
constexpr double kRingFirstStart = 0.1;  // bounding radii: where level 1 starts, before measuring
constexpr double kRingRatio = 4.0;       // each ring starts this many times farther out
std::vector<RingLevel> ringLevels(const Mesh& mesh, const FieldFrame& frame, std::uint32_t coverageFaceSize) {
  std::vector<RingLevel> levels(1);
  levels[0].geometry = fieldOccluder(mesh, frame);
  const double startPerDeviation = coverageFaceSize / kLevelTexelFraction;
  // Each level from the one before (cheaper than from the mesh): deviations add up.
  Mesh coarser = mesh;
  double deviation = 0.0;
  for (double start = kRingFirstStart; start < 4.0; start *= kRingRatio) {
    const std::size_t previous = levels.back().geometry.triangles.size();
    if (previous <= kMinLevelTriangles) break;
    const double allowed = start / startPerDeviation - deviation;
    if (allowed <= 0.0) continue;
    Simplification simplified = simplifyMesh(coarser, 0, allowed * frame.boundingRadius, Simplifier::MeshOptimizer);
    if (simplified.mesh.triangles.size() * 4 > previous * 3) continue;  // saves under a quarter: try coarser
    deviation += simplified.deviation / frame.boundingRadius;
    RingLevel level;
    level.geometry = fieldOccluder(simplified.mesh, frame);
    level.deviation = deviation;
    level.ringStart = std::max(start, deviation * startPerDeviation);
    level.longestEdge = longestEdge(level.geometry);
    coarser = std::move(simplified.mesh);
    levels.push_back(std::move(level));
  }
  return levels;
}

// Vertices in cubic cells kRingCellFraction of level 1's ring start wide; each cell's view is
// every cluster of level k that may hold geometry between ring k's start and the next one's
// (widened by level k's deviation and the next level's longest edge, so that no surface
// falls between two levels), for any point of the cell. False: no level but the mesh itself (too small to simplify).
constexpr double kRingCellFraction = 0.5;
bool setRingViews(const Mesh& mesh, const FieldFrame& frame, const SelfOcclusionSettings& settings,
                  const std::vector<double>& points, BakeBackend& backend, const CubeTexelTable& table,
                  std::vector<std::uint32_t>& pointViews) {
  const std::vector<RingLevel> levels = ringLevels(mesh, frame, settings.coverageFaceSize);
  if (levels.size() == 1) return false;
  std::vector<OccluderClusters> clusters;
  for (const RingLevel& level : levels) clusters.push_back(buildOccluderClusters(level.geometry));
  const std::size_t count = points.size() / 4;
  const double cellSize = kRingCellFraction * levels[1].ringStart;
  std::map<std::array<std::int64_t, 3>, std::uint32_t> cellOf;
  std::vector<glm::dvec3> cellSum;
  std::vector<std::uint32_t> cellPoints;
  pointViews.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 p(points[4 * i], points[4 * i + 1], points[4 * i + 2]);
    const std::array<std::int64_t, 3> key = {static_cast<std::int64_t>(std::floor(p.x / cellSize)),
                                             static_cast<std::int64_t>(std::floor(p.y / cellSize)),
                                             static_cast<std::int64_t>(std::floor(p.z / cellSize))};
    const auto [at, fresh] = cellOf.emplace(key, static_cast<std::uint32_t>(cellSum.size()));
    if (fresh) {
      cellSum.emplace_back(0.0);
      cellPoints.push_back(0);
    }
    cellSum[at->second] += p;
    ++cellPoints[at->second];
    pointViews[i] = at->second;
  }
  const std::size_t cells = cellSum.size();
  std::vector<glm::dvec3> cellCentre(cells);
  std::vector<double> cellRadius(cells, 0.0);
  for (std::size_t c = 0; c < cells; ++c) cellCentre[c] = cellSum[c] / double(cellPoints[c]);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 p(points[4 * i], points[4 * i + 1], points[4 * i + 2]);
    cellRadius[pointViews[i]] = std::max(cellRadius[pointViews[i]], glm::length(p - cellCentre[pointViews[i]]));
  }
  std::vector<std::vector<std::uint32_t>> views(cells);
  parallelFor(cells, [&](std::size_t c) {
    std::vector<std::pair<double, std::uint32_t>> seen;  // nearest first
    std::uint32_t numbered = 0;
    for (std::size_t k = 0; k < levels.size(); ++k) {
      const double from = levels[k].ringStart - levels[k].deviation;
      // The next level skips its triangles with a corner inside its ring start: they reach
      // its longest edge beyond it, where this level covers.
      const double to = k + 1 < levels.size()
                            ? levels[k + 1].ringStart + levels[k].deviation + levels[k + 1].longestEdge
                            : INFINITY;
      for (const AofCluster& cluster : clusters[k].clusters) {
        const double centre = glm::length(glm::dvec3(cluster.centreX, cluster.centreY, cluster.centreZ) - cellCentre[c]);
        const double nearest = std::max(0.0, centre - cluster.radius - cellRadius[c]);
        const double farthest = centre + cluster.radius + cellRadius[c];
        if (farthest >= from && nearest <= to) seen.emplace_back(nearest, numbered);
        ++numbered;
      }
    }
    std::sort(seen.begin(), seen.end());
    for (const auto& entry : seen) views[c].push_back(entry.second);
  });
  // A coarse level's triangles wholly inside its ring start (less its deviation) are the finer
  // levels' to cover: near a vertex a coarse surface may pass above it.
  for (std::size_t k = 1; k < levels.size(); ++k)
    for (AofCluster& cluster : clusters[k].clusters)
      cluster.nearLimit = static_cast<float>(levels[k].ringStart - levels[k].deviation);
  backend.setOccluderViews(clusters, views, table);
  return true;
}

}  // namespace

SelfOcclusion bakeSelfOcclusion(const Mesh& mesh, const FieldFrame& frame, const SelfOcclusionSettings& settings,
                                BakeBackend& backend, const PointsDone& pointsDone) {
  settings.validate();
  const auto start = std::chrono::steady_clock::now();
  const ShadingVertices vertices = shadingVertices(mesh);
  const std::size_t count = vertices.positions.size();
  std::vector<double> points(4 * count), normals(3 * count);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 normal = vertices.normals[i];
    const glm::dvec3 point = frame.toField(vertices.positions[i]) + settings.offset * normal;
    for (int k = 0; k < 3; ++k) {
      points[4 * i + k] = point[k];
      normals[3 * i + k] = normal[k];
    }
  }
  const CubeTexelTable table = makeCubeTexelTable(settings.coverageFaceSize);
  std::vector<std::uint32_t> pointViews;
  if (!settings.distanceLevels || !backend.takesOccluderViews() ||
      !setRingViews(mesh, frame, settings, points, backend, table, pointViews))
    backend.setOccluder(fieldOccluder(mesh, frame), table);
  std::vector<double> coverage;
  backend.computeHemisphereCoverage(points, normals, pointViews, coverage, pointsDone);
  SelfOcclusion out;
  out.meshHash = meshHash(mesh);
  out.meshTriangles = static_cast<std::uint32_t>(mesh.triangles.size());
  out.coverageFaceSize = settings.coverageFaceSize;
  out.offset = static_cast<float>(settings.offset);
  out.occlusion.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    out.occlusion[i] = static_cast<float>(selfOcclusionFromCoverage(&coverage[4 * i], vertices.normals[i]));
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

SelfOcclusion bakeSelfOcclusion(const Mesh& mesh, const SelfOcclusionSettings& settings, BakeBackend& backend,
                                const PointsDone& pointsDone) {
  return bakeSelfOcclusion(mesh, computeFieldFrame(mesh), settings, backend, pointsDone);
}

}  // namespace aof
