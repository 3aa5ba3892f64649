// The field frame (METHOD.md, Precomputation step 1): centre o inside the convex hull, the
// bounding radius, and the hull itself in field units (x_field = (x_world - o) / radius).
#pragma once

#include <vector>

#include <glm/vec2.hpp>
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

// A sheet: an occluder whose vertices lie within this many bounding radii of a plane through o
// (a slab up to 0.07 radii thick measured better as a sheet than as a solid; at 0.14 mixed).
constexpr double kSheetThickness = 0.1;
// A sheet's lens: directions whose ray from o crosses the sheet's outline less than this many
// bounding radii off its plane start their radial samples beyond the outline, and receivers
// over the sheet within it see the outline polygon (docs/BAKE.md). A sheet that fills its
// outline (kSheetFilled) is that polygon, seen from any height; one that does not is the
// polygon only close to it; so is a filled sheet thicker than kThinSheet, since the polygon
// lies in its mid-plane, not on its faces.
constexpr double kSheetLensHeight = 1.0;
constexpr double kFilledSheetLensHeight = 4.0;
// The share of its outline's area a sheet's triangles cover, at least, to be taken as filled.
constexpr double kSheetFilled = 0.95;
constexpr double kThinSheet = 0.01;  // half-thickness, bounding radii

struct FieldFrame {
  glm::dvec3 centre{0.0};       // o, world units
  double boundingRadius = 1.0;  // world units; every vertex is within it of o
  ConvexHull hull;              // in field units
  bool isVolumeCentroid = false;
  // A sheet's unit plane normal (field frame), or 0: its cube map is stored in remapped
  // directions (aofSheetLookupSine, kernels/aof_runtime.h) and r0 follows its lens.
  glm::dvec3 sheetNormal{0.0};
  // A sheet's outline: the convex hull of its vertices projected on its plane, in the plane
  // basis (sheetU, sheetV), counter-clockwise around o (inside it), with each vertex's angle.
  glm::dvec3 sheetU{0.0}, sheetV{0.0};
  std::vector<glm::dvec2> outline;
  std::vector<double> outlineAngles;
  // The share of the outline's area the triangles cover (on a 128 x 128 grid), and the lens
  // height that follows from it and the thickness (kSheetLensHeight or kFilledSheetLensHeight).
  double outlineFill = 0.0;
  double sheetHalfThickness = 0.0;  // largest |N.x| of a vertex, bounding radii
  double lensHeight = 0.0;

  // Distance from o within the sheet's plane along a unit in-plane direction to its outline.
  double outlineDistance(const glm::dvec3& inPlaneDirection) const;

  bool isSheet() const { return sheetNormal != glm::dvec3(0.0); }
  glm::dvec3 toField(const glm::dvec3& world) const { return (world - centre) / boundingRadius; }
  // The stored cube map's direction for a real direction w from o, and back.
  glm::dvec3 lookupDirection(const glm::dvec3& w) const;
  glm::dvec3 sampleDirection(const glm::dvec3& lookup) const;
  // Distance from o along a real unit direction to the hull, or for a sheet's lens
  // directions to its outline.
  double r0(const glm::dvec3& direction) const;
};

// o is the hull's volume centroid (strictly inside a hull with volume), or the mean vertex of
// a degenerate occluder. Throws aof::Error (Input) for a mesh of zero extent.
FieldFrame computeFieldFrame(const Mesh& mesh);

}  // namespace aof
