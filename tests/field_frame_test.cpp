// The field frame: centre inside the hull, r0 from the hull, invariance to scale and offset,
// degenerate (flat) occluders.
#include <aof/error.h>
#include <aof/field_frame.h>

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace aof {
namespace {

TEST(FieldFrame, BoxHasItsCentreAndExactHullDistances) {
  const Mesh box = loadMesh("builtin:box:x=2,y=2,z=2");
  const FieldFrame frame = computeFieldFrame(box);
  EXPECT_NEAR(glm::length(frame.centre), 0.0, 1e-12);
  EXPECT_NEAR(frame.boundingRadius, std::sqrt(3.0), 1e-12);
  EXPECT_FALSE(frame.hull.degenerate);
  // Field units: the box's half side is 1/sqrt(3) bounding radii.
  EXPECT_NEAR(frame.r0({1, 0, 0}), 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(frame.r0({0, -1, 0}), 1.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(frame.r0(glm::normalize(glm::dvec3(1, 1, 1))), 1.0, 1e-12);
  EXPECT_NEAR(frame.r0(glm::normalize(glm::dvec3(1, 1, 0))), std::sqrt(2.0 / 3.0), 1e-12);
}

TEST(FieldFrame, SphereHullIsNearlyTheUnitSphere) {
  const FieldFrame frame = computeFieldFrame(loadMesh("builtin:sphere"));
  for (const glm::dvec3 w : {glm::dvec3(1, 0, 0), glm::normalize(glm::dvec3(0.3, -0.5, 0.8))}) {
    EXPECT_GT(frame.r0(w), 0.995);
    EXPECT_LE(frame.r0(w), 1.0 + 1e-12);
  }
}

TEST(FieldFrame, InvariantToScaleAndOffset) {
  const Mesh mesh = loadMesh(test::sharedMesh("spot.obj"));
  const FieldFrame reference = computeFieldFrame(mesh);
  for (const double scale : {1e-4, 1e4}) {
    Mesh moved = mesh;
    const glm::dvec3 offset(1e6, -1e6, 5e5);
    for (auto& p : moved.positions) p = p * scale + offset;
    const FieldFrame frame = computeFieldFrame(moved);
    EXPECT_NEAR(frame.boundingRadius / scale, reference.boundingRadius, 1e-6 * reference.boundingRadius);
    EXPECT_LT(glm::length((frame.centre - offset) / scale - reference.centre), 1e-6 * reference.boundingRadius);
    for (const glm::dvec3 w : {glm::dvec3(0, 1, 0), glm::normalize(glm::dvec3(1, -2, 0.5))})
      EXPECT_NEAR(frame.r0(w), reference.r0(w), 1e-5) << "scale " << scale;
  }
}

TEST(FieldFrame, FlatOccluderIsDegenerateWithZeroR0) {
  const Mesh woody = loadMesh(test::sharedMesh("woody.obj"));
  const FieldFrame frame = computeFieldFrame(woody);
  EXPECT_TRUE(frame.hull.degenerate);
  EXPECT_EQ(frame.r0({0, 0, 1}), 0.0);
  EXPECT_EQ(frame.r0(glm::normalize(glm::dvec3(1, 1, 0))), 0.0);
  EXPECT_NEAR(frame.centre.z, 0.0, 1e-9);  // in the occluder's plane
  double farthest = 0.0;
  for (const auto& p : woody.positions) farthest = std::max(farthest, glm::length(p - frame.centre));
  EXPECT_NEAR(frame.boundingRadius, farthest, 1e-9 * farthest);
}

TEST(FieldFrame, ZeroExtentMeshIsAnInputError) {
  Mesh point;
  point.source = "point.obj";
  point.positions = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
  point.triangles = {{0, 1, 2}};
  EXPECT_THROW(computeFieldFrame(point), Error);
}

}  // namespace
}  // namespace aof
