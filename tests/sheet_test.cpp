// Sheets (flat occluders, issue 14): a disc's field against the closed form on its axis and
// a quadrature elsewhere, receivers in its plane, both sides, any normal.
#include <aof/accuracy.h>
#include <aof/bake.h>
#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include <aof/ground_truth.h>
#include <aof/mesh.h>
#include <aof/scene.h>
#include <aof/scene_ground_truth.h>
#include <aof/prepared_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

// Unit disc in z = 0: 16 rings x 96 segments (2976 triangles), as issue 14 measured it.
Mesh unitDisc() {
  Mesh disc;
  disc.source = "disc";
  const int rings = 16, segments = 96;
  disc.positions.push_back({0, 0, 0});
  for (int i = 1; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double radius = double(i) / rings, angle = 2 * kPi * j / segments;
      disc.positions.push_back({radius * std::cos(angle), radius * std::sin(angle), 0});
    }
  auto at = [&](int ring, int j) { return std::uint32_t(1 + (ring - 1) * segments + (j % segments)); };
  for (int j = 0; j < segments; ++j) disc.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      disc.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      disc.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return disc;
}

// The exact A of a flat occluder has no self-shadowing: the view factor integral over the
// polygonal disc itself, or a ring of it from `inner` out (polar midpoint quadrature,
// converged to 1e-4 here).
double discAo(const glm::dvec3& x, const glm::dvec3& n, double inner = 0.0) {
  const int rings = 16 * 8, segments = 96 * 3;
  double sum = 0.0;
  for (int i = 0; i < rings; ++i) {
    const double ringInner = inner + (1.0 - inner) * i / rings, ringOuter = inner + (1.0 - inner) * (i + 1) / rings;
    const double radius = 0.5 * (ringInner + ringOuter);
    const double area = 0.5 * (ringOuter * ringOuter - ringInner * ringInner) * 2 * kPi / segments;
    for (int j = 0; j < segments; ++j) {
      const double angle = 2 * kPi * (j + 0.5) / segments;
      const glm::dvec3 d = glm::dvec3(radius * std::cos(angle), radius * std::sin(angle), 0) - x;
      const double cosine = glm::dot(n, d), d2 = glm::dot(d, d);
      if (cosine > 0.0) sum += cosine * std::fabs(d.z) / (d2 * d2) * area;
    }
  }
  return sum / kPi;
}

// A ring (annulus) from radius `inner` to 1 in z = 0, `rings` x 96 quads.
Mesh unitRing(double inner, int rings) {
  Mesh ring;
  ring.source = "ring";
  const int segments = 96;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double radius = inner + (1.0 - inner) * i / rings, angle = 2 * kPi * j / segments;
      ring.positions.push_back({radius * std::cos(angle), radius * std::sin(angle), 0});
    }
  auto at = [&](int i, int j) { return std::uint32_t(i * segments + (j % segments)); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      ring.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      ring.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return ring;
}

