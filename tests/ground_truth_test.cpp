// Ray-traced ground truth: converges on the sphere's analytic AO, gives the exact Omega and
// Upsilon, and evaluation is deterministic.
#include <aof/bake.h>
#include <aof/error.h>
#include <aof/accuracy.h>
#include <aof/field_frame.h>
#include <aof/ground_truth.h>
#include "util/kernel_math.h"
#include <aof/receiver_sets.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "test_support.h"

namespace aof {
namespace {

constexpr double kPi = 3.141592653589793;

struct SphereReceiver {
  glm::dvec3 position, normal;
  double Omega, ao;  // analytic
};

std::vector<SphereReceiver> sphereReceivers(int count) {
  std::mt19937 random(5);
  std::normal_distribution<double> gaussian;
  auto unit = [&] { return glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random))); };
  std::vector<SphereReceiver> receivers;
  for (int i = 0; i < count; ++i) {
    const double d = 1.05 + 2.0 * (i % 8) / 7.0;
    const glm::dvec3 w = unit(), n = unit();
    const double Omega = 2.0 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / (d * d)));
    receivers.push_back({d * w, n, Omega, mathd::aofAcap(Omega, glm::dot(n, -w))});
  }
  return receivers;
}

TEST(GroundTruth, ConvergesOnTheSphereAnalyticAo) {
  const RayTracedOccluder sphere(loadMesh("builtin:sphere:subdivisions=5"));
  const auto receivers = sphereReceivers(200);
  double previous = INFINITY;
  for (int rays : {16, 64, 256, 1024}) {
    double error = 0, meanAo = 0;
    for (std::size_t i = 0; i < receivers.size(); ++i) {
      error +=
          std::fabs(sphere.ambientOcclusion(receivers[i].position, receivers[i].normal, rays, i) - receivers[i].ao);
      meanAo += receivers[i].ao;
    }
    error /= receivers.size();
    std::printf("%5d rays: mean |A - analytic| %.5f (mean analytic A %.4f)\n", rays, error, meanAo / receivers.size());
    EXPECT_LT(error, previous) << rays << " rays";
    previous = error;
  }
  EXPECT_LT(previous, 0.002);  // measured 0.0013 at 1024 rays
}

TEST(GroundTruth, ExactOmegaAndUpsilonMakeTheCapModelExactForASphere) {
  const RayTracedOccluder sphere(loadMesh("builtin:sphere:subdivisions=5"));
  double omegaError = 0, upsilonError = 0, capError = 0;
  const auto receivers = sphereReceivers(100);
  for (std::size_t i = 0; i < receivers.size(); ++i) {
    const SolidAngle exact = sphere.solidAngle(receivers[i].position, 4096, i);
    omegaError += std::fabs(exact.Omega - receivers[i].Omega) / receivers.size();
    upsilonError += std::acos(std::clamp(glm::dot(exact.Upsilon, -glm::normalize(receivers[i].position)), -1.0, 1.0)) /
                    receivers.size();
    capError += std::fabs(mathd::aofAcap(exact.Omega, glm::dot(receivers[i].normal, exact.Upsilon)) - receivers[i].ao) /
                receivers.size();
  }
  std::printf("4096 rays: mean |Omega error| %.5f sr, mean Upsilon angle %.5f rad, mean cap-model A error %.5f\n",
              omegaError, upsilonError, capError);
  EXPECT_LT(omegaError, 0.012);  // measured 0.0074 sr: Monte Carlo noise of 4096 rays
  EXPECT_LT(upsilonError, 0.01);
  EXPECT_LT(capError, 0.0015);  // measured 0.0007
}

TEST(GroundTruth, PointSetsLieWhereTheySay) {
  const Mesh mesh = loadMesh(test::sharedMesh("spot.obj"));
  const FieldFrame frame = computeFieldFrame(mesh);
  double lowest = INFINITY;
  for (const auto& p : mesh.positions) lowest = std::min(lowest, p.y);
  for (const auto& p : makeReceiverSet(mesh, ReceiverSet::Ground, 200, 3)) {
    EXPECT_LT(p.position.y, lowest);
    EXPECT_EQ(p.normal, glm::dvec3(0, 1, 0));
  }
  for (const auto& p : makeReceiverSet(mesh, ReceiverSet::Shell, 200, 3)) {
    const glm::dvec3 x = frame.toField(p.position);
    EXPECT_GE(glm::length(x), frame.r0(glm::normalize(x)) + 0.0199);
    EXPECT_NEAR(glm::length(p.normal), 1.0, 1e-12);
  }
  EXPECT_EQ(makeReceiverSet(mesh, ReceiverSet::Shell, 50, 9)[17].text, makeReceiverSet(mesh, ReceiverSet::Shell, 50, 9)[17].text);
  const double R = frame.boundingRadius;
  double farthest = 0.0;
  for (const auto& p : makeReceiverSet(mesh, ReceiverSet::Contact, 500, 3)) {
    EXPECT_NEAR(p.position.y, lowest - 0.01 * R, 1e-12 * R);
    const double across = glm::length(glm::dvec2(p.position.x - frame.centre.x, p.position.z - frame.centre.z));
    EXPECT_LE(across, 1.2 * R);
    farthest = std::max(farthest, across);
    EXPECT_EQ(p.normal, glm::dvec3(0, 1, 0));
  }
  EXPECT_GT(farthest, 1.1 * R);  // the whole disc, not a part of it
  for (const auto& p : makeReceiverSet(mesh, ReceiverSet::Outer, 500, 3)) {
    const double distance = glm::length(p.position - frame.centre);
    EXPECT_GE(distance, 1.05 * R * (1 - 1e-12));
    EXPECT_LE(distance, 1.6 * R * (1 + 1e-12));
    EXPECT_NEAR(glm::length(p.normal), 1.0, 1e-12);
  }
  EXPECT_EQ(parseReceiverSet("contact"), ReceiverSet::Contact);
  EXPECT_EQ(parseReceiverSet("outer"), ReceiverSet::Outer);
  EXPECT_THROW(parseReceiverSet("inner"), Error);
}

