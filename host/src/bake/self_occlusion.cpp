#include <aof/cube_map.h>
#include <aof/error.h>
#include "util/kernel_math.h"
#include <aof/self_occlusion.h>
#include "mesh/shading_vertices.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include <glm/geometric.hpp>

namespace aof {

void SelfOcclusionSettings::validate() const {
  if (!(coverageFaceSize >= 4 && coverageFaceSize <= AOF_MAX_COVERAGE_FACE))
    fail(ErrorKind::Usage, "self-occlusion depth cube = ", coverageFaceSize, " is outside [4, ", AOF_MAX_COVERAGE_FACE,
         "]");
  if (!(offset > 0.0 && offset <= 0.1))
    fail(ErrorKind::Usage, "self-occlusion offset = ", offset, " bounding radii is outside (0, 0.1]");
  if (!(nearRadius == 0.0 || (nearRadius >= 0.01 && nearRadius <= 4.0)))
    fail(ErrorKind::Usage, "self-occlusion near radius = ", nearRadius, " bounding radii is neither 0 nor in [0.01, 4]");
  // A cell's parallax, reach / nearRadius, at most about 0.35 rad (0.87 cellSize / nearRadius).
  if (nearRadius > 0.0 && !(cellSize >= 1e-4 && cellSize <= 0.4 * nearRadius))
    fail(ErrorKind::Usage, "self-occlusion cell size = ", cellSize, " bounding radii is outside [1e-4, 0.4 x the near radius ",
         nearRadius, "]");
}

namespace {

// Normals per cube face of the normal buckets: 2 x 2, 24 buckets, each within about 35
// degrees of its members' mean.
constexpr int kNormalBucketsPerAxis = 2;

// Vertices per cell (of those in one) from which the far field is shared: with fewer, the
// cells' set-up and far passes cost about what they save (issue 18's closing note: homer's 3.2
// per cell, 0.155 -> 0.151 s; rocker-arm's 3.7, 0.305 -> 0.255 s; the bunny's 6.5, 1.41 -> 0.90 s).
constexpr double kSharedFarFieldVerticesPerCell = 3.5;

int normalBucket(const glm::dvec3& n) {
  const glm::dvec3 a = glm::abs(n);
  const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
  const double major = a[axis];
  if (!(major > 0.0)) return 0;  // not a unit normal (shading normals are): any bucket
  const double u = n[(axis + 1) % 3] / major, v = n[(axis + 2) % 3] / major;  // in [-1, 1]
  const auto cell = [](double t) {
    return std::clamp(static_cast<int>((t + 1.0) * 0.5 * kNormalBucketsPerAxis), 0, kNormalBucketsPerAxis - 1);
  };
  const int face = 2 * axis + (n[axis] < 0.0 ? 1 : 0);
  return (face * kNormalBucketsPerAxis + cell(u)) * kNormalBucketsPerAxis + cell(v);
}

// Points (4 doubles each) and unit normals (3 each) into cells: the same cube of cellSize and
// normal bucket; a point alone in its cell is in none.
HemisphereCells makeCells(const std::vector<double>& points, const std::vector<double>& normals,
                          const SelfOcclusionSettings& settings) {
  HemisphereCells cells;
  cells.nearRadius = settings.nearRadius;
  const std::size_t count = points.size() / 4;
  cells.pointCell.assign(count, HemisphereCells::kNoCell);
  struct Keyed {
    std::int64_t x, y, z;
    int bucket;
    std::uint32_t point;
  };
  std::vector<Keyed> keyed(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto grid = [&](int k) { return static_cast<std::int64_t>(std::floor(points[4 * i + k] / settings.cellSize)); };
    keyed[i] = {grid(0), grid(1), grid(2), normalBucket({normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]}),
                static_cast<std::uint32_t>(i)};
  }
  const auto key = [](const Keyed& k) { return std::tie(k.x, k.y, k.z, k.bucket, k.point); };
  std::sort(keyed.begin(), keyed.end(), [&](const Keyed& a, const Keyed& b) { return key(a) < key(b); });
  for (std::size_t begin = 0; begin < count;) {
    std::size_t end = begin + 1;
    while (end < count && keyed[end].x == keyed[begin].x && keyed[end].y == keyed[begin].y &&
           keyed[end].z == keyed[begin].z && keyed[end].bucket == keyed[begin].bucket)
      ++end;
    if (end - begin >= 2) {
      glm::dvec3 centre(0.0), normal(0.0);
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t i = keyed[k].point;
        centre += glm::dvec3(points[4 * i], points[4 * i + 1], points[4 * i + 2]);
        normal += glm::dvec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
      }
      centre /= static_cast<double>(end - begin);
      normal = glm::normalize(normal);  // one bucket's normals are within 90 degrees of each other
      double spread = 0.0, reach = 0.0;
      for (std::size_t k = begin; k < end; ++k) {
        const std::uint32_t i = keyed[k].point;
        spread = std::max(spread, glm::length(glm::dvec3(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]) - normal));
        reach = std::max(reach, glm::length(glm::dvec3(points[4 * i], points[4 * i + 1], points[4 * i + 2]) - centre));
        cells.pointCell[i] = static_cast<std::uint32_t>(cells.spread.size());
      }
      // The kernel tests in float: a little slack keeps its culls conservative.
      cells.spread.push_back(spread * (1.0 + 1e-5) + 1e-6);
      cells.reach.push_back(reach * (1.0 + 1e-5) + 1e-6);
      for (int k = 0; k < 3; ++k) {
        cells.centres.push_back(centre[k]);
        cells.normals.push_back(normal[k]);
      }
    }
    begin = end;
  }
  return cells;
}

}  // namespace