TEST(Sheets, DiscAgreesWithTheClosedFormOnItsAxisInItsPlaneAndAround) {
  const Mesh disc = unitDisc();
  ASSERT_TRUE(computeFieldFrame(disc).isSheet());
  const FieldEvaluator field(bakeField(disc, BakeSettings{}, test::openCl()));
  ASSERT_NE(field.field().sheetNormal, glm::vec3(0.0f));
  // Axis, both sides, facing the disc: A = a^2 / (a^2 + h^2).
  double axisWorst = 0.0;
  for (const double h : {0.5, 1.0, 2.0, 3.0})
    for (const double side : {1.0, -1.0}) {
      const double A = field.occlusion({0, 0, side * h}, {0, 0, -side});
      axisWorst = std::max(axisWorst, std::fabs(A - 1.0 / (1.0 + h * h)));
    }
  // In the plane outside the disc: A = 0 for any normal (edge-on).
  std::mt19937 random(5);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto unit = [&] { return glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))); };
  double planeWorst = 0.0;
  for (const double rho : {1.05, 1.2, 1.5, 2.0, 3.0, 5.0})
    for (int k = 0; k < 6; ++k) {
      const double angle = 2 * kPi * uniform(random);
      const glm::dvec3 x(rho * std::cos(angle), rho * std::sin(angle), 0.0);
      for (const glm::dvec3 n : {unit(), -glm::normalize(x), glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1)})
        planeWorst = std::max(planeWorst, double(field.occlusion(x, n)));
    }
  // Around it, both sides: heights 0.02 to 1.5, within 2 radii of the axis, random normals.
  double aroundSum = 0.0, aroundTruth = 0.0, aroundWorst = 0.0;
  const int around = 150;
  for (int k = 0; k < around; ++k) {
    const double rho = 2.0 * uniform(random), angle = 2 * kPi * uniform(random);
    const double height = (uniform(random) < 0.5 ? -1 : 1) * std::exp(std::log(0.02) + uniform(random) * std::log(75.0));
    const glm::dvec3 x(rho * std::cos(angle), rho * std::sin(angle), height), n = unit();
    const double truth = discAo(x, n), error = std::fabs(field.occlusion(x, n) - truth);
    aroundWorst = std::max(aroundWorst, error);
    aroundSum += error;
    aroundTruth += truth;
  }
  // Over it, both sides, within its outline (its lens: the outline polygon, docs/BAKE.md):
  // heights 0.02 to 2, random normals, against the quadrature.
  double overWorst = 0.0, overSum = 0.0, overTruth = 0.0;
  const int over = 150;
  for (int k = 0; k < over; ++k) {
    const double rho = 0.95 * std::sqrt(uniform(random)), angle = 2 * kPi * uniform(random);
    const double height = (k % 2 == 0 ? -1 : 1) * std::exp(std::log(0.02) + uniform(random) * std::log(100.0));
    const glm::dvec3 x(rho * std::cos(angle), rho * std::sin(angle), height), n = unit();
    const double truth = discAo(x, n), error = std::fabs(field.occlusion(x, n) - truth);
    overWorst = std::max(overWorst, error);
    overSum += error;
    overTruth += truth;
  }
  std::printf("disc: axis max error %.4f; in-plane max A %.4f; around mean error %.4f, max %.4f (mean A %.3f); over "
              "it mean error %.4f, max %.4f (mean A %.3f)\n",
              axisWorst, planeWorst, aroundSum / around, aroundWorst, aroundTruth / around, overSum / over, overWorst,
              overTruth / over);
  // Measured at the default preset: axis 0.0002, in-plane below 0.0001, around mean 0.0001, max
  // 0.0009 (mean A 0.176), over it mean 0.0002, max 0.0048 (mean A 0.295): the sheet's region
  // by Lambert's formula over it and off its plane. Before regions (a half-plane inside a lens
  // 0.5 high, the field elsewhere): axis 0.0046, around 0.0168. Before sheets (issue 14): axis 0.057, in-plane 0.87 (at 1.2, facing the
  // disc). Issue 14's targets: max 0.02, 0.01 in the plane.
  EXPECT_LT(axisWorst, 0.011);
  EXPECT_LT(planeWorst, 0.002);
  EXPECT_LT(aroundSum / around, 0.001);
  EXPECT_LT(aroundWorst, 0.005);
  EXPECT_LT(overWorst, 0.01);
}

