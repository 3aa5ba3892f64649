// Self-occlusion (issue 18): the kernel's hemisphere coverage against the double-precision
// reference, closed forms (a bowl's bottom, inside a closed sphere, the foot of a wall),
// ray-traced ground truth on shared meshes, the .aofself file, and the GL runtime's complete
// AO against a ray-traced render.
#include <aof/bake.h>
#include <aof/cube_map.h>
#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_frame.h>
#include <aof/ground_truth.h>
#include "util/parallel.h"
#include <aof/scene.h>
#include <aof/self_io.h>
#include <aof/self_occlusion.h>
#include <aof/scene_ground_truth.h>
#include <aof/prepared_scene.h>
#include "bake/occluder_clusters.h"
#include "mesh/shading_vertices.h"
#include <aof_gl/renderer.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

// test::hemisphericalBowl turned to open up (+y): y and z swapped, a mirror, so that its faces
// look inside (the side the bottom's normal points to: up).
Mesh bowl() {
  Mesh mesh = test::hemisphericalBowl(32, 96);
  for (glm::dvec3& p : mesh.positions) std::swap(p.y, p.z);
  return mesh;
}

// Appends `part` (its own vertices) to `mesh`.
void append(Mesh& mesh, const Mesh& part) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), part.positions.begin(), part.positions.end());
  for (const auto& t : part.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

// A quad a, b, c, d (counter-clockwise seen from the side its normal points to) in n x n cells.
Mesh quad(glm::dvec3 a, glm::dvec3 b, glm::dvec3 d, int n) {
  Mesh mesh;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) mesh.positions.push_back(a + (b - a) * (double(i) / n) + (d - a) * (double(j) / n));
  auto at = [&](int i, int j) { return std::uint32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

// The shading vertex nearest `where`.
std::size_t nearestVertex(const ShadingVertices& vertices, const glm::dvec3& where) {
  std::size_t best = 0;
  for (std::size_t v = 1; v < vertices.positions.size(); ++v)
    if (glm::length(vertices.positions[v] - where) < glm::length(vertices.positions[best] - where)) best = v;
  return best;
}

// Hemisphere probes at every step-th shading vertex of a mesh, in its field frame: just above
// the surface, or (every third vertex) 0.01 bounding radii inside it, with the vertex's normal
// or (odd vertices) a random one.
struct HemisphereProbes {
  std::vector<double> points, normals;  // 4 and 3 doubles per probe
  std::vector<std::size_t> vertex;      // the shading vertex each is at
};

HemisphereProbes hemisphereProbes(const Mesh& mesh, const FieldFrame& frame, std::size_t step, unsigned seed) {
  const ShadingVertices vertices = shadingVertices(mesh);
  std::mt19937 random(seed);
  std::normal_distribution<double> gaussian;
  HemisphereProbes probes;
  for (std::size_t v = 0; v < vertices.positions.size(); v += step) {
    const glm::dvec3 n = v % 2 == 1 ? glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)))
                                    : vertices.normals[v];
    const glm::dvec3 p = frame.toField(vertices.positions[v]) + (v % 3 == 0 ? -0.01 : 1e-4) * vertices.normals[v];
    probes.points.insert(probes.points.end(), {p.x, p.y, p.z, 0.0});
    probes.normals.insert(probes.normals.end(), {n.x, n.y, n.z});
    probes.vertex.push_back(v);
  }
  return probes;
}

// Both ways of computing the hemisphere's coverage count the same texel centres, but for
// those within rounding of an edge; here on the whole mesh (no levels), from points just above
// the surface and from points inside it, with their shading normals and random ones.
TEST(SelfOcclusion, KernelAgreesWithTheReferenceOnTheHemisphere) {
  const Mesh mesh = loadMesh(test::sharedMesh("spot.obj"));
  const FieldFrame frame = computeFieldFrame(mesh);
  const CubeTexelTable table = makeCubeTexelTable(16);
  auto reference = makeReferenceBackend();
  test::openCl().setOccluder(fieldOccluder(mesh, frame), table);
  reference->setOccluder(fieldOccluder(mesh, frame), table);
  const HemisphereProbes probes = hemisphereProbes(mesh, frame, 11, 5);
  const std::vector<double>& points = probes.points;
  const std::vector<double>& normals = probes.normals;
  std::vector<double> got, expected;
  test::openCl().computeHemisphereCoverage(points, normals, got, {});
  reference->computeHemisphereCoverage(points, normals, expected, {});
  const std::size_t count = points.size() / 4;
  std::size_t differing = 0;
  double meanA = 0, maxDifference = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 n(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    const double a = selfOcclusionFromCoverage(&got[4 * i], n), b = selfOcclusionFromCoverage(&expected[4 * i], n);
    meanA += b / count;
    maxDifference = std::max(maxDifference, std::fabs(a - b));
    differing += std::fabs(got[4 * i] - expected[4 * i]) > 1e-4;
  }
  std::printf("%zu points, mean A %.3f, %zu with Omega differing by > 1e-4 sr, largest |A difference| %.2g\n", count,
              meanA, differing, maxDifference);
  EXPECT_GT(meanA, 0.1) << "points inside the mesh see it over their whole hemisphere";
  EXPECT_LE(differing, count / 100);
  EXPECT_LT(maxDifference, 0.01);
}

