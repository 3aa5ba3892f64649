// A sphere occluder has exact answers: Omega = 2 pi (1 - sqrt(1 - R^2/d^2)) and Upsilon
// pointing at its centre, so the cap model is exact and every error is the bake's.
#include <aof/bake.h>
#include <aof/field_evaluator.h>
#include <aof/field_io.h>
#include "util/kernel_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

// The unit sphere's exact AO at d radii from its centre, for a normal whose cosine with the
// direction to the centre is `cosine`: the cap of its solid angle.
double sphereOcclusion(double d, double cosine) {
  const double Omega = 2.0 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / (d * d)));
  return mathd::aofAcap(Omega, cosine);
}

struct ErrorSummary {
  double maxError = 0, meanError = 0, meanAo = 0;
  std::size_t points = 0;
};

// Receivers at the given distances d (in sphere radii, one receiver each) with random
// directions and normals, against the exact AO.
ErrorSummary compareWithAnalytic(const FieldEvaluator& evaluator, double sphereRadius, const glm::dvec3& centre,
                                 const std::vector<double>& distances, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> gaussian;
  auto randomUnit = [&] { return glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))); };
  ErrorSummary summary;
  for (const double d : distances) {
    const glm::dvec3 w = randomUnit(), n = randomUnit();
    // The field's lengths are in bounding radii; the icosphere's bounding radius is R.
    const double expected =
        sphereOcclusion(d, glm::dot(n, -w)) * mathd::aofFade(d, evaluator.field().rNear, evaluator.field().rFar);
    const double error = std::fabs(evaluator.occlusion(centre + d * sphereRadius * w, n) - expected);
    summary.maxError = std::max(summary.maxError, error);
    summary.meanError += error;
    summary.meanAo += expected;
    ++summary.points;
  }
  summary.meanError /= summary.points;
  summary.meanAo /= summary.points;
  return summary;
}

// 400 receivers at each of several distances, from 1.02 to 7 radii.
ErrorSummary compareWithAnalytic(const FieldEvaluator& evaluator, double sphereRadius, const glm::dvec3& centre) {
  std::vector<double> distances;
  for (const double d : {1.02, 1.1, 1.3, 1.6, 2.0, 3.0, 4.5, 7.0}) distances.insert(distances.end(), 400, d);
  return compareWithAnalytic(evaluator, sphereRadius, centre, distances, 1234);
}

// Issue 13's sphere bar: 4000 receivers between 1.1 and 2 radii (uniform in distance).
ErrorSummary barSet(const FieldEvaluator& evaluator, double sphereRadius, const glm::dvec3& centre) {
  std::mt19937 random(4321);
  std::uniform_real_distribution<double> distance(1.1, 2.0);
  std::vector<double> distances(4000);
  for (double& d : distances) d = distance(random);
  return compareWithAnalytic(evaluator, sphereRadius, centre, distances, 4322);
}