// A ring (a washer, a frame, a leaf with a hole): its convex outline is a disc, so only its
// region's edges (FieldFrame::sheetEdges: the covered cells' boundary, the hole a loop of its
// own) tell a receiver over the hole that it sees through. On the axis against the closed form
// a^2 / (a^2 + h^2) - b^2 / (b^2 + h^2), in the plane (in the hole too) against 0, over and
// around it against the quadrature.
TEST(Sheets, RingSeesThroughItsHole) {
  const double inner = 0.5;
  const FieldEvaluator field(bakeField(unitRing(inner, 8), BakeSettings{}, test::openCl()));
  ASSERT_NE(field.field().sheetNormal, glm::vec3(0.0f));
  ASSERT_FALSE(field.field().sheetEdges.empty());
  double axisWorst = 0.0;
  for (const double h : {0.1, 0.25, 0.5, 1.0, 2.0})
    for (const double side : {1.0, -1.0}) {
      const double exact = 1.0 / (1.0 + h * h) - inner * inner / (inner * inner + h * h);
      axisWorst = std::max(axisWorst, std::fabs(field.occlusion({0, 0, side * h}, {0, 0, -side}) - exact));
    }
  std::mt19937 random(6);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto unit = [&] { return glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))); };
  double planeWorst = 0.0;
  for (const double rho : {0.1, 0.3, 0.45, 1.05, 1.5, 3.0})
    for (int k = 0; k < 8; ++k) {
      // In the plane and, in the hole, just off it (where the Lambert sum's horizon line
      // nearly passes through the receiver): edge-on, nothing.
      const double angle = 2 * kPi * uniform(random);
      const double height = rho < inner && k >= 2 ? (k % 2 ? -5.0 : 5.0) * std::pow(10.0, -3 - k) : 0.0;  // 5e-6 .. 5e-11
      const glm::dvec3 x(rho * std::cos(angle), rho * std::sin(angle), height);
      for (const glm::dvec3 n : {unit(), glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1)})
        planeWorst = std::max(planeWorst, double(field.occlusion(x, n)));
    }
  double overWorst = 0.0, overSum = 0.0, overTruth = 0.0, aroundSum = 0.0, aroundTruth = 0.0;
  const int count = 150;
  for (int k = 0; k < count; ++k) {
    const double angle = 2 * kPi * uniform(random);
    const double height = (k % 2 == 0 ? -1 : 1) * std::exp(std::log(0.02) + uniform(random) * std::log(100.0));
    const double rhoOver = 0.95 * std::sqrt(uniform(random)), rhoAround = 2.0 * uniform(random);
    const glm::dvec3 over(rhoOver * std::cos(angle), rhoOver * std::sin(angle), height), n = unit();
    const double truth = discAo(over, n, inner), error = std::fabs(field.occlusion(over, n) - truth);
    overWorst = std::max(overWorst, error);
    overSum += error;
    overTruth += truth;
    const glm::dvec3 around(rhoAround * std::cos(angle), rhoAround * std::sin(angle), height);
    const double aroundReference = discAo(around, n, inner);
    aroundSum += std::fabs(field.occlusion(around, n) - aroundReference);
    aroundTruth += aroundReference;
  }
  std::printf("ring (inner radius %.1f): axis max error %.4f; in-plane max A %.4f; over it (within radius 0.95) mean "
              "error %.4f, max %.4f (mean A %.3f); around mean error %.4f (mean A %.3f)\n",
              inner, axisWorst, planeWorst, overSum / count, overWorst, overTruth / count, aroundSum / count,
              aroundTruth / count);
  // Measured at the default preset: axis 0.0024, in-plane 0.0003, over it mean 0.0010, max 0.0085 (mean A
  // 0.22), around 0.0008 (mean A 0.11). With its convex outline instead (the disc), A over the hole is a
  // disc's: 0.99 instead of 0.03 at height 0.1 on the axis.
  EXPECT_LT(axisWorst, 0.02);
  EXPECT_LT(planeWorst, 0.01);
  EXPECT_LT(overWorst, 0.02);
  EXPECT_LT(aroundSum / count, 0.003);
}

// A flat region's A (regionOcclusion: Lambert's formula over its boundary edges, clipped to
// the receiver's side of its tangent plane) against a quadrature: a 2 x 1 rectangle, and the
// same with a 1 x 0.5 hole (a clockwise loop), from above, below, in the plane, with normals
// that cut it: exact up to the quadrature's 1e-4.
TEST(Sheets, RegionIsLambertsFormulaClipped) {
  auto loop = [](std::vector<glm::vec4>& edges, std::vector<glm::vec2> corners) {
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const glm::vec2 a = corners[k], b = corners[(k + 1) % corners.size()];
      edges.emplace_back(a.x, a.y, b.x, b.y);
    }
  };
  std::vector<glm::vec4> rectangle, holed;
  loop(rectangle, {{-1, -0.5}, {1, -0.5}, {1, 0.5}, {-1, 0.5}});
  holed = rectangle;
  loop(holed, {{-0.5, -0.25}, {-0.5, 0.25}, {0.5, 0.25}, {0.5, -0.25}});
  const glm::vec3 u(1, 0, 0), v(0, 1, 0);
  auto quadrature = [](const glm::dvec3& x, const glm::dvec3& n, bool hole) {
    const int cells = 400;
    double sum = 0.0;
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells / 2; ++j) {
        const glm::dvec3 p(-1 + 2.0 * (i + 0.5) / cells, -0.5 + 2.0 * (j + 0.5) / cells, 0);
        if (hole && std::fabs(p.x) < 0.5 && std::fabs(p.y) < 0.25) continue;
        const glm::dvec3 d = p - x;
        const double cosine = glm::dot(n, d), d2 = glm::dot(d, d);
        if (cosine > 0.0) sum += cosine * std::fabs(d.z) / (d2 * d2);
      }
    return sum * (2.0 / cells) * (2.0 / cells) / kPi;
  };
  std::mt19937 random(41);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double worst = 0.0, clippedWorst = 0.0;
  int clipped = 0;
  for (int k = 0; k < 160; ++k) {
    const bool hole = k % 4 >= 2;
    const glm::dvec3 x(1.5 * uniform(random), 1.0 * uniform(random), (k % 2 == 0 ? 1 : -1) * (0.05 + std::fabs(uniform(random))));
    const glm::dvec3 n = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double error =
        std::fabs(regionOcclusion(hole ? holed : rectangle, u, v, glm::vec3(x), glm::vec3(n)) - quadrature(x, n, hole));
    worst = std::max(worst, error);
    bool positive = false, negative = false;
    for (const glm::vec4& edge : rectangle) {
      const double side = glm::dot(n, glm::dvec3(edge.x, edge.y, 0) - x);
      positive |= side > 0.0;
      negative |= side < 0.0;
    }
    if (positive && negative) {
      ++clipped;
      clippedWorst = std::max(clippedWorst, error);
    }
  }
  EXPECT_GT(clipped, 40) << "normals that cut the rectangle";
  EXPECT_LT(worst, 2e-3);
  EXPECT_LT(clippedWorst, 2e-3);
  // Facing it from straight above the centre: the closed form of a rectangle's view factor.
  const double X = 1.0, Y = 0.5, h = 0.7;
  const double a = X / h, b = Y / h, sa = std::sqrt(1 + a * a), sb = std::sqrt(1 + b * b);
  const double exact = 4.0 / (2.0 * kPi) * (a / sa * std::atan(b / sa) + b / sb * std::atan(a / sb));
  EXPECT_NEAR(regionOcclusion(rectangle, u, v, {0, 0, h}, {0, 0, -1}), exact, 1e-5);
  // Over the hole's middle, facing down: the rectangle's view factor less the hole's.
  const double ha = 0.5 / h, hb = 0.25 / h, hsa = std::sqrt(1 + ha * ha), hsb = std::sqrt(1 + hb * hb);
  const double holeExact = 4.0 / (2.0 * kPi) * (ha / hsa * std::atan(hb / hsa) + hb / hsb * std::atan(ha / hsb));
  EXPECT_NEAR(regionOcclusion(holed, u, v, {0, 0, h}, {0, 0, -1}), exact - holeExact, 1e-5);
  // In its plane, beyond it, any normal: edge-on, nothing; facing away from above: nothing.
  EXPECT_LT(regionOcclusion(rectangle, u, v, {1.5, 0.2, 0}, glm::normalize(glm::vec3(-1, 0.3, 0.2))), 1e-6);
  EXPECT_EQ(regionOcclusion(rectangle, u, v, {0, 0, 0.3f}, {0, 0, 1}), 0.0f);
}

