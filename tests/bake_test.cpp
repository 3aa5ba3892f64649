// Bake properties that hold for any occluder: every shared mesh bakes to a finite, non-empty
// field; the result does not depend on batching; the same input gives the same bytes.
#include <aof/bake.h>
#include <aof/error.h>
#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include <aof/field_io.h>
#include <aof/presets.h>
#include <aof/receiver_sets.h>
#include "bake/low_pass_filter.h"

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "test_support.h"

namespace aof {
namespace {

// Coarse and fast; one fine texel per stored texel with the wide filter that needs (the
// default's supersampling 2 with a quarter-texel filter rests each fit on its own four fine
// texels, which an 8-texel depth cube leaves too noisy to compare fields with).
BakeSettings quickSettings() {
  BakeSettings settings;
  settings.faceSize = 4;
  settings.sampling.supersampling = 1;
  settings.sampling.filterWidth = 0.5f;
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
  settings.faceSize = 8;
  settings.sampling.supersampling = 2;  // 4608 sample points: several batches of 1024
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

// A Gaussian narrower than a stored texel's own fine texels' offsets (sigma below 0.12 texels
// at supersampling 2) once left every texel without samples: an internal error for
// `--filter-width 0.1`. Each stored texel keeps its own fine texels, weighted relative to the
// nearest, so that even a vanishing filter neither empties a footprint nor underflows.
TEST(Bake, NarrowFilterKeepsEachTexelsOwnFineTexels) {
  BakeSettings settings = quickSettings();
  settings.faceSize = 8;
  settings.sampling.supersampling = 2;
  const CubeTexelTable fine = makeCubeTexelTable(16);
  for (const float width : {0.1f, 1e-3f, 1e-7f}) {
    settings.sampling.filterWidth = width;
    for (std::uint32_t texel = 0; texel < cubeTexelCount(8); ++texel) {
      const LowPassFootprint footprint = lowPassFootprint(texel, settings, fine, 16, glm::dvec3(0.0));
      std::size_t own = 0;
      for (std::size_t k = 0; k < footprint.fine.size(); ++k) {
        ASSERT_TRUE(footprint.weight[k] > 0.0 && std::isfinite(footprint.weight[k])) << width << " " << texel;
        own += directionToTexel(fine.centreDirection[footprint.fine[k]], 8) == texel;
      }
      ASSERT_GE(own, 1u) << "texel " << texel << " at filter " << width << " sees none of its own fine texels";
      if (width >= 0.1f) EXPECT_EQ(own, 4u) << texel;
    }
  }
  const Mesh mesh = loadMesh(test::sharedMesh("suzanne.obj"));
  settings.sampling.filterWidth = 0.1f;
  const Field field = bakeField(mesh, settings, *makeOpenClBackend(""));
  for (const float value : field.abcr0) ASSERT_TRUE(std::isfinite(value));
}

// The direction model's second drift (C2, format version 6) only where a stored texel has
// several fine texels: fitted to one radial line, its nine unknowns fit the samples and miss
// between them (the bunny's 64-face field with one fine texel per stored texel: contact MAE
// 0.0115 with it, 0.0036 without; docs/BAKE.md, "A second drift"). draft has one fine texel.
TEST(Bake, SecondDriftOnlyWhereFineTexelsConditionIt) {
  const Mesh mesh = loadMesh(test::sharedMesh("suzanne.obj"));
  auto backend = makeOpenClBackend("");
  BakeSettings oneLine = bakePreset("draft"), fourLines = bakePreset("draft");
  ASSERT_EQ(oneLine.sampling.supersampling, 1u);
  fourLines.sampling.supersampling = 2;
  auto largestC2 = [&](const BakeSettings& settings) {
    const Field field = bakeField(mesh, settings, *backend);
    float largest = 0.0f;
    for (const float value : field.C2) largest = std::max(largest, std::fabs(value));
    return largest;
  };
  EXPECT_EQ(largestC2(oneLine), 0.0f);
  EXPECT_GT(largestC2(fourLines), 0.01f);
}

// The radial model's a (the r^2 term, the one whose fp16 rounding made fields rougher) comes out
// of the fit already at fp16's precision, the other terms refitted around it, in both precisions
// (kernels/aof_math.h, aofFitOmega): an fp16 file holds it exactly.
TEST(Bake, FarTermFitsAtHalfPrecision) {
  const Mesh mesh = loadMesh(test::sharedMesh("spot.obj"));
  const BakeSettings settings = bakePreset("draft");
  for (const bool reference : {false, true}) {
    const auto backend = reference ? makeReferenceBackend() : makeOpenClBackend("");
    const Field field = bakeField(mesh, settings, *backend);
    std::size_t exact = 0, texels = field.abcr0.size() / 4;
    for (std::size_t t = 0; t < texels; ++t) {
      const float a = field.abcr0[4 * t];
      exact += glm::unpackHalf1x16(glm::packHalf1x16(a)) == a;
    }
    std::printf("%zu of %zu texels' a exact in fp16\n", exact, texels);
    EXPECT_GE(exact, texels * 95 / 100);
  }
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

namespace aof {
namespace {

// The same mesh at scales 1e-4 .. 1e4 and 1e6 from the origin gives the same occlusion at
// correspondingly transformed receivers: lengths are stored in bounding radii, the frame in
// double. Measured max difference 3.5e-4 with the quick settings (scale 1e-4, mean A 0.16) and
// 4e-5 with the default preset; bound 3e-3: the float kernels see the same field-frame
// triangles up to rounding of the transform, which can move a texel-centre decision at a few
// sample points (one depth-cube texel is 0.0015-0.006 sr of the quick settings' 8-texel cube).
TEST(Bake, InvariantToScaleAndOffset) {
  const Mesh mesh = loadMesh(test::sharedMesh("suzanne.obj"));
  auto backend = makeOpenClBackend("");
  const std::vector<ReceiverPoint> receivers = makeReceiverSet(mesh, ReceiverSet::Shell, 300, 2);
  const glm::dvec3 offset(1e6, -2e6, 5e5);
  const double scales[] = {1e-4, 1e4};
  // Each moved mesh from a file written with 17 significant digits, as a user's mesh arrives
  // (issue 14: the file path once lost precision that the in-memory one kept).
  std::vector<Mesh> movedMeshes;
  for (const double scale : scales) {
    test::TempDir dir;
    std::string obj;
    char line[128];
    for (const auto& p : mesh.positions) {
      const glm::dvec3 moved = scale * p + offset;
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", moved.x, moved.y, moved.z);
      obj += line;
    }
    for (const auto& t : mesh.triangles)
      obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
    test::writeText(dir.path("moved.obj"), obj);
    movedMeshes.push_back(loadMesh(dir.path("moved.obj")));
  }
  BakeSettings quick = quickSettings();
  quick.faceSize = 8;
  for (const BakeSettings& settings : {quick, bakePreset("default")}) {
    SCOPED_TRACE(settings.sampling.supersampling == 1 ? "quick settings" : "default preset");
    const FieldEvaluator reference(bakeField(mesh, settings, *backend));
    for (std::size_t s = 0; s < std::size(scales); ++s) {
      const double scale = scales[s];
      const FieldEvaluator field(bakeField(movedMeshes[s], settings, *backend));
      double worst = 0, meanAo = 0;
      for (const auto& r : receivers) {
        const double expected = reference.occlusion(r.position, r.normal);
        worst = std::max(worst, std::fabs(field.occlusion(scale * r.position + offset, r.normal) - expected));
        meanAo += expected / receivers.size();
      }
      std::printf("scale %g, offset 1e6, from OBJ: max |A - A at scale 1| %.5f (mean A %.4f)\n", scale, worst, meanAo);
      EXPECT_LT(worst, 3e-3) << "scale " << scale;
    }
  }
}

}  // namespace
}  // namespace aof
