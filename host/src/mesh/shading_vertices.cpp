#include "mesh/shading_vertices.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace aof {

ShadingVertices shadingVertices(const Mesh& mesh) {
  const std::size_t triangleCount = mesh.triangles.size();
  std::vector<glm::dvec3> faceNormals(triangleCount);  // area-weighted
  std::vector<std::vector<std::uint32_t>> facesOfVertex(mesh.positions.size());
  for (std::size_t f = 0; f < triangleCount; ++f) {
    const auto& t = mesh.triangles[f];
    faceNormals[f] =
        glm::cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (auto v : t) facesOfVertex[v].push_back(static_cast<std::uint32_t>(f));
  }
  const double cosCrease = std::cos(glm::radians(45.0));
  std::vector<glm::dvec3> cornerNormals(3 * triangleCount);
  for (std::size_t f = 0; f < triangleCount; ++f) {
    const double length = glm::length(faceNormals[f]);
    const glm::dvec3 own = length > 0 ? faceNormals[f] / length : glm::dvec3(0, 1, 0);
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 sum(0.0);
      for (auto g : facesOfVertex[mesh.triangles[f][k]]) {
        const double gl = glm::length(faceNormals[g]);
        if (gl > 0 && glm::dot(faceNormals[g] / gl, own) >= cosCrease) sum += faceNormals[g];
      }
      cornerNormals[3 * f + k] = glm::length(sum) > 0 ? glm::normalize(sum) : own;
    }
  }
  // Corners of one vertex with bitwise equal normals share a shading vertex.
  std::vector<std::vector<std::uint32_t>> cornersOfVertex(mesh.positions.size());
  for (std::size_t f = 0; f < triangleCount; ++f)
    for (int k = 0; k < 3; ++k) cornersOfVertex[mesh.triangles[f][k]].push_back(static_cast<std::uint32_t>(3 * f + k));
  ShadingVertices out;
  out.cornerVertex.resize(3 * triangleCount);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const std::size_t first = out.normals.size();
    for (std::uint32_t corner : cornersOfVertex[v]) {
      std::size_t found = first;
      while (found < out.normals.size() && out.normals[found] != cornerNormals[corner]) ++found;
      if (found == out.normals.size()) {
        out.positions.push_back(mesh.positions[v]);
        out.normals.push_back(cornerNormals[corner]);
      }
      out.cornerVertex[corner] = static_cast<std::uint32_t>(found);
    }
  }
  return out;
}

}  // namespace aof
