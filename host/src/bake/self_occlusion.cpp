#include <aof/cube_map.h>
#include <aof/error.h>
#include "util/kernel_math.h"
#include <aof/self_occlusion.h>
#include "mesh/shading_vertices.h"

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
  backend.setOccluder(fieldOccluder(mesh, frame), makeCubeTexelTable(settings.coverageFaceSize));
  std::vector<double> coverage;
  std::uint64_t done = 0;
  const std::uint64_t total = points.size() / 4;  // every side's points
  backend.computeHemisphereCoverage(points, normals, coverage, [&](std::uint64_t finished) {
    done += finished;
    if (progress) progress(done, total);
  });
  SelfOcclusion out;
  out.meshHash = meshHash(mesh);
  out.meshTriangles = static_cast<std::uint32_t>(mesh.triangles.size());
  out.coverageFaceSize = settings.coverageFaceSize;
  out.offset = static_cast<float>(settings.offset);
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