// The Embree peer (`--sampler embree`) and the kernel on fandisk, every vertex on its own: at
// its concave creases the point lies in the plane of the crease's other face, which a ray from
// t = 0 met at once (96 of 7196 vertices read half a hemisphere more than the kernel, A = 1);
// the peer's rays start 1e-6 bounding radii out, as the ground truth's: 16 differ by more than
// 0.05 now.
TEST(SelfOcclusion, EmbreePeerAgreesAtConcaveCreases) {
  const Mesh mesh = loadMesh(test::sharedMesh("fandisk.obj"));
  SelfOcclusionSettings settings;
  settings.nearRadius = 0.0;
  auto embree = makeEmbreeBackend(16);
  const SelfOcclusion kernel = bakeSelfOcclusion(mesh, settings, test::openCl());
  const SelfOcclusion peer = bakeSelfOcclusion(mesh, settings, *embree);
  ASSERT_EQ(kernel.occlusion.size(), peer.occlusion.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < kernel.occlusion.size(); ++i) differing += std::fabs(peer.occlusion[i] - kernel.occlusion[i]) > 0.05;
  std::printf("%zu of %zu vertices differ by more than 0.05\n", differing, kernel.occlusion.size());
  EXPECT_LE(differing, kernel.occlusion.size() / 200);
}

// Cells whose members are one point twice, with one normal: the cell's far pass sees from
// where its vertices are, so the two passes together must cover exactly what one point's
// whole pass covers (the same texel centres: Omega bit for bit) if every cluster is in one
// of them, the cell masks reach their vertices, and the far pass's culls keep what a vertex
// sees. With the clusters' twins the far part is simplified: within their deviation.
TEST(SelfOcclusion, SharedFarFieldOfCoincidentPointsIsTheWholePass) {
  const Mesh mesh = loadMesh(test::sharedMesh("spot.obj"));
  const FieldFrame frame = computeFieldFrame(mesh);
  const CubeTexelTable table = makeCubeTexelTable(16);
  const HemisphereProbes probes = hemisphereProbes(mesh, frame, 5, 7);
  std::vector<double> points, normals;
  HemisphereCells cells;
  cells.nearRadius = 0.15;
  for (std::size_t k = 0; k < probes.vertex.size(); ++k) {
    const double* p = &probes.points[4 * k];
    const double* n = &probes.normals[3 * k];
    const bool alone = probes.vertex[k] % 7 == 0;  // in no cell: the whole pass in the same launch
    const auto cell = static_cast<std::uint32_t>(cells.spread.size());
    for (int copy = 0; copy < 2; ++copy) {
      points.insert(points.end(), p, p + 4);
      normals.insert(normals.end(), n, n + 3);
      cells.pointCell.push_back(alone ? HemisphereCells::kNoCell : cell);
    }
    if (alone) continue;
    cells.centres.insert(cells.centres.end(), p, p + 3);
    cells.normals.insert(cells.normals.end(), n, n + 3);
    cells.spread.push_back(1e-6);
    cells.reach.push_back(1e-6);
  }
  const std::size_t count = points.size() / 4;
  std::vector<double> whole, shared;
  test::openCl().setOccluder(fieldOccluder(mesh, frame), table);
  test::openCl().computeHemisphereCoverage(points, normals, whole, {});
  test::openCl().computeSharedHemisphereCoverage(points, normals, cells, shared, {});
  std::size_t differing = 0;
  double meanA = 0;
  for (std::size_t i = 0; i < count; ++i) {
    differing += shared[4 * i] != whole[4 * i];
    meanA += selfOcclusionFromCoverage(&whole[4 * i], {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]}) / count;
  }
  std::printf("%zu points in %zu cells, mean A %.3f: %zu with Omega differing\n", count, cells.spread.size(), meanA,
              differing);
  EXPECT_GT(meanA, 0.1);
  EXPECT_EQ(differing, 0u);
  // The twins: the far clusters simplified within 0.01 bounding radii (spot's 5856 triangles
  // to 3216; at 0.002 they lose 12% and no texel centre changes).
  OccluderGeometry withTwins = fieldOccluder(mesh, frame);
  withTwins.twinDeviation = 0.01;
  test::openCl().setOccluder(withTwins, table);
  test::openCl().computeSharedHemisphereCoverage(points, normals, cells, shared, {});
  double largest = 0, mean = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec3 n(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
    const double difference = std::fabs(selfOcclusionFromCoverage(&shared[4 * i], n) - selfOcclusionFromCoverage(&whole[4 * i], n));
    largest = std::max(largest, difference);
    mean += difference / count;
  }
  std::printf("with twins: |A difference| mean %.2g, largest %.2g\n", mean, largest);
  EXPECT_LT(mean, 0.001);
  EXPECT_LT(largest, 0.02);
}

