#include "mesh/shading_vertices.h"
#include "util/parallel.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace aof {

ShadingVertices shadingVertices(const Mesh& mesh) {
  const std::size_t triangleCount = mesh.triangles.size(), vertexCount = mesh.positions.size();
  std::vector<glm::dvec3> faceNormals(triangleCount), unitNormals(triangleCount);  // area-weighted, unit
  std::vector<char> hasNormal(triangleCount);
  // The faces of each vertex, in face order: vertex v's are faces[first[v] .. first[v + 1]).
  std::vector<std::uint32_t> first(vertexCount + 1, 0), faces(3 * triangleCount);
  for (std::size_t f = 0; f < triangleCount; ++f) {
    const auto& t = mesh.triangles[f];
    faceNormals[f] =
        glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    const double length = glm::length(faceNormals[f]);
    hasNormal[f] = length > 0;
    unitNormals[f] = length > 0 ? faceNormals[f] / length : glm::dvec3(0, 1, 0);
    for (auto v : t) ++first[v + 1];
  }
  for (std::size_t v = 0; v < vertexCount; ++v) first[v + 1] += first[v];
  std::vector<std::uint32_t> filled(first.begin(), first.end() - 1);
  for (std::size_t f = 0; f < triangleCount; ++f)
    for (auto v : mesh.triangles[f]) faces[filled[v]++] = static_cast<std::uint32_t>(f);
  // A corner's normal: the area-weighted sum of its vertex's faces within the crease angle of
  // its own face.
  const double cosCrease = std::cos(glm::radians(45.0));
  std::vector<glm::dvec3> cornerNormals(3 * triangleCount);
  parallelFor(triangleCount, [&](std::size_t f) {
    const glm::dvec3 own = unitNormals[f];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.triangles[f][k];
      glm::dvec3 sum(0.0);
      for (std::uint32_t at = first[v]; at < first[v + 1]; ++at) {
        const std::uint32_t g = faces[at];
        if (hasNormal[g] && glm::dot(unitNormals[g], own) >= cosCrease) sum += faceNormals[g];
      }
      cornerNormals[3 * f + k] = glm::length(sum) > 0 ? glm::normalize(sum) : own;
    }
  });
  // Corners of one vertex with bitwise equal normals share a shading vertex; a vertex's
  // corners in corner order (its faces in face order).
  ShadingVertices out;
  out.cornerVertex.resize(3 * triangleCount);
  for (std::size_t v = 0; v < vertexCount; ++v) {
    const std::size_t firstOut = out.normals.size();
    for (std::uint32_t at = first[v]; at < first[v + 1]; ++at) {
      const std::uint32_t f = faces[at];
      // the corners of f at v (a degenerate face may hold v twice: each once, in order)
      if (at > first[v] && faces[at - 1] == f) continue;
      for (int k = 0; k < 3; ++k) {
        if (mesh.triangles[f][k] != v) continue;
        const std::uint32_t corner = static_cast<std::uint32_t>(3 * f + k);
        std::size_t found = firstOut;
        while (found < out.normals.size() && out.normals[found] != cornerNormals[corner]) ++found;
        if (found == out.normals.size()) {
          out.positions.push_back(mesh.positions[v]);
          out.normals.push_back(cornerNormals[corner]);
        }
        out.cornerVertex[corner] = static_cast<std::uint32_t>(found);
      }
    }
  }
  return out;
}

}  // namespace aof
