// Occluder simplification before baking: the depth cubes cannot resolve triangles much
// smaller than a texel, and the bake's cost is linear in triangles.
#pragma once

#include <cstddef>

#include <aof/field.h>
#include <aof/mesh.h>

namespace aof {

// BakeParameters::simplifyTriangles meaning "to what the depth cube can resolve" (--simplify
// auto): no triangle target, a deviation bound from resolvableDeviation instead.
constexpr std::uint32_t kSimplifyToResolution = 0xFFFFFFFFu;

struct Simplification {
  Mesh mesh;
  std::size_t inputTriangles = 0;
  // How far the surface moved: the largest distance from an input vertex to the simplified
  // surface, measured (mesh units; 0 when nothing was collapsed).
  double deviation = 0.0;
  // meshoptimizer with a bound: the passes made and the first one's measured deviation (its
  // own error estimate, the pass's target, is not a bound; later passes aim lower).
  int passes = 0;
  double firstPassDeviation = 0.0;
};

// Decimates by quadric edge collapses until `targetTriangles` (0: no target) or as far as
// the surface moves at most `maxDeviation` (mesh units; 0: no bound): OpenMesh's Decimater
// with its Hausdorff module, or meshoptimizer passes checked by measuring.
Simplification simplifyMesh(const Mesh& mesh, std::size_t targetTriangles, double maxDeviation, Simplifier simplifier);

// The deviation a depth cube cannot see, in bounding radii: half a depth-cube texel at a face
// centre (1 / coverageFaceSize radians) at the distance of the silhouette seen from the
// nearest sample points. A point h outside a surface of curvature radius R sees its silhouette
// sqrt(2 h R + h^2) away; R is one bounding radius, h = nearestDistance.
double resolvableDeviation(const BakeParameters& sampling);

// What bakeField bakes: the settings' simplification (a triangle target, or with
// kSimplifyToResolution the resolvable deviation) of a mesh whose bounding radius is given.
Simplification simplifyForBake(const Mesh& mesh, const BakeParameters& sampling, double boundingRadius);

// Decimates to at most `targetTriangles` (no-op when the mesh is already that small) with
// quadric edge collapses. MeshOptimizer (meshopt_simplify) is the fast default; OpenMesh's
// Decimater keeps faces its half-edge structure rejects (non-manifold) as they are. Both are
// deterministic. Either may stop short of the target where collapses would break topology.
Mesh simplifyMesh(const Mesh& mesh, std::size_t targetTriangles, Simplifier simplifier = Simplifier::MeshOptimizer);

const char* simplifierName(Simplifier simplifier);

}  // namespace aof
