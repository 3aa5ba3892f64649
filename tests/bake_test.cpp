// Bake properties that hold for any occluder: every shared mesh bakes to a finite, non-empty
// field; the result does not depend on batching; the same input gives the same bytes.
#include <aof/bake.h>
#include <aof/error.h>
#include <aof/evaluate.h>
#include <aof/field_frame.h>
#include <aof/field_io.h>

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace aof {
namespace {

BakeSettings quickSettings() {
  BakeSettings settings;
  settings.faceSize = 4;
  settings.sampling.radialSamples = 3;
  settings.sampling.coverageFaceSize = 8;
  return settings;
}

TEST(Bake, EverySharedMeshBakesToAFiniteField) {
  auto backend = makeOpenClBackend("");
  for (const char* name : {"stanford-bunny.obj", "spot.obj", "cow.obj", "teapot.obj", "suzanne.obj", "fandisk.obj",
                           "rocker-arm.obj", "homer.obj", "beetle.obj", "woody.obj"}) {
    const Mesh mesh = loadMesh(test::sharedMesh(name));
    BakeStats stats;
    const Field field = bakeField(mesh, quickSettings(), *backend, &stats);
    EXPECT_LT(stats.emptyTexels, stats.storedTexels / 2) << name;
    for (float v : field.abcr0) ASSERT_TRUE(std::isfinite(v)) << name;
    for (float v : field.C0) ASSERT_TRUE(std::isfinite(v)) << name;
    // Encodes in both formats (fp16 range included) and reads back.
    EXPECT_NO_THROW(decodeField(encodeField(field, PayloadFormat::Float16), name));
    // Receivers just outside the hull, facing the centre, see the occluder.
    const FieldEvaluator evaluator(field);
    const FieldFrame frame = computeFieldFrame(mesh);
    double meanAo = 0;
    for (std::uint32_t t = 0; t < 96; ++t) {
      const glm::dvec3 w = texelDirection(t, 4);
      const glm::dvec3 x = frame.centre + frame.boundingRadius * (frame.r0(w) + 0.05) * w;
      meanAo += evaluator.occlusion(x, -w) / 96.0;
    }
    EXPECT_GT(meanAo, 0.2) << name;
  }
}

TEST(Bake, ResultDoesNotDependOnBatchingAndIsDeterministic) {
  const Mesh mesh = loadMesh(test::sharedMesh("suzanne.obj"));
  auto backend = makeOpenClBackend("");
  BakeSettings settings = quickSettings();
  settings.faceSize = 8;  // 4608 sample points
  BakeStats oneBatch, manyBatches;
  const auto whole = encodeField(bakeField(mesh, settings, *backend, &oneBatch), PayloadFormat::Float32);
  settings.maxBatchPoints = 1024;
  const auto batched = encodeField(bakeField(mesh, settings, *backend, &manyBatches), PayloadFormat::Float32);
  EXPECT_EQ(oneBatch.batches, 1u);
  EXPECT_GT(manyBatches.batches, 4u);
  EXPECT_EQ(whole, batched) << "batching changed the field";
  settings.maxBatchPoints = BakeSettings{}.maxBatchPoints;
  const auto again = encodeField(bakeField(mesh, settings, *backend), PayloadFormat::Float32);
  EXPECT_EQ(whole, again) << "the same bake gave different bytes";
}

TEST(Bake, RejectsAbsurdSettings) {
  const Mesh mesh = loadMesh("builtin:box");
  auto backend = makeReferenceBackend();
  auto expectUsageError = [&](BakeSettings settings) {
    try {
      bakeField(mesh, settings, *backend);
      ADD_FAILURE() << "accepted";
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), ErrorKind::Usage);
    }
  };
  BakeSettings s = quickSettings();
  s.faceSize = 100000;
  expectUsageError(s);
  s = quickSettings(), s.sampling.coverageFaceSize = 65;  // beyond the kernel's fixed mask
  expectUsageError(s);
  s = quickSettings(), s.rFar = NAN;
  expectUsageError(s);
  s = quickSettings(), s.rNear = 9.0f;  // beyond r_far
  expectUsageError(s);
  s = quickSettings(), s.sampling.radialSamples = 2;
  expectUsageError(s);
}

}  // namespace
}  // namespace aof
