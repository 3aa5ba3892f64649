// Occluder simplification: the target is met, topology and frame are kept, non-manifold
// faces survive.
#include <aof/field_frame.h>
#include <aof/simplify.h>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace aof {
namespace {

TEST(Simplify, MeetsTheTargetAndKeepsAClosedSurfaceClosed) {
  const Mesh sphere = loadMesh("builtin:sphere");
  const Mesh simplified = simplifyMesh(sphere, 500);
  EXPECT_LE(simplified.triangles.size(), 500u);
  EXPECT_GE(simplified.triangles.size(), 400u);
  EXPECT_TRUE(isClosedOrientedSurface(simplified));
  // Collapses keep vertices on the sphere's quadrics: the frame hardly moves.
  const FieldFrame before = computeFieldFrame(sphere), after = computeFieldFrame(simplified);
  EXPECT_NEAR(after.boundingRadius, before.boundingRadius, 0.02);
  EXPECT_EQ(simplifyMesh(sphere, 0).triangles.size(), sphere.triangles.size());
  EXPECT_EQ(simplifyMesh(sphere, 100000).triangles.size(), sphere.triangles.size());
}

TEST(Simplify, SharedMeshesIncludingNonManifoldOnes) {
  for (const char* name : {"stanford-bunny.obj", "beetle.obj", "teapot.obj"}) {
    const Mesh mesh = loadMesh(test::sharedMesh(name));
    const Mesh simplified = simplifyMesh(mesh, 1000);
    EXPECT_LE(simplified.triangles.size(), 1000u + mesh.triangles.size() / 10) << name;  // + faces kept as they were
    EXPECT_LT(simplified.triangles.size(), mesh.triangles.size()) << name;
    for (const auto& tri : simplified.triangles)
      for (auto v : tri) ASSERT_LT(v, simplified.positions.size()) << name;
    for (const auto& p : simplified.positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z)) << name;
  }
}

}  // namespace
}  // namespace aof
