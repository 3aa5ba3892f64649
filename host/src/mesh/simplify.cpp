#include <aof/error.h>
#include "mesh/simplify.h"

#include "mesh/openmesh_mesh.h"
#include "mesh/triangle_bvh.h"

#include "util/parallel.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/McDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <meshoptimizer.h>

#include <glm/common.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/component_wise.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>

namespace aof {
namespace {

// Keeps the referenced vertices only, in first-use order.
Mesh compactMesh(const Mesh& source, const std::vector<unsigned>& indices) {
  Mesh result;
  result.source = source.source;
  std::vector<std::uint32_t> remap(source.positions.size(), UINT32_MAX);
  for (std::size_t i = 0; i + 2 < indices.size(); i += 3) {
    std::array<std::uint32_t, 3> tri{};
    for (int corner = 0; corner < 3; ++corner) {
      std::uint32_t& slot = remap[indices[i + corner]];
      if (slot == UINT32_MAX) {
        slot = static_cast<std::uint32_t>(result.positions.size());
        result.positions.push_back(source.positions[indices[i + corner]]);
      }
      tri[corner] = slot;
    }
    result.triangles.push_back(tri);
  }
  return result;
}

// The mesh's bounding box: decimaters see positions relative to its centre, in units of its
// extent. meshoptimizer works in float, and OpenMesh's quadrics (plane offsets n . p squared)
// cancel catastrophically for a small mesh far from its origin: every collapse came out
// illegal for a 1e-3 sphere 1e6 away.
struct UnitFrame {
  glm::dvec3 centre{0.0};
  double extent = 1.0;
  explicit UnitFrame(const Mesh& mesh) {
    const MeshBounds box = meshBounds(mesh);
    centre = box.centre();
    extent = std::max(glm::compMax(box.size()), 1e-300);
  }
  glm::dvec3 toUnit(const glm::dvec3& p) const { return (p - centre) / extent; }
  glm::dvec3 fromUnit(const glm::dvec3& p) const { return centre + extent * p; }
};

// The largest distance from the original's vertices (those its triangles use: files may hold
// stray ones) to the simplified surface. A vertex is measured exactly only when it might
// raise the largest so far: a search stops at the first triangle nearer than that, which
// leaves the result what an exhaustive search gives, in any order (each thread's own
// largest bounds its searches, so the threads need not share it).
double vertexDeviation(const Mesh& original, const Mesh& simplified) {
  std::vector<double> triangles;
  triangles.reserve(9 * simplified.triangles.size());
  for (const auto& tri : simplified.triangles)
    for (const std::uint32_t v : tri) {
      const glm::dvec3& p = simplified.positions[v];
      triangles.insert(triangles.end(), {p.x, p.y, p.z});
    }
  const TriangleBvh bvh(triangles);
  std::vector<bool> used(original.positions.size(), false);
  for (const auto& tri : original.triangles)
    for (const std::uint32_t v : tri) used[v] = true;
  constexpr unsigned kThreads = 16;
  std::vector<double> largest(kThreads, 0.0);
  const std::size_t count = original.positions.size();
  parallelFor(kThreads, [&](std::size_t thread) {
    for (std::size_t v = thread; v < count; v += kThreads)
      if (used[v]) largest[thread] = std::max(largest[thread], bvh.distanceBeyond(original.positions[v], largest[thread]));
  });
  return count == 0 ? 0.0 : *std::max_element(largest.begin(), largest.end());
}

// meshoptimizer's input, built once for all passes: float positions in the unit frame and the
// index list.
class MeshOptimizerInput {
 public:
  explicit MeshOptimizerInput(const Mesh& mesh) : mesh_(mesh), frame_(mesh), positions_(3 * mesh.positions.size()) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const glm::dvec3 unit = frame_.toUnit(mesh.positions[v]);
      for (int k = 0; k < 3; ++k) positions_[3 * v + k] = static_cast<float>(unit[k]);
    }
    indices_.reserve(3 * mesh.triangles.size());
    for (const auto& tri : mesh.triangles) indices_.insert(indices_.end(), tri.begin(), tri.end());
  }