// A corner of a cluster's soup (kernels/coverage.cl's blocks of AOF_SOUP_BLOCK).
glm::dvec3 soupCorner(const OccluderClusters& clusters, const AofCluster& cluster, std::uint32_t t, int k) {
  const float* block = clusters.soup.data() + cluster.soupOffset + (t / AOF_SOUP_BLOCK) * 9 * AOF_SOUP_BLOCK +
                       t % AOF_SOUP_BLOCK;
  return {block[(3 * k) * AOF_SOUP_BLOCK], block[(3 * k + 1) * AOF_SOUP_BLOCK], block[(3 * k + 2) * AOF_SOUP_BLOCK]};
}

// The far passes' twins: one per cluster, fewer triangles, inside the cluster's sphere (the
// near/far split tests the cluster's), within the deviation asked, and, their borders locked,
// still a closed surface together: no edge in one triangle only (two clusters' twins may both
// span the corner where they meet: an edge in four).
TEST(SelfOcclusion, TwinsAreSimplifiedClosedAndInsideTheirClusters) {
  const Mesh mesh = makeBuiltinMesh("builtin:sphere:subdivisions=5");
  OccluderGeometry occluder = fieldOccluder(mesh, computeFieldFrame(mesh));
  occluder.twinDeviation = 0.004;
  const OccluderClusters clusters = buildOccluderClusters(occluder);
  ASSERT_EQ(clusters.twins.size(), clusters.clusters.size());
  std::size_t triangles = 0, twinTriangles = 0;
  std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> edges;
  double outside = 0;
  for (std::size_t c = 0; c < clusters.clusters.size(); ++c) {
    const AofCluster &own = clusters.clusters[c], &twin = clusters.twins[c];
    EXPECT_EQ(twin.centreX, own.centreX);
    EXPECT_EQ(twin.radius, own.radius);
    triangles += own.triangleCount;
    twinTriangles += twin.triangleCount;
    for (std::uint32_t t = 0; t < twin.triangleCount; ++t)
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 a = soupCorner(clusters, twin, t, k), b = soupCorner(clusters, twin, t, (k + 1) % 3);
        outside = std::max(outside, glm::length(a - glm::dvec3(own.centreX, own.centreY, own.centreZ)) - own.radius);
        std::array<float, 3> from{float(a.x), float(a.y), float(a.z)}, to{float(b.x), float(b.y), float(b.z)};
        ++edges[std::minmax(from, to)];
      }
  }
  std::size_t open = 0;
  for (const auto& edge : edges) open += edge.second < 2;  // a crack: an edge of one triangle
  std::printf("%zu clusters: %zu -> %zu triangles, deviation %.4f; %zu edges in one triangle only\n",
              clusters.clusters.size(), triangles, twinTriangles, clusters.twinDeviation, open);
  EXPECT_LT(twinTriangles, 0.7 * triangles);
  EXPECT_GT(clusters.twinDeviation, 0.0);
  EXPECT_LE(clusters.twinDeviation, occluder.twinDeviation);
  EXPECT_LE(outside, 0.0);
  EXPECT_EQ(open, 0u);
}

