#include <aof/error.h>
#include <aof/simplify.h>

#include "openmesh_mesh.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

namespace aof {

Mesh simplifyMesh(const Mesh& mesh, std::size_t targetTriangles) {
  if (targetTriangles == 0 || mesh.triangles.size() <= targetTriangles) return mesh;
  OmMesh om;
  std::vector<OmMesh::VertexHandle> vertices;
  vertices.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) vertices.push_back(om.add_vertex(OmMesh::Point(p.x, p.y, p.z)));
  Mesh kept;  // faces the half-edge structure rejects (non-manifold, degenerate)
  for (const auto& tri : mesh.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] ||
        !om.add_face(vertices[tri[0]], vertices[tri[1]], vertices[tri[2]]).is_valid())
      kept.triangles.push_back(tri);
  }
  om.request_face_normals();  // the normal-flipping module needs them
  om.update_face_normals();
  OpenMesh::Decimater::DecimaterT<OmMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OmMesh>::Handle normalFlipping;
  decimater.add(quadric);
  decimater.module(quadric).unset_max_err();  // the only priority module (PITFALLS.md)
  decimater.add(normalFlipping);
  if (!decimater.initialize()) fail(ErrorKind::Input, mesh.source, ": cannot initialise the decimater");
  const std::size_t target = targetTriangles > kept.triangles.size() ? targetTriangles - kept.triangles.size() : 1;
  decimater.decimate_to_faces(0, target);
  om.garbage_collection();
  Mesh result;
  result.source = mesh.source;
  for (const auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    result.positions.push_back({p[0], p[1], p[2]});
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

}  // namespace aof