TEST(GroundTruth, ErrorStatsOfSignedDifferences) {
  const ErrorStats s = errorStats({-0.1, 0.3, 0.0, -0.2}, {0.5, 0.5, 0.2, 0.2});
  EXPECT_EQ(s.count, 4u);
  EXPECT_NEAR(s.mae, 0.15, 1e-15);
  EXPECT_NEAR(s.bias, 0.0, 1e-15);
  EXPECT_NEAR(s.rmse, std::sqrt(0.14 / 4), 1e-15);
  EXPECT_NEAR(s.max, 0.3, 1e-15);
  EXPECT_NEAR(s.p95, 0.3, 1e-15);
  EXPECT_NEAR(s.meanReference, 0.35, 1e-15);
  EXPECT_NEAR(errorStats({-0.1, -0.3}, {0.5, 0.5}).bias, -0.2, 1e-15);
}

// The ground truth's noise estimate (two independent ray sets per receiver) against its
// actual error on the sphere, where the analytic AO is known.
TEST(GroundTruth, NoiseEstimateMatchesTheActualErrorOnTheSphere) {
  const Mesh mesh = loadMesh("builtin:sphere:subdivisions=5");
  const RayTracedOccluder sphere(mesh);
  const auto receivers = sphereReceivers(400);
  std::vector<ReceiverPoint> points;
  for (const auto& r : receivers) {
    ReceiverPoint p;
    p.position = r.position;
    p.normal = r.normal;
    points.push_back(p);
  }
  BakeSettings settings;
  settings.faceSize = 4;
  settings.sampling.radialSamples = 3;
  auto backend = makeOpenClBackend("");
  const FieldEvaluator field(bakeField(mesh, settings, *backend));  // not looked at here
  for (int rays : {64, 256}) {
    EvalReport report = evaluateAgainstGroundTruth(sphere, field, points, rays, 3);
    double actual = 0.0;
    std::size_t near = 0;
    for (std::size_t i = 0; i < receivers.size(); ++i) {
      if (report.points[i].reference < report.nearThreshold) continue;
      actual += std::fabs(report.points[i].reference - receivers[i].ao);
      ++near;
    }
    actual /= near;
    std::printf("%d rays: estimated ground-truth noise %.5f, actual mean |A - analytic| %.5f (%zu near)\n", rays,
                report.groundTruthNoiseNear, actual, near);
    EXPECT_GT(report.groundTruthNoiseNear, 0.7 * actual) << rays;
    EXPECT_LT(report.groundTruthNoiseNear, 1.3 * actual) << rays;
  }
}

TEST(GroundTruth, EvalIsStableAcrossRunsAndTheSphereCapModelErrorIsNoise) {
  const Mesh sphere = loadMesh("builtin:sphere");
  BakeSettings settings;
  settings.faceSize = 8;
  settings.sampling.radialSamples = 6;
  auto backend = makeOpenClBackend("");
  const FieldEvaluator field(bakeField(sphere, settings, *backend));
  const RayTracedOccluder occluder(sphere);
  const auto points = makeReceiverSet(sphere, ReceiverSet::Shell, 300, 4);
  const EvalReport first = evaluateAgainstGroundTruth(occluder, field, points, 256, 1);
  const EvalReport second = evaluateAgainstGroundTruth(occluder, field, points, 256, 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(first.points[i].reference, second.points[i].reference);
    ASSERT_EQ(first.points[i].capModel, second.points[i].capModel);
  }
  std::printf(
      "sphere shell, 256 rays: cap model MAE %.4f (near: %.4f over %zu points, mean AO %.3f), field MAE near %.4f\n",
      first.capModel.mae, first.capModelNear.mae, first.capModelNear.count, first.capModelNear.meanReference,
      first.fieldNear.mae);
  // The cap model is exact for a sphere: what remains is Monte Carlo noise of 256 rays.
  EXPECT_LT(first.capModelNear.mae, 0.012);  // measured 0.008
  EXPECT_GT(first.capModelNear.count, 50u);
}

}  // namespace
}  // namespace aof
