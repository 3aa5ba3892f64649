// Accuracy at every shipped preset (issue 19 item 1): closed, open, flat and faceted shared
// meshes, each preset's field against ray-traced truth on the receivers where the cap model
// is good (the contact set: the ground just under the object; the outer set: 1.05-1.6
// bounding radii from the centre), with the decomposition asserted: the cap model with exact
// inputs bounds what any field can do, and each field's error is pinned at 1.3x what this
// measured. Changing a preset (issue 13) means re-measuring these: the printed figures.
#include <aof/bake.h>
#include <aof/accuracy.h>
#include <aof/field_evaluator.h>
#include <aof/ground_truth.h>
#include <aof/receiver_sets.h>
#include <aof/presets.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <string>

#include "test_support.h"

namespace aof {
namespace {

struct Pin {
  const char* mesh;
  const char* set;
  const char* preset;
  double mae;  // near the occluder, as measured
};

// The field's MAE near the occluder per mesh, set and preset, measured at this commit (the
// test prints them; 1024-ray truth, 600 receivers per set; re-measured with format version 6
// and the default of face 20 with a 64 depth cube and filter 0.26, high's 64 cube and filter
// 0.26): each is pinned at 1.3x.
const Pin kFieldPins[] = {
    {"spot.obj", "contact", "draft", 0.0115},
    {"spot.obj", "contact", "default", 0.0111},
    {"spot.obj", "contact", "high", 0.0110},
    {"spot.obj", "outer", "draft", 0.0052},
    {"spot.obj", "outer", "default", 0.0045},
    {"spot.obj", "outer", "high", 0.0044},
    {"teapot.obj", "contact", "draft", 0.0105},
    {"teapot.obj", "contact", "default", 0.0034},
    {"teapot.obj", "contact", "high", 0.0032},
    {"teapot.obj", "outer", "draft", 0.0044},
    {"teapot.obj", "outer", "default", 0.0026},
    {"teapot.obj", "outer", "high", 0.0025},
    {"woody.obj", "contact", "draft", 0.0035},
    {"woody.obj", "contact", "default", 0.0032},
    {"woody.obj", "contact", "high", 0.0031},
    {"woody.obj", "outer", "draft", 0.0023},
    {"woody.obj", "outer", "default", 0.0023},
    {"woody.obj", "outer", "high", 0.0023},
    {"fandisk.obj", "contact", "draft", 0.0079},
    {"fandisk.obj", "contact", "default", 0.0058},
    {"fandisk.obj", "contact", "high", 0.0053},
    {"fandisk.obj", "outer", "draft", 0.0040},
    {"fandisk.obj", "outer", "default", 0.0034},
    {"fandisk.obj", "outer", "high", 0.0033},
};
// The cap model with exact inputs on the same receivers: the floor no field can go far below.
const Pin kCapModelPins[] = {
    {"spot.obj", "contact", "", 0.0120},
    {"spot.obj", "outer", "", 0.0047},
    {"teapot.obj", "contact", "", 0.0040},
    {"teapot.obj", "outer", "", 0.0027},
    {"woody.obj", "contact", "", 0.0057},
    {"woody.obj", "outer", "", 0.0041},
    {"fandisk.obj", "contact", "", 0.0048},
    {"fandisk.obj", "outer", "", 0.0032},
};

double pinned(const Pin* pins, std::size_t count, const std::string& mesh, const std::string& set,
              const std::string& preset) {
  for (std::size_t i = 0; i < count; ++i)
    if (mesh == pins[i].mesh && set == pins[i].set && preset == pins[i].preset) return pins[i].mae;
  ADD_FAILURE() << "no pin for " << mesh << " " << set << " " << preset;
  return 0.0;
}

}  // namespace

TEST(PresetAccuracy, EveryPresetOnClosedOpenFlatAndFacetedMeshes) {
  const char* meshes[] = {"spot.obj", "teapot.obj", "woody.obj", "fandisk.obj"};
  const ReceiverSet sets[] = {ReceiverSet::Contact, ReceiverSet::Outer};
  for (const char* name : meshes) {
    const Mesh mesh = loadMesh(test::sharedMesh(name));
    const RayTracedOccluder truth(mesh);
    for (const ReceiverSet set : sets) {
      const std::vector<ReceiverPoint> receivers = makeReceiverSet(mesh, set, 600, 13);
      const EvalReport traced = traceGroundTruth(truth, receivers, 1024, 5);
      std::map<std::string, double> fieldError;
      for (const char* preset : {"draft", "default", "high"}) {
        const FieldEvaluator field(bakeField(mesh, bakePreset(preset), test::openCl()));
        EvalReport report = traced;
        evaluateField(report, field, receivers);
        const char* setName = set == ReceiverSet::Contact ? "contact" : "outer";
        std::printf("PIN %s %s %s: near %zu, mean A %.3f, cap model %.4f, field %.4f, bias %+.4f, noise %.4f\n", name,
                    setName, preset, report.fieldNear.count, report.fieldNear.meanReference, report.capModelNear.mae,
                    report.fieldNear.mae, report.fieldNear.bias, report.groundTruthNoiseNear);
        ASSERT_GT(report.fieldNear.count, 200u) << name << " " << setName << ": receivers near the occluder";
        const double capPin = pinned(kCapModelPins, std::size(kCapModelPins), name, setName, "");
        const double fieldPin = pinned(kFieldPins, std::size(kFieldPins), name, setName, preset);
        EXPECT_LE(report.capModelNear.mae, 1.3 * capPin) << name << " " << setName;
        EXPECT_LE(report.fieldNear.mae, 1.3 * fieldPin) << name << " " << setName << " " << preset;
        // The decomposition: the field's error is the model's and the bake's; it does not go
        // below the model's (within the truth's own noise), and what the bake adds is bounded.
        EXPECT_GE(report.fieldNear.mae, report.capModelNear.mae - report.groundTruthNoiseNear)
            << name << " " << setName << " " << preset;
        fieldError[preset] = report.fieldNear.mae;
      }
      // Where both are at the cap model's floor (fandisk's outer set: 0.0041 and 0.0040 against
      // 0.0032) they differ by less than the truth's noise, hence the 5%.
      EXPECT_LE(fieldError["high"], 1.05 * fieldError["draft"]) << name << ": high is no worse than draft";
    }
  }
}

// Issue 13's footprint finding (docs/ACCURACY.md, "The filter's footprint"): fitted over its
// neighbours' samples (one fine texel per stored texel, filter 0.5: the default before), a
// texel's direction tilts the cap away from the ground and contact shadows come out too light;
// the default's own four fine texels (supersampling 2, filter 0.25) pin the fit without them.
// homer's contact set, where the difference is largest. Measured on PoCL (600 receivers,
// 1024-ray truth; the cap model 0.0050): one fine texel with filter 0.5 (the default's other
// settings) MAE 0.00649, bias -0.00049; the default 0.00575, +0.00147 (at face 16 with a 48
// depth cube and filter 0.25: 0.0080 / -0.0009 and 0.0069 / +0.0001; 0.0085 / -0.0014 and
// 0.0072 / +0.0007 with format version 5's
// model, 0.0094 / -0.0066 and 0.0073 / -0.0042 with the drift of format version 4, which made
// the neighbours' tilt larger; the second drift of version 6 leaves them less to tilt).
TEST(PresetAccuracy, OwnFineTexelsKeepContactShadowsDark) {
  const Mesh mesh = loadMesh(test::sharedMesh("homer.obj"));
  const RayTracedOccluder truth(mesh);
  const std::vector<ReceiverPoint> receivers = makeReceiverSet(mesh, ReceiverSet::Contact, 600, 13);
  const EvalReport traced = traceGroundTruth(truth, receivers, 1024, 5);
  BakeSettings neighbours = bakePreset("default");
  neighbours.sampling.supersampling = 1;
  neighbours.sampling.filterWidth = 0.5f;
  EvalReport before = traced, now = traced;
  evaluateField(before, FieldEvaluator(bakeField(mesh, neighbours, test::openCl())), receivers);
  evaluateField(now, FieldEvaluator(bakeField(mesh, bakePreset("default"), test::openCl())), receivers);
  std::printf(
      "homer contact: cap model %.5f; supersampling 1, filter 0.5: MAE %.5f, bias %+.5f; default: MAE %.5f, bias "
      "%+.5f\n",
      now.capModelNear.mae, before.fieldNear.mae, before.fieldNear.bias, now.fieldNear.mae, now.fieldNear.bias);
  EXPECT_LT(now.fieldNear.mae, 0.92 * before.fieldNear.mae);
  EXPECT_GT(now.fieldNear.bias, before.fieldNear.bias + 0.0005) << "the default's contact shadows are less too light";
}

// Issue 13's target on the contact set (docs/ACCURACY.md, first table): the default field
// within 1.5 times the cap model's MAE and its bias within +-0.003, on the bunny and on homer,
// the mesh that needed the default's face 20 (1.65x at face 16; its error is at the feet,
// within 0.05 bounding radii of the hull, where the stored face's angular resolution sets it).
// It rests on the direction model's drift confined to the hull's neighbourhood (docs/BAKE.md,
// "The drift's reach"): with the drift of format version 4 the bunny was at 2.4x and bias
// -0.0064, contact shadows too light. The benchmark's receivers and truth (`aof eval --set
// contact --count 1000 --rays 4096`, seed 1); measured on PoCL: stanford-bunny MAE 0.0038
// against the cap model's 0.0033, bias -0.0005; homer 0.0045 against 0.0033, bias +0.0007.
void expectContactTargetMet(const char* meshName) {
  const Mesh mesh = loadMesh(test::sharedMesh(meshName));
  const RayTracedOccluder truth(mesh);
  const std::vector<ReceiverPoint> receivers = makeReceiverSet(mesh, ReceiverSet::Contact, 1000, 1);
  EvalReport report = traceGroundTruth(truth, receivers, 4096, 1);
  evaluateField(report, FieldEvaluator(bakeField(mesh, bakePreset("default"), test::openCl())), receivers);
  std::printf("%s contact: cap model %.4f (bias %+.4f), default field %.4f (bias %+.4f)\n", meshName,
              report.capModelNear.mae, report.capModelNear.bias, report.fieldNear.mae, report.fieldNear.bias);
  EXPECT_LE(report.fieldNear.mae, 1.5 * report.capModelNear.mae) << meshName;
  EXPECT_LE(std::fabs(report.fieldNear.bias), 0.003) << meshName << ": contact shadows too light or too dark";
}

TEST(PresetAccuracy, DefaultContactShadowsWithinTheTarget) { expectContactTargetMet("stanford-bunny.obj"); }

TEST(PresetAccuracy, HomerContactShadowsWithinTheTarget) { expectContactTargetMet("homer.obj"); }

}  // namespace aof