TEST(BakeSphere, OpenClBakeMatchesTheAnalyticSphereAtDefaultSettings) {
  Mesh sphere = loadMesh("builtin:sphere");
  const glm::dvec3 centre(3.0, -2.0, 5.0);
  const double radius = 2.5;
  for (auto& p : sphere.positions) p = centre + radius * p;
  auto backend = makeOpenClBackend("");
  BakeStats stats;
  const Field field = bakeField(sphere, BakeSettings{}, *backend, &stats);
  EXPECT_EQ(stats.emptyTexels, 0u);
  EXPECT_NEAR(field.A0, 1.0, 1e-3) << "the centre of a closed sphere sees it all around";

  const FieldEvaluator halfField(decodeField(encodeField(field, PayloadFormat::Float16), "fp16"));
  const ErrorSummary fp32 = compareWithAnalytic(FieldEvaluator(field), radius, centre);
  const ErrorSummary fp16 = compareWithAnalytic(halfField, radius, centre);
  std::printf(
      "sphere, %zu receivers (mean analytic AO %.4f): fp32 max error %.4f, mean %.5f; fp16 max %.4f, mean %.5f\n",
      fp32.points, fp32.meanAo, fp32.maxError, fp32.meanError, fp16.maxError, fp16.meanError);
  // Bounds: the quadratic 1/Omega model cannot follow the sphere's 1/Omega exactly close to
  // the surface (Omega -> 2 pi with infinite slope), which sets the maximum; depth-cube
  // texel quantisation and the low-pass filter add the rest. The Omega fit weighs samples by
  // how much they move A (aofOmegaSensitivity), so the nearest samples, Omega close to 2 pi,
  // count less: that lowered the mean and raised the maximum (at 1.02 radii, tilted).
  // Measured on PoCL: max 0.0186, mean 0.00216 (mean AO 0.139; face 16 with a 48 depth cube:
  // max 0.0174; format version 5's model: max 0.0242, mean 0.00265), most of the maximum at
  // 1.02 radii.
  // The bar holds for the payload `aof bake` writes (fp16) as for the field baked.
  for (const auto& [name, evaluator] : {std::pair{"fp32", FieldEvaluator(field)}, std::pair{"fp16", halfField}}) {
    const ErrorSummary bar = barSet(evaluator, radius, centre);
    std::printf("sphere, issue 13's bar set (1.1-2 radii, %zu receivers, mean AO %.4f), %s: max error %.4f, mean %.5f\n",
                bar.points, bar.meanAo, name, bar.maxError, bar.meanError);
    // Measured on PoCL: max 0.0095, mean 0.00127 (mean AO 0.138; face 16 with a 48 depth cube:
    // max 0.0097, mean 0.00127; format version 5's model: max 0.0071, mean 0.00141); the bar:
    // 0.01 and 0.002.
    EXPECT_LT(bar.maxError, 0.01) << name;
    EXPECT_LT(bar.meanError, 0.002) << name;
  }
  EXPECT_LT(fp32.maxError, 0.025);
  EXPECT_LT(fp32.meanError, 0.004);
  EXPECT_LT(std::fabs(fp16.meanError - fp32.meanError), 0.002);
  EXPECT_LT(fp16.maxError, fp32.maxError + 0.01);
}

// The sweep's roughness probe (bench/sweep.py, roughness_probe): texel-scale blotches, which
// errors averaged over scattered receivers miss. The unit sphere's default field on a 161 x 161
// grid of the plane 1.3 below its centre, facing up; roughness is 1000 x the RMS of the
// discrete Laplacian of (field - exact) where the exact AO is at least 0.02. The sweep keeps
// settings above 0.05 off its front; issue 13 asks for no rougher than the default it was filed
// against (0.0448 by bench/roughness.py on that build). Measured on PoCL: 0.0441 (face 20
// with a 48 depth cube and filter 0.25: 0.061; face 16 with those: 0.0438; one fine
// texel, whose direction fits the texel's own radial line leaves free: 0.241).
TEST(BakeSphere, DefaultFieldIsSmoothOnTheGround) {
  const Mesh sphere = loadMesh("builtin:sphere");
  auto backend = makeOpenClBackend("");
  const FieldEvaluator field(bakeField(sphere, BakeSettings{}, *backend));
  constexpr int n = 161;
  std::vector<double> error(n * n), exact(n * n);
  const glm::dvec3 up(0.0, 1.0, 0.0);
  for (int row = 0; row < n; ++row)
    for (int column = 0; column < n; ++column) {
      const glm::dvec3 p(-2.0 + 4.0 * column / (n - 1), -1.3, -2.0 + 4.0 * row / (n - 1));
      const double d = glm::length(p);
      exact[row * n + column] = sphereOcclusion(d, glm::dot(up, -p / d));
      error[row * n + column] = field.occlusion(p, up) - exact[row * n + column];
    }
  double sum = 0.0;
  std::size_t count = 0;
  for (int row = 1; row + 1 < n; ++row)
    for (int column = 1; column + 1 < n; ++column) {
      const int i = row * n + column;
      if (exact[i] < 0.02) continue;
      const double laplacian = 4.0 * error[i] - error[i - 1] - error[i + 1] - error[i - n] - error[i + n];
      sum += laplacian * laplacian;
      ++count;
    }
  ASSERT_GT(count, 10000u);
  const double roughness = 1000.0 * std::sqrt(sum / count);
  std::printf("sphere default field, roughness on the ground 1.3 below: %.4f over %zu grid points\n", roughness, count);
  EXPECT_LT(roughness, 0.046);
}

}  // namespace
}  // namespace aof