// A square plate of zero thickness (8 x 8 quads, 2 x 2): on its axis against the closed form
// of a square's view factor, both sides; in its plane beyond its edges A is ~0 for any normal.
TEST(Sheets, SquarePlateAgreesWithTheClosedForm) {
  Mesh plate;
  plate.source = "plate";
  const int n = 8;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) plate.positions.push_back({-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n, 0.0});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::uint32_t a = i * (n + 1) + j, b = a + n + 1;
      plate.triangles.push_back({a, b, b + 1});
      plate.triangles.push_back({a, b + 1, a + 1});
    }
  const FieldEvaluator field(bakeField(plate, BakeSettings{}, test::openCl()));
  ASSERT_NE(field.field().sheetNormal, glm::vec3(0.0f));
  // A point at height h on the axis of a square of half-side a, facing it: four corner
  // rectangles, each (1 / 2 pi) (2 X / sqrt(1 + X^2) atan(X / sqrt(1 + X^2))), X = a / h.
  auto exact = [](double h) {
    const double X = 1.0 / h, s = std::sqrt(1.0 + X * X);
    return 4.0 / (2.0 * kPi) * 2.0 * X / s * std::atan(X / s);
  };
  double axisWorst = 0.0, planeWorst = 0.0;
  for (const double h : {0.25, 0.5, 1.0, 2.0, 4.0})
    for (const double side : {1.0, -1.0})
      axisWorst = std::max(axisWorst, std::fabs(field.occlusion({0, 0, side * h}, {0, 0, -side}) - exact(h)));
  for (const double d : {1.1, 1.3, 2.0, 3.5})
    for (const glm::dvec3 normal : {glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(-0.6, 0.6, 0.5)})
      for (const glm::dvec3 x : {glm::dvec3(d, 0, 0), glm::dvec3(d, d, 0), glm::dvec3(0, -d, 0)})
        planeWorst = std::max(planeWorst, double(field.occlusion(x, glm::normalize(normal))));
  std::printf("square plate: axis max error %.4f (exact at h = 1: %.4f); in-plane max A %.4f\n", axisWorst,
              exact(1.0), planeWorst);
  // Measured: axis 0.0063 (the outline polygon from h = 0.25 to 4; 0.0100 when the lens was
  // 0.5 high and the field answered above it; 0.0078 with one fine texel and filter 0.5, the
  // default before issue 13's footprint finding), in-plane below 0.0001 (issue 14: 0.02 and 0.01). With a 24 depth cube
  // the axis was 0.0316: the square's edges line up with the depth cube's texel grid, so the
  // far samples' coverage rounded the same way (+11% Omega at 8 radii) and the radial fit
  // followed them; the default's 48 depth cube resolves them.
  EXPECT_LT(axisWorst, 0.02);
  EXPECT_LT(planeWorst, 0.002);
}

