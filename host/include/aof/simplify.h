// Occluder simplification before baking: the depth cubes cannot resolve triangles much
// smaller than a texel, and the bake's cost is linear in triangles.
#pragma once

#include <cstddef>

#include <aof/field.h>
#include <aof/mesh.h>

namespace aof {

// Decimates to at most `targetTriangles` (no-op when the mesh is already that small) with
// quadric edge collapses. MeshOptimizer (meshopt_simplify) is the fast default; OpenMesh's
// Decimater keeps faces its half-edge structure rejects (non-manifold) as they are. Both are
// deterministic. Either may stop short of the target where collapses would break topology.
Mesh simplifyMesh(const Mesh& mesh, std::size_t targetTriangles, Simplifier simplifier = Simplifier::MeshOptimizer);

const char* simplifierName(Simplifier simplifier);

}  // namespace aof