  // One meshopt_simplify pass: to the triangle target, or until its own error estimate (not a
  // bound: 1.1 to 2.7 times under the measured vertex deviation on the shared meshes) would
  // exceed targetError (mesh units; 0: none).
  Mesh pass(std::size_t targetTriangles, double targetErrorMeshUnits) const {
    std::vector<unsigned> simplified(indices_.size());
    // In the unit frame meshoptimizer's relative error is in units of the extent.
    const float targetError =
        targetErrorMeshUnits > 0 ? static_cast<float>(targetErrorMeshUnits / frame_.extent) : FLT_MAX;
    const std::size_t count =
        meshopt_simplify(simplified.data(), indices_.data(), indices_.size(), positions_.data(),
                         mesh_.positions.size(), 3 * sizeof(float), 3 * targetTriangles, targetError,
                         targetErrorMeshUnits > 0 ? meshopt_SimplifyLockBorder : 0);
    simplified.resize(count);
    return compactMesh(mesh_, simplified);
  }

  // meshoptimizer's topology-free simplifier (vertices merged on a grid) to the target.
  Mesh sloppy(std::size_t targetTriangles) const {
    std::vector<unsigned> simplified(indices_.size());
    const std::size_t count =
        meshopt_simplifySloppy(simplified.data(), indices_.data(), indices_.size(), positions_.data(),
                               mesh_.positions.size(), 3 * sizeof(float), 3 * targetTriangles, FLT_MAX, nullptr);
    simplified.resize(count);
    return compactMesh(mesh_, simplified);
  }

 private:
  const Mesh& mesh_;
  const UnitFrame frame_;
  std::vector<float> positions_;
  std::vector<unsigned> indices_;
};

// With a deviation bound, meshoptimizer's estimate is checked against the measured vertex
// deviation and the estimate's target tightened until the measurement meets the bound.
Simplification simplifyWithMeshOptimizer(const Mesh& mesh, std::size_t targetTriangles, double maxDeviation) {
  const MeshOptimizerInput input(mesh);
  Simplification result;
  double targetError = maxDeviation;
  for (int attempt = 0; attempt < 6; ++attempt) {
    result.mesh = input.pass(targetTriangles, targetError);
    result.deviation = vertexDeviation(mesh, result.mesh);
    if (++result.passes == 1) result.firstPassDeviation = result.deviation;
    // Without a bound the target is what was asked for. Edge collapses cannot thin some
    // meshes (a 30000-corner polygon's fan stopped at 2919 triangles against 500, issue 15):
    // then the topology-free simplifier, when it gets closer.
    if (!(maxDeviation > 0) && result.mesh.triangles.size() > 2 * targetTriangles) {
      Mesh coarse = input.sloppy(targetTriangles);
      if (!coarse.triangles.empty() && coarse.triangles.size() < result.mesh.triangles.size()) {
        result.mesh = std::move(coarse);
        result.deviation = vertexDeviation(mesh, result.mesh);
        ++result.passes;
      }
    }
    if (!(maxDeviation > 0) || result.deviation <= maxDeviation) return result;
    targetError *= 0.9 * maxDeviation / result.deviation;
  }
  result.mesh = mesh;  // no pass met the bound: the mesh as it is
  result.deviation = 0.0;
  return result;
}

// McDecimaterT draws its candidate collapses from the C library's rand(): one at a time, from
// a fixed seed, so that the result is deterministic.
std::mutex randMutex;