// A thin box (1e-3 of its width) is a sheet too: in its mid-plane beyond its rim A is what
// its rim face alone casts (up to 0.007 facing it 0.2 away: 2 wide, 0.002 high).
TEST(Sheets, ThinBoxIsSeenEdgeOn) {
  const Mesh box = loadMesh("builtin:box:x=2,y=2,z=0.002");
  const FieldEvaluator field(bakeField(box, BakeSettings{}, test::openCl()));
  ASSERT_NE(field.field().sheetNormal, glm::vec3(0.0f));
  const RayTracedOccluder truth(box);
  double worst = 0.0, largestTruth = 0.0;
  for (const double rho : {1.2, 1.5, 2.0, 3.0})
    for (const glm::dvec3 n : {glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(-0.7, 0, 0.7)}) {
      const double traced = truth.ambientOcclusion({rho, 0.0, 0.0}, glm::normalize(n), 65536, 7);
      largestTruth = std::max(largestTruth, traced);
      worst = std::max(worst, std::fabs(field.occlusion({rho, 0.0, 0.0}, glm::normalize(n)) - traced));
    }
  // Facing the box on its axis, 1 above: the square's view factor, 0.5541.
  const double above = field.occlusion({0, 0, 1.0}, {0, 0, -1});
  // Around and over it, heights 0.01 to 1.5 either side, random normals, 16384 rays (noise
  // about 0.004): issue 14's max 0.02.
  std::mt19937 random(13);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double aroundWorst = 0.0, aroundSum = 0.0;
  const int around = 60;
  for (int k = 0; k < around; ++k) {
    const double height = (k % 2 ? 1 : -1) * 0.01 * std::pow(150.0, 0.5 * (1.0 + uniform(random)));
    const glm::dvec3 x(2.0 * uniform(random), 2.0 * uniform(random), height);
    const glm::dvec3 n = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double error = std::fabs(field.occlusion(x, n) - truth.ambientOcclusion(x, n, 16384, 100 + k));
    aroundWorst = std::max(aroundWorst, error);
    aroundSum += error;
  }
  std::printf("thin box: in-plane max |A - ray traced| %.4f (largest true A %.4f); on its axis 1 above %.4f; around "
              "mean %.4f, max %.4f\n",
              worst, largestTruth, above, aroundSum / around, aroundWorst);
  // Measured: in-plane 0.0017 at true A up to 0.0050 (a 24 depth cube gave A 0.0002 there:
  // the rim face fell between its texel centres), above 0.5546, around mean 0.0007, max
  // 0.0128 (the truth's noise is about 0.004). Issue 14 asks below 0.01 in the plane, 0.02 elsewhere.
  EXPECT_LT(worst, 0.003);
  EXPECT_NEAR(above, 0.5541, 0.002);
  EXPECT_LT(aroundWorst, 0.02);
}

