#include <aof/error.h>
#include <aof/simplify.h>

#include "openmesh_mesh.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/McDecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <meshoptimizer.h>

#include <glm/common.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/component_wise.hpp>

#include <algorithm>
#include <cfloat>
#include <cstdlib>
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

Mesh simplifyWithMeshOptimizer(const Mesh& mesh, std::size_t targetTriangles) {
  const UnitFrame frame(mesh);
  std::vector<float> positions(3 * mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::dvec3 unit = frame.toUnit(mesh.positions[v]);
    for (int k = 0; k < 3; ++k) positions[3 * v + k] = static_cast<float>(unit[k]);
  }
  std::vector<unsigned> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const auto& tri : mesh.triangles) indices.insert(indices.end(), tri.begin(), tri.end());
  std::vector<unsigned> simplified(indices.size());
  // target_error FLT_MAX: the triangle count is the only limit.
  const std::size_t count = meshopt_simplify(simplified.data(), indices.data(), indices.size(), positions.data(),
                                             mesh.positions.size(), 3 * sizeof(float), 3 * targetTriangles, FLT_MAX);
  simplified.resize(count);
  return compactMesh(mesh, simplified);
}

// McDecimaterT draws its candidate collapses from the C library's rand(): one at a time, from
// a fixed seed, so that the result is deterministic.
std::mutex randMutex;

Mesh simplifyWithOpenMesh(const Mesh& mesh, std::size_t targetTriangles) {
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
  using Quadric = OpenMesh::Decimater::ModQuadricT<OmMesh>;
  using NormalFlipping = OpenMesh::Decimater::ModNormalFlippingT<OmMesh>;
  // Two stages: the multiple-choice decimater (random candidates, no heap) takes large meshes
  // to four times the target about four times faster than the heap-ordered one, which then
  // makes the last, most visible collapses in priority order.
  if (om.n_faces() > 8 * target) {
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
  decimater.add(quadric);
  decimater.module(quadric).unset_max_err();  // the only priority module (PITFALLS.md)
  decimater.add(normalFlipping);
  if (!decimater.initialize()) fail(ErrorKind::Input, mesh.source, ": cannot initialise the decimater");
  decimater.decimate_to_faces(0, target);
  om.garbage_collection();
  Mesh result;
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
  return result;
}

}  // namespace

const char* simplifierName(Simplifier simplifier) {
  return simplifier == Simplifier::OpenMesh ? "openmesh" : "meshoptimizer";
}

Mesh simplifyMesh(const Mesh& mesh, std::size_t targetTriangles, Simplifier simplifier) {
  if (targetTriangles == 0 || mesh.triangles.size() <= targetTriangles) return mesh;
  return simplifier == Simplifier::OpenMesh ? simplifyWithOpenMesh(mesh, targetTriangles)
                                            : simplifyWithMeshOptimizer(mesh, targetTriangles);
}

}  // namespace aof
