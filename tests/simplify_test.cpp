// Occluder simplification: the target is met, topology and frame are kept, non-manifold
// faces survive.
#include <aof/batch.h>
#include <aof/accuracy.h>
#include <aof/field_frame.h>
#include <aof/receiver_sets.h>
#include "mesh/simplify.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

// The distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double pointTriangleDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const double denominator = 1.0 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denominator) + ac * (vc * denominator)));
}

// The largest distance from the original's vertices to the simplified surface (one-sided
// Hausdorff distance at the vertices), by brute force.
double vertexDeviation(const Mesh& original, const Mesh& simplified) {
  double largest = 0.0;
  for (const auto& p : original.positions) {
    double nearest = INFINITY;
    for (const auto& t : simplified.triangles)
      nearest = std::min(nearest, pointTriangleDistance(p, simplified.positions[t[0]], simplified.positions[t[1]],
                                                        simplified.positions[t[2]]));
    largest = std::max(largest, nearest);
  }
  return largest;
}

// --simplify auto: collapses stop where the surface would move more than half a depth-cube
// texel at the silhouette distance of the nearest samples. Checked independently: the
// original's vertices lie within that of the simplified surface (brute-force distances).
TEST_P(Simplify, ToWhatTheDepthCubeResolves) {
  BakeParameters sampling;
  sampling.simplifyTriangles = kSimplifyToResolution;
  sampling.simplifier = GetParam();
  sampling.coverageFaceSize = 24;  // a bound the spot halves at least
  EXPECT_NEAR(resolvableDeviation(sampling), std::sqrt(2 * 0.02 + 0.02 * 0.02) / 24, 1e-7);
  const Mesh spot = loadMesh(test::sharedMesh("spot.obj"));
  const double radius = computeFieldFrame(spot).boundingRadius;
  const double bound = resolvableDeviation(sampling) * radius;
  const Simplification result = simplifyForBake(spot, sampling, radius);
  EXPECT_LT(result.mesh.triangles.size(), spot.triangles.size() / 2);
  EXPECT_EQ(result.inputTriangles, spot.triangles.size());
  EXPECT_GT(result.deviation, 0.0);
  EXPECT_LE(result.deviation, bound * 1.0001);
  const double measured = vertexDeviation(spot, result.mesh);
  std::printf("%s: %zu -> %zu triangles, reported deviation %.5f, measured by brute force %.5f, bound %.5f (bounding radii)\n",
              simplifierName(GetParam()), spot.triangles.size(), result.mesh.triangles.size(),
              result.deviation / radius, measured / radius, bound / radius);
  EXPECT_LE(measured, bound) << "an original vertex is farther from the simplified surface than the depth cube resolves";
  if (GetParam() == Simplifier::MeshOptimizer) {
    // meshoptimizer's error estimate is not a bound: its first pass, aimed at the bound,
    // leaves vertices beyond it, and a later pass with a tighter aim meets it.
    std::printf("meshoptimizer: %d passes, the first left vertices %.5f away (%.2fx the bound)\n", result.passes,
                result.firstPassDeviation / radius, result.firstPassDeviation / bound);
    EXPECT_GT(result.passes, 1);
    EXPECT_GT(result.firstPassDeviation, bound);
  }
  // A coarser depth cube resolves less: fewer triangles; a finer one more.
  std::size_t previous = 0;
  for (std::uint32_t cube : {48u, 24u, 12u}) {
    sampling.coverageFaceSize = cube;
    const std::size_t triangles = simplifyForBake(spot, sampling, radius).mesh.triangles.size();
    if (previous) {
      EXPECT_LT(triangles, previous) << "depth cube " << cube;
    }
    previous = triangles;
  }
}

INSTANTIATE_TEST_SUITE_P(Decimaters, Simplify, ::testing::Values(Simplifier::MeshOptimizer, Simplifier::OpenMesh),
                         [](const auto& info) { return std::string(simplifierName(info.param)); });

// What simplification does to A, by ray tracing both meshes with the same rays: exactly 0
// for the mesh itself (the rays cancel, no Monte Carlo noise), small at the resolvable
// deviation, larger for a mesh cut to 40 triangles.
// A mesh edge collapses cannot thin (one 30000-corner polygon, read as a fan of slivers:
// meshoptimizer stopped at 2919 triangles against 500, issue 15) still reaches the target,
// through meshoptimizer's topology-free simplifier.
TEST(Simplify, FanOfAHugePolygonReachesTheTarget) {
  test::TempDir dir;
  std::string obj, face = "f";
  char line[96];
  for (int i = 0; i < 30000; ++i) {
    std::snprintf(line, sizeof line, "v %.9f 0 %.9f\n", std::cos(6.283185307179586 * i / 30000),
                  std::sin(6.283185307179586 * i / 30000));
    obj += line;
    face += " " + std::to_string(i + 1);
  }
  test::writeText(dir.path("fan.obj"), obj + face + "\n");
  const Mesh mesh = loadMesh(dir.path("fan.obj"));
  ASSERT_EQ(mesh.triangles.size(), 29998u);
  const Simplification simplified = simplifyMesh(mesh, 500, 0.0, Simplifier::MeshOptimizer);
  EXPECT_LE(simplified.mesh.triangles.size(), 1000u);
  EXPECT_GT(simplified.mesh.triangles.size(), 100u);
  EXPECT_LT(simplified.deviation, 0.01 * computeFieldFrame(mesh).boundingRadius);
}

TEST(SimplificationEffect, CommonRaysCancelAndTheEffectGrowsWithTheDeviation) {
  const Mesh spot = loadMesh(test::sharedMesh("spot.obj"));
  EXPECT_EQ(estimateSimplificationError(spot, spot).mae, 0.0);
  EXPECT_GT(estimateSimplificationError(spot, spot).count, 50u) << "receivers near the occluder";
  BakeParameters sampling;
  sampling.simplifyTriangles = kSimplifyToResolution;
  const Mesh resolvable = simplifyForBake(spot, sampling, computeFieldFrame(spot).boundingRadius).mesh;
  const ErrorStats small = estimateSimplificationError(spot, resolvable);
  const ErrorStats large = estimateSimplificationError(spot, simplifyMesh(spot, 40));
  std::printf("A change near spot: resolvable %.4f, 40 triangles %.4f (mean A %.3f)\n", small.mae, large.mae,
              small.meanReference);
  EXPECT_GT(small.mae, 0.0);
  EXPECT_LT(small.mae, 0.01);
  EXPECT_GT(large.mae, 3 * small.mae);
}

}  // namespace
}  // namespace aof