// A slab 0.2 thick on a 2 x 2 square (a table top) is a sheet: receivers near its mid-plane
// beyond the rim, random normals, against 1024-ray truth. Measured: MAE 0.0145 at mean AO
// 0.037 (0.0170 with one fine texel and filter 0.5, 0.0144 with the 24 depth cube and filter
// 0.65 of before; as a solid, 0.0395 on a
// similar set: docs/BAKE.md, "Slabs").
TEST(Sheets, ThickSlabNearItsPlane) {
  const Mesh slab = loadMesh("builtin:box:x=2,y=2,z=0.2");
  const FieldEvaluator field(bakeField(slab, BakeSettings{}, test::openCl()));
  ASSERT_NE(field.field().sheetNormal, glm::vec3(0.0f));
  const RayTracedOccluder truth(slab);
  std::mt19937 random(8);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double sum = 0.0, ao = 0.0;
  int count = 0;
  for (int k = 0; k < 300; ++k) {
    const double angle = 2 * kPi * uniform(random), rho = 1.1 + 1.9 * uniform(random);
    const glm::dvec3 x(rho * std::cos(angle), rho * std::sin(angle), 0.1 * (2 * uniform(random) - 1));
    if (std::max(std::fabs(x.x), std::fabs(x.y)) < 1.03) continue;
    const glm::dvec3 n = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double exact = truth.ambientOcclusion(x, n, 1024, 50 + k);
    sum += std::fabs(field.occlusion(x, n) - exact);
    ao += exact;
    ++count;
  }
  // Over its faces, within its outline (inside its lens), 0.005 to 0.5 off a face: the region
  // stands at the face on the receiver's side (aofSheetFaceHeight), not in the mid-plane 0.1
  // further away.
  double overSum = 0.0, overWorst = 0.0, overAo = 0.0;
  const int over = 100;
  for (int k = 0; k < over; ++k) {
    const double lift = 0.005 * std::pow(100.0, uniform(random));
    const glm::dvec3 x(1.8 * uniform(random) - 0.9, 1.8 * uniform(random) - 0.9, (k % 2 ? -1 : 1) * (0.1 + lift));
    const glm::dvec3 n = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double exact = truth.ambientOcclusion(x, n, 1024, 900 + k), error = std::fabs(field.occlusion(x, n) - exact);
    overSum += error;
    overWorst = std::max(overWorst, error);
    overAo += exact;
  }
  std::printf("slab 0.2 thick: MAE %.4f near its plane (mean AO %.3f, %d receivers); over its faces MAE %.4f, max "
              "%.4f (mean AO %.3f)\n",
              sum / count, ao / count, count, overSum / over, overWorst, overAo / over);
  EXPECT_GT(count, 200);
  EXPECT_LT(sum / count, 1.3 * 0.0170);
  EXPECT_LT(overSum / over, 0.01);
}

// Coplanar neighbours (issue 14 item 3): a rug lying on the floor and a label on a panel's
// face put no halo on the surface around them. Their true occlusion there is nearly 0 (only
// their thin rims, seen from beside them), ray traced with 4096 rays. The receivers ring the
// sheet from 0.02 to 1.5 of its size beyond its rim.
TEST(Sheets, CoplanarNeighboursGetNoHalo) {
  struct Case {
    const char* json;
    int receiver;  // object index, or -1 for the ground
    glm::dvec3 centre, normal, halfU, halfV;  // the sheet's footprint on the receiving surface
    double bound;                             // on max |A - ray traced|
  };
  // Measured: rug 0.0040 (its 0.002 rim: true A up to 0.0076), sticker 0.0005, label 0.0119
  // (a rim of 1/300 of its width: true A up to 0.025, the field follows it less well); issue
  // 14's target is 0.01 where the truth is 0. Before sheets, coplanar shapes got A 0.17-0.32.
  const Case cases[] = {
      {R"({"ground": {"height": 0, "size": 40}, "objects": [
          {"name": "rug", "mesh": "builtin:box:x=2,y=0.002,z=1.4", "restOn": "ground"}]})",
       -1, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 0.7}, 0.0075},
      {R"({"objects": [
          {"name": "panel", "mesh": "builtin:box:x=4,y=3,z=0.2", "translation": [0, 1.5, 0], "casts": false},
          {"name": "sticker", "mesh": "builtin:box:x=0.6,y=0.3,z=0.0001", "translation": [0, 1.5, 0.10005]}]})",
       0, {0, 1.5, 0.1}, {0, 0, 1}, {0.3, 0, 0}, {0, 0.15, 0}, 0.002},
      {R"({"objects": [
          {"name": "panel", "mesh": "builtin:box:x=4,y=3,z=0.2", "translation": [0, 1.5, 0], "casts": false},
          {"name": "label", "mesh": "builtin:box:x=0.6,y=0.3,z=0.001", "translation": [0, 1.5, 0.1005]}]})",
       0, {0, 1.5, 0.1}, {0, 0, 1}, {0.3, 0, 0}, {0, 0.15, 0}, 0.017},
  };
  for (const Case& c : cases) {
    const PreparedScene prepared = prepareScene(parseScene(c.json, "coplanar.json"), "");
    const SceneGroundTruth truth(prepared);
    const double sizeU = glm::length(c.halfU), sizeV = glm::length(c.halfV);
    const glm::dvec3 u = c.halfU / sizeU, v = c.halfV / sizeV;
    double worst = 0.0, worstTruth = 0.0, worstHalo = 0.0;  // halo: A where the truth is ~0 (< 0.002)
    int receivers = 0, nearZero = 0;
    std::string perMargin;
    for (const double margin : {0.02, 0.05, 0.1, 0.3, 0.7, 1.5}) {
      double marginWorst = 0.0;
      for (int k = 0; k < 64; ++k) {
        // A point `margin` sheet sizes beyond the rim along direction k (rectangle + margin).
        const double angle = 2 * kPi * (k + 0.5) / 64;
        const double du = std::cos(angle), dv = std::sin(angle);
        const double scale = 1.0 / std::max(std::fabs(du) / sizeU, std::fabs(dv) / sizeV);
        const double reach = scale + margin * std::max(sizeU, sizeV);
        const glm::dvec3 x = c.centre + reach * (du * u + dv * v);
        const double exact = truth.occlusion(x, c.normal, c.receiver, 4096, 17 + receivers);
        const double field = sceneOcclusion(prepared, x, c.normal, c.receiver);
        marginWorst = std::max(marginWorst, std::fabs(field - exact));
        if (exact < 0.002) worstHalo = std::max(worstHalo, field), ++nearZero;
        worstTruth = std::max(worstTruth, exact);
        ++receivers;
      }
      worst = std::max(worst, marginWorst);
      perMargin += " " + std::to_string(margin).substr(0, 4) + ": " + std::to_string(marginWorst).substr(0, 7);
    }
    std::printf("%s: max |A - ray traced| around it %.5f over %d receivers, largest true A %.5f (by distance from "
                "the rim, sheet sizes:%s)\n",
                prepared.scene.objects.back().name.c_str(), worst, receivers, worstTruth, perMargin.c_str());
    std::printf("  where the truth is below 0.002 (%d receivers): A at most %.5f\n", nearZero, worstHalo);
    EXPECT_LT(worst, c.bound) << prepared.scene.objects.back().name;
    // Issue 14 item 3: no false halo, A at most 0.01 where the truth is 0.
    EXPECT_GT(nearZero, 100) << prepared.scene.objects.back().name;
    EXPECT_LT(worstHalo, 0.01) << prepared.scene.objects.back().name;
  }
}