// A quarter texel (half a texel at a face centre is 1 / faceSize radians) at the nearest a far
// cluster comes to a vertex of its cell: nearRadius less the cell's reach.
double selfOcclusionTwinDeviation(const SelfOcclusionSettings& settings) {
  return 0.5 * (settings.nearRadius - 0.5 * std::sqrt(3.0) * settings.cellSize) / settings.coverageFaceSize;
}

double selfOcclusionFromCoverage(const double* coverage, const glm::dvec3& normal) {
  const double A = glm::dot(normal, glm::dvec3(coverage[1], coverage[2], coverage[3])) / 3.141592653589793;
  return std::clamp(A, 0.0, 1.0);
}

SelfOcclusion bakeSelfOcclusion(const Mesh& mesh, const FieldFrame& frame, const SelfOcclusionSettings& settings,
                                BakeBackend& backend, const BakeProgress& progress) {
  settings.validate();
  const auto start = std::chrono::steady_clock::now();
  const ShadingVertices vertices = shadingVertices(mesh);
  const std::size_t count = vertices.positions.size();
  // An open surface is seen from both sides (the renderer shades a back face with its normal
  // flipped), each side its own hemisphere; a surface closed but for small holes (boundary
  // edges under kBackSideBoundaryFraction of its edges: a scan's) shows its inside only
  // through them, and gets its front only, as a closed one does.
  const int sides = boundaryEdgeFraction(mesh) >= kBackSideBoundaryFraction ? 2 : 1;
  std::vector<double> points(4 * count * sides), normals(3 * count * sides);
  for (int side = 0; side < sides; ++side)
    for (std::size_t i = 0; i < count; ++i) {
      const glm::dvec3 normal = side == 0 ? vertices.normals[i] : -vertices.normals[i];
      const glm::dvec3 point = frame.toField(vertices.positions[i]) + settings.offset * normal;
      const std::size_t at = side * count + i;
      for (int k = 0; k < 3; ++k) {
        points[4 * at + k] = point[k];
        normals[3 * at + k] = normal[k];
      }
    }
  HemisphereCells cells;
  if (settings.nearRadius > 0.0) cells = makeCells(points, normals, settings);
  std::size_t inCells = 0;
  for (const std::uint32_t cell : cells.pointCell) inCells += cell != HemisphereCells::kNoCell;
  const bool shared = !cells.spread.empty() && inCells >= kSharedFarFieldVerticesPerCell * cells.spread.size();
  OccluderGeometry occluder = fieldOccluder(mesh, frame);
  if (shared) occluder.twinDeviation = selfOcclusionTwinDeviation(settings);
  backend.setOccluder(occluder, makeCubeTexelTable(settings.coverageFaceSize));
  std::vector<double> coverage;
  std::uint64_t done = 0;
  const std::uint64_t total = points.size() / 4;  // every side's points
  const PointsDone pointsDone = [&](std::uint64_t finished) {
    done += finished;
    if (progress) progress(done, total);
  };
  if (shared)
    backend.computeSharedHemisphereCoverage(points, normals, cells, coverage, pointsDone);
  else
    backend.computeHemisphereCoverage(points, normals, coverage, pointsDone);
  SelfOcclusion out;
  out.meshHash = meshHash(mesh);
  out.meshTriangles = static_cast<std::uint32_t>(mesh.triangles.size());
  out.coverageFaceSize = settings.coverageFaceSize;
  out.offset = static_cast<float>(settings.offset);
  out.sharedFarField = shared;
  out.verticesPerCell = cells.spread.empty() ? 0.0 : static_cast<double>(inCells) / cells.spread.size();
  out.occlusion.resize(count);
  if (sides == 2) out.backOcclusion.resize(count);
  for (int side = 0; side < sides; ++side)
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t at = side * count + i;
      const glm::dvec3 normal(normals[3 * at], normals[3 * at + 1], normals[3 * at + 2]);
      (side == 0 ? out.occlusion : out.backOcclusion)[i] =
          static_cast<float>(selfOcclusionFromCoverage(&coverage[4 * at], normal));
    }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

SelfOcclusion bakeSelfOcclusion(const Mesh& mesh, const SelfOcclusionSettings& settings, BakeBackend& backend,
                                const BakeProgress& progress) {
  return bakeSelfOcclusion(mesh, computeFieldFrame(mesh), settings, backend, progress);
}

}  // namespace aof
