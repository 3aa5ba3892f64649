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
// over the sheet within it see the sheet's region by Lambert's formula (docs/BAKE.md). The
// region stands for a sheet's faces, not its walls: for a thin sheet seen from any height,
// for a thick one (half-thickness above kThinSheet) only close over it.
constexpr double kSheetLensHeight = 1.0;
// Every direction but the nearest to the poles: r0 (up to this) passes r_far there, so every
// receiver over a thin sheet is inside its lens.
constexpr double kThinSheetLensHeight = 64.0;
// Receiver sets and error estimates start this far past a sheet's outline within this height
// of its plane, past the hull elsewhere (FieldFrame::receiverStart): a geometric rule that the
// lens height does not move.
constexpr double kReceiverOutlineHeight = 0.5;
constexpr double kThinSheet = 0.01;  // half-thickness, bounding radii (AOF_THIN_SHEET at run time)
// A sheet whose triangles cover at least this share of its convex outline is that outline; one
// that does not (holes, bays, a figure's limbs) is the boundary of what they cover.
constexpr double kSheetFilled = 0.95;

// A sheet's in-plane basis (u, v) for its unit normal N: one fixed rule, so that the bake, the
// file's edges and the runtime agree (u = normalize(N x x-axis), or N x y-axis when N is near
// the x-axis; v = N x u).
void sheetPlaneBasis(const glm::dvec3& N, glm::dvec3* u, glm::dvec3* v);

// One layer of a layered sheet (docs/BAKE.md, "Layers"; host/src/frame/sheet_layers.h).
struct SheetLayerGeometry {
  double offset = 0.0;            // its mid-plane's height along the layers' normal, field units
  double halfThickness = 0.0;     // field units
  std::vector<glm::dvec4> edges;  // its convex outline in the plane basis, counter-clockwise
};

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
  // The share of the outline's area the triangles cover (on a 256-cell grid), the region's
  // boundary edges (ax, ay, bx, by) in the basis (sheetU, sheetV), the region on their left
  // (sheet_region.h; at most AOF_SHEET_MAX_EDGES), and the lens height.
  double outlineFill = 0.0;
  std::vector<glm::dvec4> sheetEdges;
  double sheetHalfThickness = 0.0;  // largest |N.x| of a vertex, bounding radii
  double lensHeight = 0.0;
  // Layered sheets (sheet_layers.h; not a sheet): the layers' unit normal and each layer's
  // mid-plane height, half-thickness and convex outline in the basis sheetPlaneBasis(layerNormal).
  glm::dvec3 layerNormal{0.0};
  std::vector<SheetLayerGeometry> layers;
  bool isLayered() const { return !layers.empty(); }

 private:
  double r0WithLens(const glm::dvec3& direction, double height) const;

 public:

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
  // Where points "outside the occluder" along a real unit direction start: past the hull, or
  // for a sheet's directions that cross its outline within kReceiverOutlineHeight of its
  // plane, past the outline (r0 with that lens height).
  double receiverStart(const glm::dvec3& direction) const;
};

// o is the hull's volume centroid (strictly inside a hull with volume), or the mean vertex of
// a degenerate occluder. Throws aof::Error (Input) for a mesh of zero extent.
FieldFrame computeFieldFrame(const Mesh& mesh);

}  // namespace aof