// Two parallel 2 x 2 plates 0.5 apart (issue 14 item 2): not one sheet (the hull is a
// 2 x 2 x 0.5 box), but a layered one (docs/BAKE.md, "Layers"): A is the union of the plates'
// regions seen from the receiver. Receivers in each plate's plane beyond its rim (0.05 to 1
// from it, any normal) and around the pair (0.05 to 1 beyond the hull), against 4096-ray
// truth, beside the cap model's own error there. Measured: in the planes near MAE 0.0008, max
// 0.004; around 0.0009, max 0.003 (the truth's own noise included). As a solid's field, before
// layers: 0.0342, max 0.188, and 0.0122, max 0.114 (along a ray from the centre that crosses a
// plate's plane Omega has a kink that the radial model cannot follow).
TEST(Sheets, ParallelPlatesAreLayers) {
  Mesh plates = test::parallelPlates();
  const FieldEvaluator field(bakeField(plates, BakeSettings{}, test::openCl()));
  ASSERT_EQ(field.field().sheetNormal, glm::vec3(0.0f)) << "two plates 0.5 apart are not a sheet";
  ASSERT_EQ(field.field().layers.size(), 2u) << "but two layers";
  const RayTracedOccluder occluder(plates);
  std::mt19937 random(14);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto randomUnit = [&] { return glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))); };
  std::vector<ReceiverPoint> inPlane, around;
  while (inPlane.size() < 400) {
    const double angle = 2 * kPi * uniform(random), beyond = 0.05 + 0.95 * uniform(random);
    const glm::dvec2 d(std::cos(angle), std::sin(angle));
    const double rim = 1.0 / std::max(std::fabs(d.x), std::fabs(d.y));  // the square's edge along d
    ReceiverPoint r;
    r.position = glm::dvec3((rim + beyond) * d, inPlane.size() % 2 == 0 ? 0.0 : 0.5);
    r.normal = randomUnit();
    inPlane.push_back(r);
  }
  while (around.size() < 400) {
    const glm::dvec3 x = glm::dvec3(0, 0, 0.25) + 2.5 * glm::dvec3(2 * uniform(random) - 1, 2 * uniform(random) - 1,
                                                                   2 * uniform(random) - 1);
    const glm::dvec3 outside = glm::max(glm::abs(x - glm::dvec3(0, 0, 0.25)) - glm::dvec3(1, 1, 0.25), 0.0);
    const double distance = glm::length(outside);
    if (distance < 0.05 || distance > 1.0) continue;
    ReceiverPoint r;
    r.position = x;
    r.normal = randomUnit();
    around.push_back(r);
  }
  const EvalReport planes = evaluateAgainstGroundTruth(occluder, field, inPlane, 4096, 3);
  const EvalReport shell = evaluateAgainstGroundTruth(occluder, field, around, 4096, 4);
  std::printf("parallel plates: in their planes near MAE %.4f (cap model %.4f), max %.3f, mean AO %.3f, %zu "
              "receivers; around near MAE %.4f (cap model %.4f), max %.3f, mean AO %.3f, %zu receivers\n",
              planes.fieldNear.mae, planes.capModelNear.mae, planes.fieldNear.max, planes.fieldNear.meanReference,
              planes.fieldNear.count, shell.fieldNear.mae, shell.capModelNear.mae, shell.fieldNear.max,
              shell.fieldNear.meanReference, shell.fieldNear.count);
  EXPECT_GT(planes.fieldNear.count, 100u);
  EXPECT_GT(shell.fieldNear.count, 100u);
  // Issue 14's targets: max 0.02, in the planes 0.01.
  EXPECT_LT(planes.fieldNear.mae, 0.005);
  EXPECT_LT(planes.fieldNear.max, 0.01);
  EXPECT_LT(shell.fieldNear.mae, 0.005);
  EXPECT_LT(shell.fieldNear.max, 0.02);
}

