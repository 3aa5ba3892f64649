// The mesh as the renderer shades it: each triangle corner's normal is the sum of the face
// normals around its vertex that lie within 45 degrees of the corner's own face (smooth
// surfaces stay smooth, a box's edges stay sharp), and the distinct (vertex, normal) pairs
// are its shading vertices, the points self-occlusion is baked at (self_occlusion.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/mesh.h>

namespace aof {

struct ShadingVertices {
  std::vector<glm::dvec3> positions, normals;  // per shading vertex; normals unit
  std::vector<std::uint32_t> cornerVertex;     // 3 per triangle: each corner's shading vertex
};

// Deterministic for a mesh: shading vertices in the order of the mesh vertices, a vertex's
// distinct normals in the order its corners first give them.
ShadingVertices shadingVertices(const Mesh& mesh);

}  // namespace aof