// From the bottom of a hemispherical bowl, facing up, the sky is a cone of 45 degrees around
// the normal: A = 1 - sin^2(45) = 1/2.
TEST(SelfOcclusion, BowlBottomSeesA45DegreeCone) {
  const Mesh mesh = bowl();
  const ShadingVertices vertices = shadingVertices(mesh);
  const std::size_t bottom = nearestVertex(vertices, {0, -1, 0});
  ASSERT_GT(vertices.normals[bottom].y, 0.999) << "the bowl's faces look inside";
  const SelfOcclusion self = bakeSelfOcclusion(mesh, SelfOcclusionSettings{}, test::openCl());
  ASSERT_EQ(self.occlusion.size(), vertices.positions.size());
  EXPECT_NEAR(self.occlusion[bottom], 0.5, 0.01);
  // An open surface is seen from both sides: under the bowl, facing down, nothing occludes.
  ASSERT_EQ(self.backOcclusion.size(), self.occlusion.size());
  EXPECT_LT(self.backOcclusion[bottom], 0.001);
  // ... and the file keeps both sides.
  test::TempDir dir;
  writeSelfOcclusion(dir.path("bowl.aofself"), self);
  const SelfOcclusion read = readSelfOcclusion(dir.path("bowl.aofself"));
  ASSERT_EQ(read.backOcclusion.size(), self.backOcclusion.size());
  EXPECT_NEAR(read.occlusion[bottom], self.occlusion[bottom], 1e-4);
  EXPECT_NEAR(read.backOcclusion[bottom], self.backOcclusion[bottom], 1e-4);
}

// A point inside a closed surface is occluded whichever way it faces: a small box inside a
// closed sphere, one mesh.
TEST(SelfOcclusion, InsideAClosedSphereIsOne) {
  Mesh mesh = makeBuiltinMesh("builtin:sphere");
  append(mesh, makeBuiltinMesh("builtin:box:x=0.2,y=0.2,z=0.2"));
  const ShadingVertices vertices = shadingVertices(mesh);
  const SelfOcclusion self = bakeSelfOcclusion(mesh, SelfOcclusionSettings{}, test::openCl());
  std::size_t inside = 0;
  double outsideMax = 0.0;
  for (std::size_t v = 0; v < vertices.positions.size(); ++v) {
    if (glm::length(vertices.positions[v]) < 0.5) {
      EXPECT_NEAR(self.occlusion[v], 1.0, 5e-3) << v;
      ++inside;
    } else {
      outsideMax = std::max(outsideMax, double(self.occlusion[v]));  // a convex surface: nothing
    }
  }
  EXPECT_EQ(inside, 24u) << "the box's corners, three normals each";
  EXPECT_LT(outsideMax, 0.01);
}

// On a floor at the foot of a tall wide wall, facing up, the wall fills half the hemisphere:
// A tends to 1/2. The exact value for this finite wall is integrated here independently
// (cosine-weighted directions through its rectangle).
TEST(SelfOcclusion, FootOfATallWideWallTendsToOneHalf) {
  const double wallX = 0.004, height = 2.0, halfWidth = 2.0;
  Mesh mesh = quad({-1, 0, -1}, {-1, 0, 1}, {1, 0, -1}, 8);  // the floor, facing up
  append(mesh, quad({wallX, 0, halfWidth}, {wallX, 0, -halfWidth}, {wallX, height, halfWidth}, 8));  // facing -x
  const FieldFrame frame = computeFieldFrame(mesh);
  const ShadingVertices vertices = shadingVertices(mesh);
  const std::size_t foot = nearestVertex(vertices, {0, 0, 0});
  ASSERT_GT(vertices.normals[foot].y, 0.999);
  const SelfOcclusion self = bakeSelfOcclusion(mesh, frame, SelfOcclusionSettings{}, test::openCl());
  // The same point the bake uses, and 1000 x 1000 stratified cosine-weighted directions.
  const double y = SelfOcclusionSettings().offset * frame.boundingRadius;
  const int side = 1000;
  double hits = 0;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const double u1 = (i + 0.5) / side, u2 = (j + 0.5) / side, radial = std::sqrt(u1), phi = 2 * kPi * u2;
      const glm::dvec3 d(radial * std::cos(phi), std::sqrt(1 - u1), radial * std::sin(phi));
      if (d.x <= 0) continue;
      const double t = wallX / d.x, hitY = y + t * d.y, hitZ = t * d.z;
      hits += hitY <= height && std::fabs(hitZ) <= halfWidth;
    }
  const double exact = hits / (double(side) * side);
  std::printf("foot of the wall: A %.4f, exact for this wall %.4f\n", self.occlusion[foot], exact);
  EXPECT_GT(exact, 0.45) << "the wall is tall and wide against its distance";
  EXPECT_LT(exact, 0.5);
  EXPECT_NEAR(self.occlusion[foot], exact, 0.01);
}