// Three plates of different sizes, offsets and thicknesses stacked (shelves): a layered sheet
// whose layers hide one another in every combination, against 4096-ray truth around them and
// in and near every plate's plane, any normal. Measured: near MAE 0.0009, max 0.005 (the cap
// model: 0.025, where its one cap stands for plates above and below).
TEST(Sheets, StackedPlatesHideOneAnother) {
  Mesh shelves;
  shelves.source = "shelves";
  struct Plate {
    double x, y, half, z, thickness;
  };
  for (const Plate& plate : {Plate{0.0, 0.0, 1.0, 0.0, 0.0}, Plate{0.3, -0.2, 0.5, 0.35, 0.004},
                             Plate{-0.2, 0.1, 0.8, 0.8, 0.0}}) {
    for (const double top : plate.thickness > 0.0 ? std::vector<double>{-0.5, 0.5} : std::vector<double>{0.0}) {
      const auto base = static_cast<std::uint32_t>(shelves.positions.size());
      const double z = plate.z + top * plate.thickness;
      shelves.positions.insert(shelves.positions.end(), {{plate.x - plate.half, plate.y - plate.half, z},
                                                         {plate.x + plate.half, plate.y - plate.half, z},
                                                         {plate.x + plate.half, plate.y + plate.half, z},
                                                         {plate.x - plate.half, plate.y + plate.half, z}});
      shelves.triangles.push_back({base, base + 1, base + 2});
      shelves.triangles.push_back({base, base + 2, base + 3});
    }
  }
  const FieldEvaluator field(bakeField(shelves, BakeSettings{}, test::openCl()));
  ASSERT_EQ(field.field().layers.size(), 3u);
  const RayTracedOccluder occluder(shelves);
  std::mt19937 random(15);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<ReceiverPoint> receivers;
  while (receivers.size() < 500) {
    ReceiverPoint r;
    const double z = receivers.size() % 3 == 0 ? (receivers.size() % 2 ? 0.35 : 0.8) + 0.002 * uniform(random)
                                               : 0.4 + 1.2 * uniform(random);
    r.position = glm::dvec3(1.8 * uniform(random), 1.8 * uniform(random), z);
    r.normal = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    // Not on a plate itself (a receiver there is the plate's own surface), nor in the 0.004
    // plate's plane within 0.05 of its rim, whose wall the layers leave out (by hand, with those
    // receivers kept: max error 0.061, 0.01 from the rim; docs/BAKE.md, "Layers").
    bool onPlate = false;
    for (const glm::dvec4 p : {glm::dvec4(0.0, 0.0, 1.0, 0.0), glm::dvec4(0.3, -0.2, 0.5, 0.35), glm::dvec4(-0.2, 0.1, 0.8, 0.8)}) {
      const double margin = p.w == 0.35 ? 0.05 : 0.01;
      onPlate |= std::fabs(z - p.w) < 0.01 && std::fabs(r.position.x - p.x) < p.z + margin &&
                 std::fabs(r.position.y - p.y) < p.z + margin;
    }
    if (!onPlate) receivers.push_back(r);
  }
  const EvalReport report = evaluateAgainstGroundTruth(occluder, field, receivers, 4096, 5);
  std::printf("stacked plates: near MAE %.4f (cap model %.4f), max %.3f, mean AO %.3f, %zu receivers\n",
              report.fieldNear.mae, report.capModelNear.mae, report.fieldNear.max, report.fieldNear.meanReference,
              report.fieldNear.count);
  EXPECT_GT(report.fieldNear.count, 200u);
  EXPECT_LT(report.fieldNear.mae, 0.005);
  EXPECT_LT(report.fieldNear.max, 0.02);
}

}  // namespace
}  // namespace aof
