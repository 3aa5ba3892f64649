// Occluder simplification: the target is met, topology and frame are kept, non-manifold
// faces survive.
#include <aof/field_frame.h>
#include <aof/simplify.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace aof {
namespace {

// Both decimaters (meshoptimizer, the default, and OpenMesh's).
class Simplify : public ::testing::TestWithParam<Simplifier> {};

TEST_P(Simplify, MeetsTheTargetAndKeepsAClosedSurfaceClosed) {
  const Mesh sphere = loadMesh("builtin:sphere");
  const Mesh simplified = simplifyMesh(sphere, 500, GetParam());
  EXPECT_LE(simplified.triangles.size(), 500u);
  EXPECT_GE(simplified.triangles.size(), 400u);
  EXPECT_TRUE(isClosedOrientedSurface(simplified));
  // Collapses keep vertices on the sphere's quadrics: the frame hardly moves.
  const FieldFrame before = computeFieldFrame(sphere), after = computeFieldFrame(simplified);
  EXPECT_NEAR(after.boundingRadius, before.boundingRadius, 0.02);
  EXPECT_EQ(simplifyMesh(sphere, 0, GetParam()).triangles.size(), sphere.triangles.size());
  EXPECT_EQ(simplifyMesh(sphere, 100000, GetParam()).triangles.size(), sphere.triangles.size());
  // Deterministic: the same input gives the same mesh (OpenMesh's first stage draws from rand()).
  const Mesh again = simplifyMesh(sphere, 500, GetParam());
  EXPECT_EQ(again.triangles, simplified.triangles);
  EXPECT_EQ(again.positions, simplified.positions);
}

// A mesh 1e6 units from its origin and 1e-3 across keeps its shape (meshoptimizer works in
// float: the positions are handed to it relative to their bounding box).
TEST_P(Simplify, FarFromTheOriginAndTiny) {
  Mesh sphere = loadMesh("builtin:sphere");
  for (auto& p : sphere.positions) p = 1e-3 * p + glm::dvec3(1e6, -1e6, 3e5);
  const Mesh simplified = simplifyMesh(sphere, 500, GetParam());
  EXPECT_LE(simplified.triangles.size(), 500u);
  EXPECT_TRUE(isClosedOrientedSurface(simplified));
  for (const auto& p : simplified.positions)
    EXPECT_NEAR(glm::length(p - glm::dvec3(1e6, -1e6, 3e5)), 1e-3, 2e-5);
}

TEST_P(Simplify, SharedMeshesIncludingNonManifoldOnes) {
  for (const char* name : {"stanford-bunny.obj", "beetle.obj", "teapot.obj"}) {
    const Mesh mesh = loadMesh(test::sharedMesh(name));
    const Mesh simplified = simplifyMesh(mesh, 1000, GetParam());
    EXPECT_LE(simplified.triangles.size(), 1000u + mesh.triangles.size() / 10) << name;  // + faces kept as they were
    EXPECT_LT(simplified.triangles.size(), mesh.triangles.size()) << name;
    for (const auto& tri : simplified.triangles)
      for (auto v : tri) ASSERT_LT(v, simplified.positions.size()) << name;
    for (const auto& p : simplified.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z)) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Decimaters, Simplify, ::testing::Values(Simplifier::MeshOptimizer, Simplifier::OpenMesh),
                         [](const auto& info) { return std::string(simplifierName(info.param)); });

}  // namespace
}  // namespace aof