struct VertexError {
  double mae = 0, p95 = 0, bias = 0, meanA = 0;
};

VertexError errorAgainstTruth(const Mesh& mesh, const SelfOcclusion& self, std::size_t step, int rays) {
  const FieldFrame frame = computeFieldFrame(mesh);
  const ShadingVertices vertices = shadingVertices(mesh);
  const RayTracedOccluder truth(mesh);
  std::vector<std::size_t> chosen;
  for (std::size_t v = 0; v < vertices.positions.size(); v += step) chosen.push_back(v);
  std::vector<double> errors(chosen.size()), trueA(chosen.size());
  parallelFor(chosen.size(), [&](std::size_t k) {
    const std::size_t v = chosen[k];
    const glm::dvec3 point = vertices.positions[v] + self.offset * frame.boundingRadius * vertices.normals[v];
    trueA[k] = truth.ambientOcclusion(point, vertices.normals[v], rays, 1000003ull * v + 17);
    errors[k] = self.occlusion[v] - trueA[k];
  });
  VertexError out;
  for (std::size_t k = 0; k < errors.size(); ++k) {
    out.mae += std::fabs(errors[k]) / errors.size();
    out.bias += errors[k] / errors.size();
    out.meanA += trueA[k] / errors.size();
  }
  for (double& e : errors) e = std::fabs(e);
  std::sort(errors.begin(), errors.end());
  out.p95 = errors[errors.size() * 95 / 100];
  return out;
}

// Per-vertex self-occlusion against ray-traced truth (4096 stratified cosine rays from the
// same points, the full mesh). Bounds are 1.3x what this measured (bench/self_occlusion.sh
// gives every shared mesh; docs/ACCURACY.md). fandisk's concave creases put the point in the
// plane of the crease's other face, which the kernel must see edge-on; rocker-arm's far field
// is shared per cell (docs/BAKE.md).
TEST(SelfOcclusion, AgreesWithRayTracedTruthOnSharedMeshes) {
  struct Case {
    const char* mesh;
    double nearRadius;
    bool shared;  // what the default decides: the cells of spot, suzanne and fandisk hold too few vertices
    std::size_t step;
    double mae, p95;
  };
  for (const Case& c : {Case{"spot.obj", 0.2, false, 3, 0.0012, 0.0037}, Case{"suzanne.obj", 0.2, false, 3, 0.0012, 0.0037},
                        Case{"fandisk.obj", 0.0, false, 3, 0.0015, 0.0040},
                        Case{"rocker-arm.obj", 0.2, true, 6, 0.0026, 0.0116}}) {
    const Mesh mesh = loadMesh(test::sharedMesh(c.mesh));
    SelfOcclusionSettings settings;
    settings.nearRadius = c.nearRadius;
    const SelfOcclusion self = bakeSelfOcclusion(mesh, settings, test::openCl());
    EXPECT_EQ(self.sharedFarField, c.shared) << c.mesh;
    const VertexError error = errorAgainstTruth(mesh, self, c.step, 4096);
    std::printf("%s, near radius %.2f: MAE %.4f, p95 %.4f, bias %+.4f, mean A %.3f\n", c.mesh, c.nearRadius, error.mae,
                error.p95, error.bias, error.meanA);
    EXPECT_GT(error.meanA, 0.05) << c.mesh;
    EXPECT_LE(error.mae, c.mae) << c.mesh;
    EXPECT_LE(error.p95, c.p95) << c.mesh;
  }
}

