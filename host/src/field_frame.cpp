#include <aof/error.h>
#include <aof/field_frame.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <cmath>
#include <cstdio>
#include <limits>

#include <glm/geometric.hpp>

namespace aof {
namespace {

struct HullWithVolume {
  ConvexHull hull;
  glm::dvec3 volumeCentroid{0.0};
};

// Runs qhull on points already normalised to O(1) (qhull's precision is absolute).
bool runQhull(const std::vector<glm::dvec3>& points, HullWithVolume& result) {
  std::vector<coordT> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const auto& p : points) {
    coordinates.push_back(p.x);
    coordinates.push_back(p.y);
    coordinates.push_back(p.z);
  }
  char* errorText = nullptr;
  size_t errorSize = 0;
  FILE* errorStream = open_memstream(&errorText, &errorSize);  // qhull's messages are not ours
  qhT context;
  qhT* qh = &context;
  qh_zero(qh, errorStream);
  char options[] = "qhull Qt";
  const int exitCode =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, options, nullptr, errorStream);
  bool ok = exitCode == 0;
  if (ok) {
    glm::dvec3 interior(0.0);
    int vertexCount = 0;
    vertexT* vertex;
    FORALLvertices {
      interior += glm::dvec3(vertex->point[0], vertex->point[1], vertex->point[2]);
      ++vertexCount;
    }
    interior /= std::max(vertexCount, 1);
    double volume = 0.0;
    glm::dvec3 moment(0.0);
    facetT* facet;
    FORALLfacets {
      result.hull.planes.emplace_back(facet->normal[0], facet->normal[1], facet->normal[2], -facet->offset);
      glm::dvec3 corner[3];
      int corners = 0;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        if (corners < 3) corner[corners] = glm::dvec3(vertex->point[0], vertex->point[1], vertex->point[2]);
        ++corners;
      }
      if (corners == 3) {
        const double tetra =
            std::fabs(glm::dot(corner[0] - interior, glm::cross(corner[1] - interior, corner[2] - interior))) / 6.0;
        volume += tetra;
        moment += tetra * (interior + corner[0] + corner[1] + corner[2]) / 4.0;
      }
    }
    ok = volume > 1e-12;
    result.volumeCentroid = ok ? moment / volume : interior;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(errorStream);
  std::free(errorText);
  return ok;
}

}  // namespace

ConvexHull computeConvexHull(const std::vector<glm::dvec3>& points) {
  HullWithVolume result;
  if (points.size() < 4 || !runQhull(points, result)) {
    ConvexHull degenerate;
    degenerate.degenerate = true;
    return degenerate;
  }
  return result.hull;
}

double hullExitDistance(const ConvexHull& hull, const glm::dvec3& origin, const glm::dvec3& direction) {
  if (hull.degenerate) return 0.0;
  double distance = std::numeric_limits<double>::infinity();
  for (const auto& plane : hull.planes) {
    const glm::dvec3 normal(plane);
    const double along = glm::dot(normal, direction);
    if (along > 0.0) distance = std::min(distance, std::max(0.0, plane.w - glm::dot(normal, origin)) / along);
  }
  return std::isfinite(distance) ? distance : 0.0;
}

FieldFrame computeFieldFrame(const Mesh& mesh) {
  AOF_CHECK(!mesh.positions.empty());
  const MeshBounds box = meshBounds(mesh);
  // Normalise to O(1) around the box centre so the hull is scale and offset invariant.
  const glm::dvec3 boxCentre = box.centre();
  const double boxScale = 0.5 * glm::length(box.size());
  if (!(boxScale > 0.0) || !(boxScale > 1e-12 * glm::length(boxCentre)))
    fail(ErrorKind::Input, mesh.source, ": mesh has zero extent (all vertices coincide)");
  std::vector<glm::dvec3> normalised;
  normalised.reserve(mesh.positions.size());
  glm::dvec3 mean(0.0);
  for (const auto& p : mesh.positions) {
    normalised.push_back((p - boxCentre) / boxScale);
    mean += normalised.back();
  }
  mean /= static_cast<double>(normalised.size());

  HullWithVolume result;
  FieldFrame frame;
  const bool hasVolume = normalised.size() >= 4 && runQhull(normalised, result);
  const glm::dvec3 centreNormalised = hasVolume ? result.volumeCentroid : mean;
  frame.isVolumeCentroid = hasVolume;
  frame.centre = boxCentre + boxScale * centreNormalised;
  double radius = 0.0;
  for (const auto& p : normalised) radius = std::max(radius, glm::length(p - centreNormalised));
  frame.boundingRadius = radius * boxScale;
  if (!hasVolume) {
    frame.hull.degenerate = true;
    return frame;
  }
  // n . x_n <= d  <=>  n . x_field <= (d - n . o_n) / radius, with x_n = o_n + radius x_field.
  for (const auto& plane : result.hull.planes) {
    const glm::dvec3 normal(plane);
    frame.hull.planes.emplace_back(normal, (plane.w - glm::dot(normal, centreNormalised)) / radius);
  }
  return frame;
}

}  // namespace aof
