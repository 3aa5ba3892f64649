// Occluder meshes: a triangle soup in the mesh's own coordinates, read through OpenMesh
// (OBJ, PLY, STL, OFF) after validating the file, or generated (built-in primitives).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace aof {

struct Mesh {
  std::string source;  // file path or "builtin:..." spec, for messages
  std::vector<glm::dvec3> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// Reads a mesh file, or makes a built-in primitive when `source` starts with "builtin:".
// Throws aof::Error (Input) with a one-line message naming the file on any problem.
Mesh loadMesh(const std::string& source);

// Built-in primitives, in a unit-ish size around the origin:
//   builtin:sphere[:subdivisions=N]  icosphere of radius 1 (default N = 4: 5120 triangles)
//   builtin:torus[:major=R,minor=r,segments=N]
//   builtin:box[:x=X,y=Y,z=Z]        axis-aligned box centred on the origin
Mesh makeBuiltinMesh(const std::string& spec);
bool isBuiltinMesh(const std::string& source);

// True when every directed edge (a, b) occurs exactly once and (b, a) exactly once: a closed,
// consistently oriented surface. From any point outside its convex hull, every ray that hits
// such a surface crosses it both ways (the winding number is 0 at both ends), so the
// triangles of one facing alone cover everything the whole mesh covers.
bool isClosedOrientedSurface(const Mesh& mesh);

// The fraction of the mesh's distinct undirected edges that only one triangle uses.
double boundaryEdgeFraction(const Mesh& mesh);

// The axis-aligned box of the vertices (low > high, infinite, when there are none).
struct MeshBounds {
  glm::dvec3 low, high;
  glm::dvec3 centre() const { return 0.5 * (low + high); }
  glm::dvec3 size() const { return high - low; }
};
MeshBounds meshBounds(const Mesh& mesh);

// A content hash of the triangles (positions and indices as read), for field provenance.
std::uint64_t meshHash(const Mesh& mesh);

}  // namespace aof