// The far field's settings: absurd ones are usage errors naming the value; the cache tells
// fields of other far-field settings apart.
TEST(SelfOcclusion, FarFieldSettingsAreCheckedAndKeyed) {
  const auto rejected = [](double nearRadius, double cellSize) {
    SelfOcclusionSettings settings;
    settings.nearRadius = nearRadius;
    settings.cellSize = cellSize;
    try {
      settings.validate();
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::Usage);
      return true;
    }
    return false;
  };
  EXPECT_FALSE(rejected(0.2, 0.04));
  EXPECT_FALSE(rejected(0.0, 100.0)) << "no cells: the cell size is unused";
  EXPECT_TRUE(rejected(5.0, 0.04));
  EXPECT_TRUE(rejected(0.001, 1e-4));
  EXPECT_TRUE(rejected(std::nan(""), 0.04));
  EXPECT_TRUE(rejected(0.2, 0.1)) << "a parallax of up to 0.43 rad";
  EXPECT_TRUE(rejected(0.2, 0.0));
  const Mesh mesh = makeBuiltinMesh("builtin:torus");
  SelfOcclusionSettings other;
  other.nearRadius = 0.3;
  EXPECT_NE(selfOcclusionKey(mesh, SelfOcclusionSettings{}, "cpu"), selfOcclusionKey(mesh, other, "cpu"));
  other = SelfOcclusionSettings{};
  other.cellSize = 0.03;
  EXPECT_NE(selfOcclusionKey(mesh, SelfOcclusionSettings{}, "cpu"), selfOcclusionKey(mesh, other, "cpu"));
}

TEST(SelfOcclusion, FileRoundTripsAndRejectsDamage) {
  const Mesh mesh = makeBuiltinMesh("builtin:torus");
  const SelfOcclusion self = bakeSelfOcclusion(mesh, SelfOcclusionSettings{}, test::openCl());
  test::TempDir dir;
  const std::string path = dir.path("t.aofself");
  writeSelfOcclusion(path, self);
  const SelfOcclusion read = readSelfOcclusion(path);
  ASSERT_EQ(read.occlusion.size(), self.occlusion.size());
  double largest = 0;
  for (std::size_t v = 0; v < self.occlusion.size(); ++v)
    largest = std::max(largest, double(std::fabs(read.occlusion[v] - self.occlusion[v])));
  EXPECT_LE(largest, 0.5 / 65535 + 1e-7) << "unorm16";
  EXPECT_EQ(read.meshHash, meshHash(mesh));
  EXPECT_EQ(read.coverageFaceSize, self.coverageFaceSize);
  EXPECT_TRUE(read.backOcclusion.empty()) << "a closed surface: its front only";
  EXPECT_NO_THROW(checkSelfOcclusionMatches(read, mesh, shadingVertices(mesh).positions.size(), path));
  auto message = [&](const std::vector<std::uint8_t>& bytes) {
    try {
      decodeSelfOcclusion(bytes, "x.aofself");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::vector<std::uint8_t> bytes = encodeSelfOcclusion(self);
  auto flipped = bytes;
  flipped[60] ^= 0x10;
  EXPECT_NE(message(flipped).find("checksum mismatch"), std::string::npos);
  EXPECT_NE(message({bytes.begin(), bytes.begin() + 100}).find("truncated"), std::string::npos);
  auto huge = bytes;
  huge[31] = 0x7f;  // 2 billion vertices claimed: refused before anything is allocated
  EXPECT_NE(message(huge).find("shading vertices"), std::string::npos) << message(huge);
  auto magic = bytes;
  magic[0] = 'X';
  EXPECT_NE(message(magic).find("bad magic"), std::string::npos);
  const Mesh other = makeBuiltinMesh("builtin:sphere");
  EXPECT_THROW(checkSelfOcclusionMatches(read, other, shadingVertices(other).positions.size(), path), Error);
}

// The GL runtime's complete AO (the fields' product times each vertex's own 1 - A) against a
// ray trace of everything, the receiver itself included, at every receiver pixel: a torus (its
// inside occludes itself) over a ground.
TEST(SelfOcclusion, RenderAgreesWithARayTracedCompleteReference) {
  const char* const json = R"({"image": {"width": 160, "height": 120},
    "camera": {"eye": [0, 2.2, 2.6], "target": [0, 0.2, 0]},
    "objects": [{"mesh": "builtin:torus:major=0.6,minor=0.25,segments=48", "restOn": "ground"}]})";
  const PreparedScene prepared = prepareScene(parseScene(json, "torus.json"), "");
  ASSERT_TRUE(prepared.selfOcclusion[0]);
  gl::SceneRenderer renderer(prepared);
  const gl::RenderOutput out = renderer.render({});
  const std::vector<float> complete = out.completeOcclusion();
  const SceneGroundTruth truth(prepared);
  std::vector<std::size_t> pixels;
  for (std::size_t i = 0; i < complete.size(); ++i)
    if (out.receives(i) && out.receiverObject(i) == 0) pixels.push_back(i);  // the torus
  ASSERT_GT(pixels.size(), 2000u);
  std::vector<double> error(pixels.size()), reference(pixels.size()), self(pixels.size());
  parallelFor(pixels.size(), [&](std::size_t k) {
    const std::size_t i = pixels[k];
    const glm::dvec3 n(out.normal[4 * i], out.normal[4 * i + 1], out.normal[4 * i + 2]);
    reference[k] = truth.completeOcclusion(out.worldPosition(i), n, 0, 1024, i);
    error[k] = complete[i] - reference[k];
    self[k] = out.selfOcclusion[i];
  });
  double mae = 0, bias = 0, meanReference = 0, meanSelf = 0;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    mae += std::fabs(error[k]) / pixels.size();
    bias += error[k] / pixels.size();
    meanReference += reference[k] / pixels.size();
    meanSelf += self[k] / pixels.size();
  }
  std::printf("torus: %zu pixels, mean reference A %.3f (own A %.3f), MAE %.4f, bias %+.4f\n", pixels.size(),
              meanReference, meanSelf, mae, bias);
  EXPECT_GT(meanSelf, 0.05) << "the torus occludes itself";
  EXPECT_LT(mae, 0.004) << "0.0021 measured on llvmpipe, 1024 rays";
  EXPECT_LT(std::fabs(bias), 0.002);
  // Without self-occlusion the same image misses it: the error is the torus's own A.
  Scene fieldsOnly = prepared.scene;
  fieldsOnly.selfOcclusion = false;
  const PreparedScene withoutSelf = prepareScene(fieldsOnly, "");
  EXPECT_FALSE(withoutSelf.selfOcclusion[0]);
}

