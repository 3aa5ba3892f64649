// Occluder simplification before baking (OpenMesh's quadric decimater): the depth cubes
// cannot resolve triangles much smaller than a texel, and the bake's cost is linear in
// triangles.
#pragma once

#include <cstddef>

#include <aof/mesh.h>

namespace aof {

// Decimates to at most `targetTriangles` (no-op when the mesh is already that small).
// Faces OpenMesh cannot hold (non-manifold) are kept as they are.
Mesh simplifyMesh(const Mesh& mesh, std::size_t targetTriangles);

}  // namespace aof
