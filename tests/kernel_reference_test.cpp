// The OpenCL kernels against the plain C++ double-precision reference path, on real meshes.
#include <aof/bake.h>
#include <aof/cube_map.h>
#include <aof/field_evaluator.h>
#include <aof/field_frame.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

// Small settings: the reference casts a ray per depth-cube texel per sample point.
BakeSettings smallSettings() {
  BakeSettings settings;
  settings.faceSize = 4;
  settings.sampling.radialSamples = 4;
  settings.sampling.coverageFaceSize = 16;
  return settings;
}

class KernelVsReference : public ::testing::TestWithParam<const char*> {};

// Coverage: both compute "the ray through the texel centre hits a triangle"; they may differ
// only where a texel centre lies within rounding of a triangle edge.
TEST_P(KernelVsReference, CoverageAgrees) {
  const Mesh mesh = loadMesh(test::sharedMesh(GetParam()));
  const FieldFrame frame = computeFieldFrame(mesh);
  const OccluderGeometry occluder = fieldOccluder(mesh, frame);
  const std::uint32_t cubeSize = 16;
  const CubeTexelTable table = makeCubeTexelTable(cubeSize);
  auto opencl = makeOpenClBackend("");
  auto reference = makeReferenceBackend();
  opencl->setOccluder(occluder, table);
  reference->setOccluder(occluder, table);
  std::mt19937 random(7);
  std::normal_distribution<double> gaussian;
  std::vector<double> points;
  for (int i = 0; i < 400; ++i) {
    const glm::dvec3 w = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double r = frame.r0(w) + 0.02 * std::pow(300.0, (i % 8) / 7.0);
    points.insert(points.end(), {r * w.x, r * w.y, r * w.z, r});
  }
  std::vector<double> got, expected;
  opencl->computeCoverage(points, got, true, {});
  reference->computeCoverage(points, expected, true, {});
  const double texelSolidAngleMax = texelSolidAngle(cubeSize * cubeSize / 2 + cubeSize / 2, cubeSize);
  double maxDifference = 0, meanDifference = 0, meanOmega = 0;
  std::size_t identical = 0;
  for (std::size_t i = 0; i < points.size() / 4; ++i) {
    const double difference = std::fabs(got[4 * i] - expected[4 * i]);
    maxDifference = std::max(maxDifference, difference);
    meanDifference += difference;
    meanOmega += expected[4 * i];
    identical += difference < 1e-4;
  }
  const std::size_t count = points.size() / 4;
  std::printf("%s: Omega differs by max %.5f sr, mean %.6f sr (mean Omega %.4f, %zu of %zu identical, texel %.5f sr)\n",
              GetParam(), maxDifference, meanDifference / count, meanOmega / count, identical, count,
              texelSolidAngleMax);
  // At most one texel centre on a triangle edge may round the other way; float sums of
  // ~1000 texel solid angles differ from double ones by ~1e-5 sr.
  EXPECT_LE(maxDifference, 1.01 * texelSolidAngleMax);
  EXPECT_LE(meanDifference / count, 0.01 * texelSolidAngleMax);
  EXPECT_GE(identical, count * 98 / 100);

  // The Embree peer computes the same quantity (texel-centre rays) in float.
  auto embree = makeEmbreeBackend();
  embree->setOccluder(occluder, table);
  std::vector<double> peer;
  embree->computeCoverage(points, peer, true, {});
  std::size_t peerIdentical = 0;
  for (std::size_t i = 0; i < count; ++i) {
    EXPECT_LE(std::fabs(peer[4 * i] - expected[4 * i]), 1.01 * texelSolidAngleMax) << "point " << i;
    peerIdentical += std::fabs(peer[4 * i] - expected[4 * i]) < 1e-4;
  }
  EXPECT_GE(peerIdentical, count * 98 / 100);
}

// The whole bake: fields from both paths predict the same occlusion near the occluder.
TEST_P(KernelVsReference, FieldsAgree) {
  const Mesh mesh = loadMesh(test::sharedMesh(GetParam()));
  auto opencl = makeOpenClBackend("");
  auto reference = makeReferenceBackend();
  const FieldEvaluator a(bakeField(mesh, smallSettings(), *opencl));
  const FieldEvaluator b(bakeField(mesh, smallSettings(), *reference));
  const FieldFrame frame = computeFieldFrame(mesh);
  std::mt19937 random(11);
  std::normal_distribution<double> gaussian;
  double maxDifference = 0, meanDifference = 0, meanAo = 0;
  const int count = 2000;
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 w = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const glm::dvec3 n = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    const double r = frame.r0(w) + 0.05 + 2.0 * (i % 10) / 10.0;
    const glm::dvec3 x = frame.centre + frame.boundingRadius * r * w;
    const double difference = std::fabs(a.occlusion(x, n) - b.occlusion(x, n));
    maxDifference = std::max(maxDifference, difference);
    meanDifference += difference;
    meanAo += b.occlusion(x, n);
  }
  std::printf("%s: A differs by max %.5f, mean %.6f (mean A %.4f)\n", GetParam(), maxDifference, meanDifference / count,
              meanAo / count);
  // Same samples to ~1e-5 sr, fitted in float vs double. Levenberg-Marquardt stops where
  // float can no longer resolve a decrease, earlier than double in ill-conditioned texels.
  // Measured with the default's footprint (supersampling 2, filter 0.25): max 7.0e-3 (beetle,
  // one point), mean 3.4e-5 (beetle) or less. Before it, at supersampling 1 and filter 0.65:
  // max 9.5e-4 (woody), mean 1e-5 or less; with the narrower
  // filter of 0.5 the max was 8.8e-3 (beetle, one point), with supersampling 2 1.4e-3; with
  // levels of detail by distance 5.6e-3 (beetle: its coverage identical at all 384 sample
  // points, the fit of one texel stopping elsewhere); woody, a sheet, 5.1e-4. The mean is the
  // sharp check: a kernel bug moves it by orders of magnitude. With format version 6's second
  // drift (nine direction unknowns, whose C1 and C2 columns nearly coincide far out): spot max
  // 9.4e-3, mean 6.4e-5 (a few texels stopping elsewhere), the other meshes 6e-6 or less; with
  // the work-group layout's coverage (KernelVsReference.WorkGroupLayout) beetle's max 1.2e-2.
  // With the direction fit's normal equations built from the projector (one rounding per term
  // where three outer products summed) and Levenberg-Marquardt stopping at a relative gain of
  // 1e-6: max 4.9e-4 (beetle, work-group layout), mean 8e-6 or less.
  EXPECT_LT(maxDifference, 1e-2);
  EXPECT_LT(meanDifference / count, 3e-5);
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, KernelVsReference,
                         ::testing::Values("spot.obj", "beetle.obj", "woody.obj", "suzanne.obj", "teapot.obj",
                                           "homer.obj"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

}  // namespace
}  // namespace aof