Simplification simplifyWithOpenMesh(const Mesh& mesh, std::size_t targetTriangles, double maxDeviation) {
  OmMesh om;
  std::vector<OmMesh::VertexHandle> vertices;
  vertices.reserve(mesh.positions.size());
  const UnitFrame frame(mesh);
  for (const auto& p : mesh.positions) {
    const glm::dvec3 unit = frame.toUnit(p);
    vertices.push_back(om.add_vertex(OmMesh::Point(unit.x, unit.y, unit.z)));
  }
  Mesh kept;  // faces the half-edge structure rejects (non-manifold, degenerate)
  for (const auto& tri : mesh.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] ||
        !om.add_face(vertices[tri[0]], vertices[tri[1]], vertices[tri[2]]).is_valid())
      kept.triangles.push_back(tri);
  }
  om.request_face_normals();  // the normal-flipping module needs them
  om.update_face_normals();
  const std::size_t target = targetTriangles > kept.triangles.size() ? targetTriangles - kept.triangles.size() : 1;
  // A deviation bound through ModHausdorffT, which keeps every original vertex within the
  // tolerance of the face it now lies on (ModQuadricT's error is area-weighted: no distance).
  const double tolerance = maxDeviation > 0 ? maxDeviation / frame.extent : 0.0;
  using Quadric = OpenMesh::Decimater::ModQuadricT<OmMesh>;
  using NormalFlipping = OpenMesh::Decimater::ModNormalFlippingT<OmMesh>;
  using Hausdorff = OpenMesh::Decimater::ModHausdorffT<OmMesh>;
  // Two stages: the multiple-choice decimater (random candidates, no heap) takes large meshes
  // to four times the target about four times faster than the heap-ordered one, which then
  // makes the last, most visible collapses in priority order. Not with a tolerance: after the
  // multiple-choice stage vertices lay beyond the Hausdorff module's tolerance (0.032 against
  // 0.0084 bounding radii on spot.obj).
  if (om.n_faces() > 8 * target && tolerance == 0) {
    OpenMesh::Decimater::McDecimaterT<OmMesh> coarse(om);
    Quadric::Handle quadric;
    NormalFlipping::Handle normalFlipping;
    coarse.add(quadric);
    coarse.module(quadric).unset_max_err();
    coarse.add(normalFlipping);
    if (!coarse.initialize()) fail(ErrorKind::Input, mesh.source, ": cannot initialise the decimater");
    coarse.set_samples(8);
    std::lock_guard<std::mutex> lock(randMutex);
    std::srand(1);
    coarse.decimate_to_faces(0, 4 * target);
    om.garbage_collection();  // while the decimater holds the status attributes
  }
  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
  Quadric::Handle quadric;
  NormalFlipping::Handle normalFlipping;
  Hausdorff::Handle hausdorff;
  decimater.add(quadric);
  decimater.module(quadric).unset_max_err();  // the only priority module (PITFALLS.md)
  decimater.add(normalFlipping);
  if (tolerance > 0) {
    decimater.add(hausdorff);
    decimater.module(hausdorff).set_tolerance(static_cast<float>(tolerance));
  }
  if (!decimater.initialize()) fail(ErrorKind::Input, mesh.source, ": cannot initialise the decimater");
  decimater.decimate_to_faces(0, target);
  om.garbage_collection();
  Simplification simplification;
  Mesh& result = simplification.mesh;
  result.source = mesh.source;
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    result.positions.push_back(frame.fromUnit({p[0], p[1], p[2]}));
  }
  for (const auto fh : om.faces()) {
    std::array<std::uint32_t, 3> tri{};
    int corner = 0;
    for (const auto vh : om.fv_range(fh))
      if (corner < 3) tri[corner++] = static_cast<std::uint32_t>(vh.idx());
    result.triangles.push_back(tri);
  }
  // The rejected faces keep their original vertices, appended after the decimated ones.
  if (!kept.triangles.empty()) {
    const auto base = static_cast<std::uint32_t>(result.positions.size());
    result.positions.insert(result.positions.end(), mesh.positions.begin(), mesh.positions.end());
    for (auto tri : kept.triangles) result.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
  }
  simplification.deviation = vertexDeviation(mesh, result);
  return simplification;
}

}  // namespace

const char* simplifierName(Simplifier simplifier) {
  return simplifier == Simplifier::OpenMesh ? "openmesh" : "meshoptimizer";
}

double surfaceDeviation(const Mesh& original, const Mesh& simplified) { return vertexDeviation(original, simplified); }