// An open surface seen from its back: the renderer shades the back faces with their normals
// flipped and must take the back side's self-occlusion. The bowl from below, no ground: its
// outside sees nothing of itself, its inside (the front side) up to a half.
TEST(SelfOcclusion, RenderTakesTheBackSideOfAnOpenSurface) {
  test::TempDir dir;
  const Mesh mesh = bowl();
  std::string obj;
  char line[128];
  for (const auto& p : mesh.positions) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
    obj += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof line, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    obj += line;
  }
  test::writeText(dir.path("bowl.obj"), obj);
  for (const bool fromBelow : {true, false}) {
    const std::string json = std::string(R"({"image": {"width": 96, "height": 72}, "ground": false,
      "camera": {"eye": )") + (fromBelow ? "[0.3, -3, 0.4]" : "[0.3, 3, 0.4]") +
                             R"(, "target": [0, -0.5, 0]},
      "objects": [{"mesh": "bowl.obj"}]})";
    const PreparedScene prepared = prepareScene(parseScene(json, dir.path("bowl.json")), "");
    ASSERT_TRUE(prepared.selfOcclusion[0]);
    ASSERT_FALSE(prepared.selfOcclusion[0]->backOcclusion.empty());
    gl::SceneRenderer renderer(prepared);
    const gl::RenderOutput out = renderer.render({});
    const SceneGroundTruth truth(prepared);
    double error = 0, own = 0;
    std::size_t pixels = 0;
    for (std::size_t i = 0; i < out.selfOcclusion.size(); ++i) {
      if (!out.receives(i)) continue;
      const glm::dvec3 n(out.normal[4 * i], out.normal[4 * i + 1], out.normal[4 * i + 2]);
      error += std::fabs(out.selfOcclusion[i] - truth.completeOcclusion(out.worldPosition(i), n, 0, 256, i));
      own += out.selfOcclusion[i];
      ++pixels;
    }
    ASSERT_GT(pixels, 500u);
    std::printf("bowl from %s: %zu pixels, own A %.3f, MAE %.4f\n", fromBelow ? "below" : "above", pixels,
                own / pixels, error / pixels);
    EXPECT_LT(error / pixels, 0.01);
    if (fromBelow) EXPECT_LT(own / pixels, 0.005) << "the outside occludes nothing";
    else EXPECT_GT(own / pixels, 0.1) << "the inside does";
  }
}

}  // namespace
}  // namespace aof
