// The CPU evaluator of the run-time formula, on synthetic fields with known answers.
#include <aof/field_evaluator.h>
#include "util/kernel_math.h"

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

namespace aof {
namespace {

// Every texel: Omega = 1 / c everywhere, r0 fixed, C0 at the centre.
Field uniformField(float c, float r0) {
  Field field;
  field.faceSize = 4;
  field.centre = {10.0, 20.0, 30.0};
  field.boundingRadius = 2.0;
  field.rNear = 6.0f;
  field.rFar = 8.0f;
  field.A0 = 0.9f;
  field.p = 2.0f;
  for (std::uint32_t t = 0; t < field.texelCount(); ++t) {
    field.abcr0.insert(field.abcr0.end(), {0.0f, 0.0f, c, r0});
    field.C0.insert(field.C0.end(), {0.0f, 0.0f, 0.0f});
    field.C1.insert(field.C1.end(), {0.0f, 0.0f, 0.0f});
    field.d.push_back(0.0f);
    field.e.push_back(0.0f);
    field.C2.insert(field.C2.end(), {0.0f, 0.0f, 0.0f});
  }
  return field;
}

glm::dvec3 world(const Field& field, const glm::dvec3& local) { return field.centre + field.boundingRadius * local; }

TEST(Evaluate, OutsideTheHullIsTheCapModel) {
  const Field field = uniformField(1.0f, 0.5f);
  const FieldEvaluator evaluator(field);
  const glm::dvec3 w = glm::normalize(glm::dvec3(0.2, -0.9, 0.4));
  // Upsilon = normalize(C0 - r w) = -w; facing the occluder: cos(beta) = 1.
  EXPECT_NEAR(evaluator.occlusion(world(field, 2.0 * w), -w), mathd::aofAcap(1.0, 1.0), 1e-6);
  const glm::dvec3 tilted = glm::normalize(-w + glm::dvec3(0.5, 0.0, 0.5) - glm::dot(glm::dvec3(0.5, 0.0, 0.5), w) * w);
  EXPECT_NEAR(evaluator.occlusion(world(field, 2.0 * w), tilted), mathd::aofAcap(1.0, glm::dot(tilted, -w)), 1e-6);
  EXPECT_EQ(evaluator.occlusion(world(field, 2.0 * w), w), 0.0f);  // facing away from a small cap
}

TEST(Evaluate, FadesBetweenRNearAndRFarAndIsZeroBeyond) {
  const Field field = uniformField(1.0f, 0.5f);
  const FieldEvaluator evaluator(field);
  const glm::dvec3 w(0.0, 1.0, 0.0);
  const double full = mathd::aofAcap(1.0, 1.0);
  for (double r : {6.5, 7.0, 7.9}) {
    const double t = (r - 6.0) / 2.0;
    EXPECT_NEAR(evaluator.occlusion(world(field, r * w), -w), full * (1.0 - t * t * (3.0 - 2.0 * t)), 1e-6) << r;
  }
  EXPECT_NEAR(evaluator.occlusion(world(field, 5.99 * w), -w), full, 1e-6);
  EXPECT_EQ(evaluator.occlusion(world(field, 8.0 * w), -w), 0.0f);
  EXPECT_EQ(evaluator.occlusion(world(field, 1e6 * w), -w), 0.0f);
}

TEST(Evaluate, InsideTheHullBlendsTowardsA0Continuously) {
  const Field field = uniformField(1.0f, 0.5f);
  const FieldEvaluator evaluator(field);
  const glm::dvec3 w = glm::normalize(glm::dvec3(1.0, 1.0, -1.0));
  const double atHull = mathd::aofAcap(1.0, 1.0);
  EXPECT_NEAR(evaluator.occlusion(world(field, 0.4999 * w), -w), evaluator.occlusion(world(field, 0.5001 * w), -w),
              1e-3);
  const double t = std::pow(0.25 / 0.5, 2.0);
  EXPECT_NEAR(evaluator.occlusion(world(field, 0.25 * w), -w), t * atHull + (1.0 - t) * 0.9, 1e-6);
  EXPECT_NEAR(evaluator.occlusion(field.centre, {0.0, 0.0, 1.0}), 0.9, 1e-6);  // r = 0: A0
}

// Bilinear filtering reproduces a function linear in face coordinates, with GL's orientation.
TEST(Evaluate, BilinearFilteringFollowsGlTexelLayout) {
  Field field = uniformField(1.0f, 0.5f);
  const std::uint32_t size = field.faceSize;
  for (std::uint32_t t = 0; t < field.texelCount(); ++t) {
    const std::uint32_t inFace = t % (size * size);
    const float u = mathf::aofTexelCentreCoord(inFace % size, size),
                v = mathf::aofTexelCentreCoord(inFace / size, size);
    field.abcr0[4 * t + 0] = 0.3f + 0.1f * u;
    field.abcr0[4 * t + 1] = -0.2f + 0.05f * v;
  }
  const FieldEvaluator evaluator(field);
  // +Z face: sc = x, tc = -y. Direction (0.3, -0.2, 1): u = 0.3, v = 0.2.
  const auto values = evaluator.sample({0.3f, -0.2f, 1.0f});
  EXPECT_NEAR(values[0], 0.3f + 0.1f * 0.3f, 1e-6);
  EXPECT_NEAR(values[1], -0.2f + 0.05f * 0.2f, 1e-6);
}

// Seamless filtering: across a cube edge the filtered value is continuous.
TEST(Evaluate, SeamlessAcrossCubeEdgesAndCorners) {
  Field field = uniformField(1.0f, 0.5f);
  for (std::uint32_t t = 0; t < field.texelCount(); ++t) {
    float x, y, z;
    mathf::aofTexelDirection(t, field.faceSize, &x, &y, &z);
    field.abcr0[4 * t + 0] = 0.5f + 0.3f * x + 0.2f * y - 0.1f * z;  // smooth over the sphere
  }
  const FieldEvaluator evaluator(field);
  auto valueAt = [&](glm::vec3 d) { return evaluator.sample(d)[0]; };
  const float eps = 1e-4f;
  // The +X / +Z edge, the +X / +Y edge, and the +X +Y +Z corner.
  EXPECT_NEAR(valueAt({1.0f, 0.3f, 1.0f - eps}), valueAt({1.0f - eps, 0.3f, 1.0f}), 1e-3);
  EXPECT_NEAR(valueAt({1.0f, 1.0f - eps, -0.6f}), valueAt({1.0f - eps, 1.0f, -0.6f}), 1e-3);
  EXPECT_NEAR(valueAt({1.0f, 1.0f - eps, 1.0f - eps}), valueAt({1.0f - eps, 1.0f, 1.0f - eps}), 1e-3);
  EXPECT_NEAR(valueAt({1.0f - eps, 1.0f - eps, 1.0f}), valueAt({1.0f, 1.0f - eps, 1.0f - eps}), 1e-3);
}

}  // namespace
}  // namespace aof