Simplification simplifyMesh(const Mesh& mesh, std::size_t targetTriangles, double maxDeviation, Simplifier simplifier) {
  Simplification result;
  result.inputTriangles = mesh.triangles.size();
  if ((targetTriangles == 0 && !(maxDeviation > 0)) || (targetTriangles > 0 && mesh.triangles.size() <= targetTriangles)) {
    result.mesh = mesh;
    return result;
  }
  const std::size_t target = targetTriangles > 0 ? targetTriangles : 1;
  result = simplifier == Simplifier::OpenMesh ? simplifyWithOpenMesh(mesh, target, maxDeviation)
                                              : simplifyWithMeshOptimizer(mesh, target, maxDeviation);
  result.inputTriangles = mesh.triangles.size();
  if (result.mesh.triangles.size() == mesh.triangles.size()) result.deviation = 0.0;
  return result;
}

Mesh simplifyMesh(const Mesh& mesh, std::size_t targetTriangles, Simplifier simplifier) {
  return simplifyMesh(mesh, targetTriangles, 0.0, simplifier).mesh;
}

double resolvableDeviationAt(double distance, std::uint32_t coverageFaceSize) {
  return std::sqrt(2.0 * distance + distance * distance) / coverageFaceSize;
}

double distanceResolving(double deviation, std::uint32_t coverageFaceSize) {
  const double silhouette = deviation * coverageFaceSize;  // sqrt(2 h + h^2) at that distance
  return std::sqrt(1.0 + silhouette * silhouette) - 1.0;
}

double resolvableDeviation(const BakeParameters& sampling) {
  return resolvableDeviationAt(sampling.nearestDistance, sampling.coverageFaceSize);
}

std::vector<DistanceLevel> distanceLevels(Mesh base, double baseDeviation, const BakeParameters& sampling, float rFar,
                                          double boundingRadius) {
  std::vector<DistanceLevel> levels(1);
  levels[0].mesh = std::move(base);
  levels[0].deviation = baseDeviation;
  // Levels are simplification: with --simplify 0 the mesh is baked as it is, at every distance.
  if (!sampling.distanceLevels || sampling.simplifyTriangles == 0) return levels;
  const std::uint32_t cube = sampling.coverageFaceSize, radial = sampling.radialSamples;
  // The hull distances of the radial samples (radialSampleRadii), at their smallest: with r0
  // at most one bounding radius, sample k is at least this far out.
  const double nearest = sampling.nearestDistance, farthest = std::max(static_cast<double>(rFar) - 1.0, 1.0 * nearest);
  for (std::uint32_t k = 1; k < radial; ++k) {
    const double distance = nearest * std::pow(farthest / nearest, static_cast<double>(k) / (radial - 1));
    const double bound = kLevelTexelFraction * resolvableDeviationAt(distance, cube);
    const DistanceLevel& previous = levels.back();
    if (bound < 1.25 * previous.deviation || previous.mesh.triangles.size() <= kMinLevelTriangles) continue;
    const Simplification coarser =
        simplifyMesh(levels[0].mesh, 0, (bound - baseDeviation) * boundingRadius, Simplifier::MeshOptimizer);
    if (4 * coarser.mesh.triangles.size() > 3 * previous.mesh.triangles.size()) continue;
    DistanceLevel level;
    level.mesh = coarser.mesh;
    level.deviation = baseDeviation + coarser.deviation / boundingRadius;
    level.minDistance = distanceResolving(level.deviation / kLevelTexelFraction, cube);
    levels.push_back(std::move(level));
  }
  return levels;
}

Simplification simplifyForBake(const Mesh& mesh, const BakeParameters& sampling, double boundingRadius) {
  if (sampling.simplifyTriangles == kSimplifyToResolution)
    return simplifyMesh(mesh, 0, resolvableDeviation(sampling) * boundingRadius, sampling.simplifier);
  return simplifyMesh(mesh, sampling.simplifyTriangles, 0.0, sampling.simplifier);
}

}  // namespace aof
