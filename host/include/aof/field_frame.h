// The field frame (METHOD.md, Precomputation step 1): centre o inside the convex hull, the
// bounding radius, and the hull itself in field units (x_field = (x_world - o) / radius).
#pragma once

#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <aof/mesh.h>

namespace aof {

struct ConvexHull {
  // Outward unit normal n and offset d per facet: a point x is inside when dot(n, x) <= d.
  std::vector<glm::dvec4> planes;
  // No volume (a flat, collinear or single-point occluder): r0 is 0 in every direction.
  bool degenerate = false;
};

// Convex hull through qhull; a hull without volume is reported as degenerate, not an error.
ConvexHull computeConvexHull(const std::vector<glm::dvec3>& points);

// Distance from `origin` (inside the hull) along unit `direction` to the hull's boundary.
double hullExitDistance(const ConvexHull& hull, const glm::dvec3& origin, const glm::dvec3& direction);

struct FieldFrame {
  glm::dvec3 centre{0.0};       // o, world units
  double boundingRadius = 1.0;  // world units; every vertex is within it of o
  ConvexHull hull;              // in field units
  bool isVolumeCentroid = false;

  glm::dvec3 toField(const glm::dvec3& world) const { return (world - centre) / boundingRadius; }
  double r0(const glm::dvec3& direction) const { return hullExitDistance(hull, glm::dvec3(0.0), direction); }
};

// o is the hull's volume centroid (strictly inside a hull with volume), or the mean vertex of
// a degenerate occluder. Throws aof::Error (Input) for a mesh of zero extent.
FieldFrame computeFieldFrame(const Mesh& mesh);

}  // namespace aof
