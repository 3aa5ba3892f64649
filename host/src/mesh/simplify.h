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

// The largest distance from the original's vertices (those its triangles use) to the
// simplified surface, measured (its units).
double surfaceDeviation(const Mesh& original, const Mesh& simplified);

// The deviation a depth cube cannot see, in bounding radii: half a depth-cube texel at a face
// centre (1 / coverageFaceSize radians) at the distance of the silhouette seen from the
// nearest sample points. A point h outside a surface of curvature radius R sees its silhouette
// sqrt(2 h R + h^2) away; R is one bounding radius, h = nearestDistance.
double resolvableDeviation(const BakeParameters& sampling);

// The same bound for a sample point `distance` bounding radii outside the hull.
double resolvableDeviationAt(double distance, std::uint32_t coverageFaceSize);

// The hull distance from which resolvableDeviationAt is at least `deviation` (bounding radii).
double distanceResolving(double deviation, std::uint32_t coverageFaceSize);

// Level of detail by distance (issue 12): a sample point h bounding radii outside the hull
// sees a depth-cube texel h-fold wider on the occluder, so far samples may see a coarser
// occluder. Level 0 is `base` (what simplifyForBake made, its deviation from the input mesh
// in bounding radii); each later one, made for the distance of one radial sample, is `base`
// simplified further, as far as its deviation from the input mesh (the base's plus its own
// from the base's vertices) stays below what the depth cube resolves there; `minDistance`
// is where that starts. A level that would save less than a quarter of the previous one's
// triangles is not made, nor any after one of kMinLevelTriangles or fewer; none with
// simplification off (simplifyTriangles 0: the mesh as it is at every distance).
struct DistanceLevel {
  Mesh mesh;
  double deviation = 0.0;    // bounding radii, from the input mesh
  double minDistance = 0.0;  // bounding radii from the hull
};
constexpr std::size_t kMinLevelTriangles = 48;
// A level deviates by at most this fraction of resolvableDeviationAt its nearest samples:
// a quarter texel. Half a texel (what --simplify auto allows the nearest samples) raised the
// field's error on the ground under spot and the teapot by 8%; a quarter left every shared
// mesh's error within 1% (bench/lod_effect.sh, docs/BAKE.md).
constexpr double kLevelTexelFraction = 0.5;
std::vector<DistanceLevel> distanceLevels(Mesh base, double baseDeviation, const BakeParameters& sampling, float rFar,
                                          double boundingRadius);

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
