// Self-occlusion: an occluder's ambient occlusion of itself at its own shading vertices
// (shading_vertices.h), the other half of the seed paper's AO, precomputed once per mesh and
// reused wherever the object is placed. The same depth cubes as a field's samples: at each
// shading vertex, moved a little along its normal, the occluder is rendered into a depth cube
// of which only the hemisphere around the normal counts, and A = n . Upsilon / pi (the
// cosine-weighted visibility: Upsilon is the integral of w over the covered directions).
#pragma once

#include <cstdint>
#include <vector>

#include <aof/bake.h>
#include <aof/field_frame.h>
#include <aof/mesh.h>

namespace aof {

// Boundary edges from which a mesh's back side is baked too (self_occlusion.cpp).
constexpr double kBackSideBoundaryFraction = 0.01;

struct SelfOcclusionSettings {
  std::uint32_t coverageFaceSize = 32;  // depth-cube face at each vertex
  double offset = 1e-4;                 // along the normal, bounding radii
  // The far field shared per cell (docs/BAKE.md): vertices in one cube of cellSize whose
  // normals share a bucket see the clusters wholly beyond nearRadius of their centre from
  // that centre (a parallax of at most cellSize sqrt(3) / 2 / nearRadius radians); each
  // renders the rest itself. nearRadius 0: every vertex renders every cluster itself.
  double nearRadius = 0.2;              // bounding radii
  double cellSize = 0.04;               // bounding radii
  void validate() const;                // throws aof::Error (Usage) naming the absurd value
};

struct SelfOcclusion {
  std::uint64_t meshHash = 0;  // of the mesh it was baked from (meshHash in mesh.h)
  std::uint32_t meshTriangles = 0;
  std::uint32_t coverageFaceSize = 0;
  float offset = 0.0f;             // bounding radii
  std::vector<float> occlusion;    // A per shading vertex, in [0, 1], on its normal's side
  // The same on the other side (around -n, from the point offset along -n), for an open mesh
  // (boundary edges at least kBackSideBoundaryFraction of its edges); empty otherwise.
  std::vector<float> backOcclusion;
  double seconds = 0.0;            // the coverage's wall time
  // How the far field went (not stored in files): shared per cell or not, and the cells'
  // vertices per cell (0: no cells, nearRadius 0).
  bool sharedFarField = false;
  double verticesPerCell = 0.0;
};

// The occluder the kernel sees is the mesh itself, every triangle (the nearest geometry
// decides a vertex's occlusion, where a simplification would move it; levels of detail by
// distance were tried and cost more than they saved, docs/BAKE.md), in `frame`; with a
// shared far field (settings.nearRadius > 0, where the cells hold 3.5 vertices or more on
// average), the clusters beyond nearRadius of a cell are seen from its centre, simplified
// within a quarter texel there. progress: (done, total) of the points, a shading vertex's each side one.
SelfOcclusion bakeSelfOcclusion(const Mesh& mesh, const FieldFrame& frame, const SelfOcclusionSettings& settings,
                                BakeBackend& backend, const BakeProgress& progress = {});

// The same in the mesh's own field frame (computeFieldFrame).
SelfOcclusion bakeSelfOcclusion(const Mesh& mesh, const SelfOcclusionSettings& settings, BakeBackend& backend,
                                const BakeProgress& progress = {});

// How far the far passes' twins of the clusters may deviate from the mesh (bounding radii):
// a quarter texel at the nearest a far cluster comes to a vertex of its cell.
double selfOcclusionTwinDeviation(const SelfOcclusionSettings& settings);

// A = n . Upsilon / pi, clamped to [0, 1]: from one point's hemisphere coverage (Omega,
// Upsilon) and its unit normal.
double selfOcclusionFromCoverage(const double* coverage, const glm::dvec3& normal);

}  // namespace aof
