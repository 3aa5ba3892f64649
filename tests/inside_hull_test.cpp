// Inside the convex hull (issue 19 item 2): receivers inside an open occluder's hull (under
// the beetle's body, inside the teapot, inside a bowl) against ray-traced truth. There the
// field blends towards the constant A0 (METHOD.md, "Inside the convex hull"), and the test
// shows that a wrong A0 would not pass.
#include <aof/bake.h>
#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include <aof/ground_truth.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

struct InsideError {
  double mae = 0.0, bias = 0.0, meanAo = 0.0;
  std::size_t points = 0;
};

// Receivers at 0.3 to 0.95 of the way from o to the hull, random normals, not enclosed by
// the mesh (ray-traced Omega below 98% of the sphere), where the true A is at least 0.02.
InsideError insideError(const Mesh& mesh, const FieldEvaluator& field, const RayTracedOccluder& truth,
                        const FieldFrame& frame) {
  std::mt19937 random(11);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> uniform(0.3, 0.95);
  auto unit = [&] { return glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))); };
  InsideError e;
  for (int i = 0; i < 400; ++i) {
    const glm::dvec3 w = unit(), n = unit();
    const double r0 = frame.r0(w), t = uniform(random);
    if (r0 < 0.05) continue;
    const glm::dvec3 x = frame.centre + frame.boundingRadius * t * r0 * w;
    if (truth.solidAngle(x, 256, 7 + i).Omega > 0.98 * 4 * kPi) continue;  // inside closed material
    const double exact = truth.ambientOcclusion(x, n, 1024, 100 + i);
    if (exact < 0.02) continue;
    const double difference = field.occlusion(x, n) - exact;
    e.mae += std::fabs(difference);
    e.bias += difference;
    e.meanAo += exact;
    ++e.points;
  }
  if (e.points) e.mae /= e.points, e.bias /= e.points, e.meanAo /= e.points;
  (void)mesh;
  return e;
}

TEST(InsideHull, OpenOccludersAgreeWithRayTracedTruth) {
  // The inside model is METHOD.md's blend towards one constant: far from the truth inside an
  // open shell (too light: a receiver under the beetle's body or at a bowl's bottom facing
  // down sees the occluder all round, A0 is an average over all normals). Pinned as
  // measured: MAE at most 1.3x, bias within 0.05 of it; A0 = 1 (beetle A0 0.52, bowl 0.68)
  // moves the bias by +0.28 and +0.19.
  struct Case {
    Mesh mesh;
    double mae, bias;  // measured
  };
  std::vector<Case> cases;
  cases.push_back({loadMesh(test::sharedMesh("beetle.obj")), 0.1910, -0.0881});
  cases.push_back({loadMesh(test::sharedMesh("teapot.obj")), 0.2244, -0.1672});
  cases.push_back({test::hemisphericalBowl(24, 64), 0.2737, -0.1358});
  for (const Case& c : cases) {
    const FieldFrame frame = computeFieldFrame(c.mesh);
    const Field baked = bakeField(c.mesh, BakeSettings{}, test::openCl());
    const RayTracedOccluder truth(c.mesh);
    const InsideError e = insideError(c.mesh, FieldEvaluator(baked), truth, frame);
    Field wrongA0 = baked;  // a plausible bug: the inside constant taken as a closed occluder's
    wrongA0.A0 = 1.0f;
    const InsideError mutated = insideError(c.mesh, FieldEvaluator(wrongA0), truth, frame);
    std::printf("%-10s inside the hull: MAE %.4f, bias %+.4f (mean AO %.3f, %zu points, A0 %.3f); with A0 = 1: MAE "
                "%.4f, bias %+.4f\n",
                c.mesh.source.c_str(), e.mae, e.bias, e.meanAo, e.points, baked.A0, mutated.mae, mutated.bias);
    EXPECT_GE(e.points, 40u) << c.mesh.source;
    EXPECT_LT(e.mae, 1.3 * c.mae) << c.mesh.source;
    EXPECT_NEAR(e.bias, c.bias, 0.05) << c.mesh.source;
    if (baked.A0 < 0.8f) {
      EXPECT_TRUE(!(mutated.mae < 1.3 * c.mae) || std::fabs(mutated.bias - c.bias) > 0.05)
          << c.mesh.source << ": A0 = 1 would pass";
    }
  }
}

}  // namespace
}  // namespace aof
