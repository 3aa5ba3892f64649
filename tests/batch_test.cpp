// Scene-driven batch bakes: only the fields a scene needs, one per distinct mesh and
// settings, through the content-addressed cache; shards and devices give the same bytes.
#include <aof/batch.h>
#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_io.h>
#include <aof/mesh.h>
#include <aof/ground_truth.h>
#include <aof/field_frame.h>
#include <aof/presets.h>
#include <aof/scene_receivers.h>
#include <aof/scene_plan.h>
#include <aof/scene_ground_truth.h>
#include <aof/prepared_scene.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "test_support.h"

namespace aof {
namespace {

// Three instances of one torus and a box near the ground, a sphere 500 units away (no
// receiver within its r_far), and a cone that casts nothing.
const char* const kBatchScene = R"json({
  "camera": {"eye": [0, 3, 6], "target": [0, 0.5, 0]},
  "ground": {"height": 0.0, "size": 14},
  "objects": [
    {"name": "torus a", "mesh": "builtin:torus", "translation": [-2, 0.3, 0], "bake": {"preset": "draft"}},
    {"name": "torus b", "mesh": "builtin:torus", "translation": [0, 0.3, 0], "rotation": {"axis": [0, 1, 0], "degrees": 40},
     "bake": {"preset": "draft"}},
    {"name": "torus c", "mesh": "builtin:torus", "translation": [2, 0.3, 0], "scale": 0.5, "bake": {"preset": "draft"}},
    {"name": "box", "mesh": "builtin:box", "translation": [0, 0.5, -2], "bake": {"preset": "draft"}},
    {"name": "far sphere", "mesh": "builtin:sphere", "translation": [500, 50, 0], "bake": {"preset": "draft"}},
    {"name": "shadowless", "mesh": "builtin:sphere", "translation": [0, 2, 1], "casts": false}
  ]
})json";

// The cache's fields (.aof), or its self-occlusion entries (".aofself").
std::map<std::string, std::string> cacheFiles(const std::string& directory, const std::string& extension = ".aof") {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    if (entry.path().extension() == extension)
      files[entry.path().filename().string()] = test::readText(entry.path().string());
  return files;
}

TEST(Batch, BakesOnlyWhatTheSceneNeedsOnceAndThenNothing) {
  test::TempDir dir;
  const Scene scene = parseScene(kBatchScene, dir.path("scene.json"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  const SceneBakeReport first = bakeScene(scene, options);
  ASSERT_EQ(first.items.size(), 2u) << "one field for the three tori, one for the box";
  std::multiset<std::size_t> instances;
  for (const auto& item : first.items) {
    EXPECT_EQ(item.status, SceneBakeItem::Status::Baked);
    instances.insert(item.objects.size());
  }
  EXPECT_EQ(instances, (std::multiset<std::size_t>{1, 3}));
  ASSERT_EQ(first.skipped.size(), 2u);
  EXPECT_EQ(first.skipped[0].name, "far sphere");
  EXPECT_NE(first.skipped[0].reason.find("no receiver within r_far"), std::string::npos) << first.skipped[0].reason;
  EXPECT_EQ(first.skipped[1].name, "shadowless");
  EXPECT_NE(first.skipped[1].reason.find("casts no occlusion"), std::string::npos);
  const auto files = cacheFiles(options.cacheDirectory);
  EXPECT_EQ(files.size(), 2u);
  // Every casting object's self-occlusion, once per distinct mesh, the far sphere's too: it
  // shades itself though its field reaches nothing.
  const auto selfFiles = cacheFiles(options.cacheDirectory, ".aofself");
  EXPECT_EQ(selfFiles.size(), 3u);
  EXPECT_EQ(first.selfBaked, 3u);

  // Unchanged: everything is a cache hit.
  const SceneBakeReport second = bakeScene(scene, options);
  for (const auto& item : second.items) EXPECT_EQ(item.status, SceneBakeItem::Status::Cached);
  std::printf("first run %.2f s (2 fields baked), second run %.3f s (all cached)\n", first.seconds, second.seconds);

  // --force rebakes, to the same bytes.
  options.force = true;
  const SceneBakeReport forced = bakeScene(scene, options);
  for (const auto& item : forced.items) EXPECT_EQ(item.status, SceneBakeItem::Status::Baked);
  EXPECT_EQ(cacheFiles(options.cacheDirectory), files);
}

// A corrupt entry (a flipped payload byte: the checksum catches it) is a miss and is rebaked;
// the intact one is still a hit. A half-written entry cannot exist: entries are renamed into
// place whole.
TEST(Batch, CorruptCacheEntryIsRebaked) {
  test::TempDir dir;
  const Scene scene = parseScene(kBatchScene, dir.path("scene.json"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  const SceneBakeReport first = bakeScene(scene, options);
  const std::string victim = FieldCache(options.cacheDirectory).path(first.items[0].cacheKey);
  std::string bytes = test::readText(victim);
  bytes[200] = static_cast<char>(bytes[200] ^ 0x20);
  test::writeText(victim, bytes);
  const SceneBakeReport second = bakeScene(scene, options);
  EXPECT_EQ(second.items[0].status, SceneBakeItem::Status::Baked);
  EXPECT_EQ(second.items[1].status, SceneBakeItem::Status::Cached);
  EXPECT_NO_THROW(readField(victim));
}

// A valid field copied under another occluder's key (a merge of shards gone wrong) is not
// used for it: its stored mesh hash differs, so the entry is removed and rebaked to the
// bytes it had (issue 15: a render had shaded the teapot with spot's field).
TEST(Batch, FieldUnderAnotherMeshsKeyIsRebaked) {
  test::TempDir dir;
  const Scene scene = parseScene(kBatchScene, dir.path("scene.json"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  const SceneBakeReport first = bakeScene(scene, options);
  ASSERT_EQ(first.items.size(), 2u);
  const FieldCache cache(options.cacheDirectory);
  const std::string right = test::readText(cache.path(first.items[1].cacheKey));
  test::writeText(cache.path(first.items[1].cacheKey), test::readText(cache.path(first.items[0].cacheKey)));
  const SceneBakeReport second = bakeScene(scene, options);
  EXPECT_EQ(second.items[0].status, SceneBakeItem::Status::Cached);
  EXPECT_EQ(second.items[1].status, SceneBakeItem::Status::Baked) << "the foreign entry was not used";
  EXPECT_EQ(test::readText(cache.path(first.items[1].cacheKey)), right) << "rebaked to the same bytes";
}

// Shards split the list deterministically: N shard processes run in parallel into one shared
// cache give byte-identical fields to a single run; so do two PoCL devices sharing the work.
TEST(Batch, ParallelShardsAndTwoDevicesMatchASingleRun) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"), kBatchScene);
  const std::string bake = "bake " + dir.path("scene.json") + " -q --cache ";
  ASSERT_EQ(test::runAof(bake + dir.path("single")).exitCode, 0);
  const auto single = cacheFiles(dir.path("single"));
  ASSERT_EQ(single.size(), 2u);

  std::string shards;
  for (int i = 0; i < 3; ++i)
    shards += test::aofCommandLine(bake + dir.path("shared") + " --shard-index " + std::to_string(i) + " --shard-count 3") + " & ";
  ASSERT_EQ(std::system((shards + "wait").c_str()), 0);
  EXPECT_EQ(cacheFiles(dir.path("shared")), single);
  EXPECT_EQ(cacheFiles(dir.path("shared"), ".aofself"), cacheFiles(dir.path("single"), ".aofself"))
      << "self-occlusion shared out among the shards, byte for byte";
  EXPECT_EQ(cacheFiles(dir.path("single"), ".aofself").size(), 3u);

  const auto twoDevices = test::runAof(bake + dir.path("devices") + " --devices all --json",
                                       "POCL_DEVICES='pthread pthread'");
  ASSERT_EQ(twoDevices.exitCode, 0) << twoDevices.err;
  EXPECT_EQ(cacheFiles(dir.path("devices")), single);

  // Slurm's array variables name the shard when the flags do not.
  const auto slurm = test::runAof(bake + dir.path("slurm") + " --json",
                                  "SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=4 SLURM_ARRAY_TASK_COUNT=2");
  ASSERT_EQ(slurm.exitCode, 0) << slurm.err;
  EXPECT_NE(slurm.out.find("\"shardIndex\": 1"), std::string::npos) << slurm.out;
  EXPECT_EQ(cacheFiles(dir.path("slurm")).size(), 1u);
}

// An error target picks, per occluder, the cheapest preset whose estimate (ray-traced
// ground truth after the bake) meets it: a loose target takes draft, an unreachable one ends
// at high, reported with its estimate above the target; a second run re-estimates from the
// cache and bakes nothing.
TEST(Batch, MaxErrorPicksTheCheapestPresetThatMeetsIt) {
  test::TempDir dir;
  const Scene scene = parseScene(kBatchScene, dir.path("scene.json"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  options.maxError = 0.5;
  std::map<std::string, double> draftEstimate;
  for (const auto& item : bakeScene(scene, options).items) {
    EXPECT_EQ(item.preset, "draft");
    std::printf("%s: draft, estimated error %.4f\n", item.mesh.c_str(), item.estimatedError);
    // A real estimate, not the target echoed: draft's error near these primitives is a few
    // hundredths (measured 0.050 box, 0.074 torus).
    EXPECT_GT(item.estimatedError, 0.01);
    EXPECT_LT(item.estimatedError, 0.1);
    draftEstimate[item.mesh] = item.estimatedError;
    // Beyond 1 / sqrt(0.5) = 1.41 bounding radii A is at most 0.5: r_near 1.5, r_far 2.
    EXPECT_FLOAT_EQ(item.settings.rNear, 1.5f);
    EXPECT_FLOAT_EQ(item.settings.rFar, 2.0f);
  }
  options.maxError = 1e-4;  // below what the cap model itself can do
  for (const auto& item : bakeScene(scene, options).items) {
    EXPECT_EQ(item.preset, "high") << "the last step";
    EXPECT_FLOAT_EQ(item.settings.rFar, 8.0f) << "1 / sqrt(1e-4) is beyond the preset's r_near";
    EXPECT_GT(item.estimatedError, 1e-4);
    EXPECT_LT(item.estimatedError, draftEstimate.at(item.mesh)) << item.mesh << ": high is more accurate than draft";
    std::printf("%s: %s, estimated error %.4f\n", item.mesh.c_str(), item.preset.c_str(), item.estimatedError);
  }
  for (const auto& item : bakeScene(scene, options).items) EXPECT_EQ(item.status, SceneBakeItem::Status::Cached);

  // A render with the same target finds the fields the bake chose, and bakes nothing.
  const auto files = cacheFiles(options.cacheDirectory);
  const FieldCache cache(options.cacheDirectory);
  for (const double target : {1e-4, 0.5}) {
    const PreparedScene prepared = prepareScene(scene, "", {}, &cache, target);
    const std::string expected = target < 0.1 ? "high" : "draft";
    for (std::size_t k = 0; k < 4; ++k) {
      ASSERT_TRUE(prepared.fields[k] != nullptr) << k;
      EXPECT_EQ(prepared.fields[k]->field().faceSize, bakePreset(expected).faceSize) << expected;
      EXPECT_EQ(prepared.fields[k]->field().bake.radialSamples, bakePreset(expected).sampling.radialSamples) << expected;
    }
  }
  EXPECT_EQ(cacheFiles(options.cacheDirectory), files);
}

// A scene bake takes its settings from the scene and writes to the cache: -o, bake settings
// on the command line and a bad shard are one-line usage errors; a mesh bake needs -o.
// Where a preset's fixed triangle count is most of its error, the same preset simplified only
// as far as its depth cube resolves meets a target the preset misses, at less cost than the
// next preset. On the teapot's ground (the scene's receivers within 3 bounding radii): draft
// 0.0065, draft auto 0.0041 (1698 triangles), default 0.0027, the cap model's own error 0.0029.
TEST(Batch, MaxErrorTakesTheAutoSimplifiedStepWhenItIsEnough) {
  test::TempDir dir;
  const Scene scene = parseScene(R"({"objects": [{"name": "teapot", "mesh": ")" + test::sharedMesh("teapot.obj") +
                                     R"(", "scale": 0.3, "restOn": "ground"}]})",
                                 dir.path("scene.json"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  options.maxError = 0.0055;
  const SceneBakeReport report = bakeScene(scene, options);
  ASSERT_EQ(report.items.size(), 1u);
  const SceneBakeItem& item = report.items[0];
  std::printf("teapot: %s, estimated error %.4f on %zu near receivers (cap model %.4f), %llu triangles\n",
              item.preset.c_str(), item.estimatedError, item.estimate.field.count, item.estimate.capModel.mae,
              static_cast<unsigned long long>(item.bakedTriangles));
  EXPECT_EQ(item.preset, "draft auto");
  EXPECT_TRUE(item.targetMet);
  EXPECT_LE(item.estimatedError, 0.0055);
  EXPECT_GT(item.estimate.field.count, 50u) << "receivers near enough to be occluded";
  EXPECT_LT(item.estimate.capModel.mae, item.estimatedError) << "the floor under the field's error";
  EXPECT_GT(item.bakedTriangles, 500u) << "more than draft's fixed 500";
  EXPECT_EQ(cacheFiles(options.cacheDirectory).size(), 2u) << "draft, then draft auto";

  // A target below the cap model's own error: straight to the last step, reported as missed.
  options.maxError = 0.001;
  const SceneBakeReport unreachable = bakeScene(scene, options);
  EXPECT_EQ(unreachable.items[0].preset, "high");
  EXPECT_FALSE(unreachable.items[0].targetMet);
  EXPECT_GT(unreachable.items[0].estimate.capModel.mae, 0.001);
  EXPECT_EQ(cacheFiles(options.cacheDirectory).size(), 3u) << "only high baked: no step can meet it";
}

// The estimate is measured where the scene receives occlusion: on the ground around the
// object, not on a shell around it; a receiving object within reach counts, one beyond it
// does not, and every point is in the occluder's mesh coordinates.
TEST(Batch, EstimateReceiversAreTheScenesNearTheOccluder) {
  test::TempDir dir;
  Scene scene = parseScene(R"({"objects": [
      {"name": "ball", "mesh": "builtin:sphere", "translation": [0, 1, 0], "scale": 0.5, "receives": false},
      {"name": "near", "mesh": "builtin:box", "translation": [1.2, 0.5, 0], "scale": 0.5, "casts": false},
      {"name": "far", "mesh": "builtin:box", "translation": [9, 0.5, 0], "scale": 0.5, "casts": false}]})",
                           dir.path("scene.json"));
  const ScenePlan plan = planScene(scene, "opencl");
  const SceneMeshes& meshes = plan.meshes;
  const SceneReach& reach = plan.reach;
  ASSERT_EQ(plan.fields.size(), 1u);
  const std::vector<std::size_t>& instances = plan.fields[0].objects;
  ASSERT_EQ(instances, std::vector<std::size_t>{0});
  const std::vector<ReceiverPoint> receivers = sceneReceiversNear(scene, meshes, reach, instances, 300, 7);
  std::size_t ground = 0, onNear = 0;
  for (const ReceiverPoint& r : receivers) {
    const glm::dvec3 world = scene.objects[0].toWorld(r.position);
    EXPECT_LT(glm::length(world - glm::dvec3(0, 1, 0)), 3.0 * 0.5 * reach.frames[0]->boundingRadius + 1e-9);
    if (std::fabs(world.y) < 1e-9) {
      ++ground;
      EXPECT_NEAR(r.normal.y, 1.0, 1e-12) << "the sphere is not rotated";
    } else {
      ++onNear;
      EXPECT_GT(world.x, 0.9) << "on the near box, not the far one";
    }
  }
  EXPECT_EQ(ground, 300u) << "the whole disc lies on the 20 x 20 ground";
  EXPECT_GT(onNear, 10u);
  EXPECT_LT(onNear, 300u) << "only the part of the box within reach";
}

// Receivers no camera outside the occluder can see (the ground under a box that rests on it,
// the part of a ball sunk into the box) are left out of the estimate: every ray from them hits
// the box, and the field's error there, which no render shows, would otherwise dominate it.
TEST(Batch, EstimateLeavesOutReceiversEnclosedByTheOccluder) {
  test::TempDir dir;
  Scene scene = parseScene(R"({"ground": {"height": 0.0, "size": 20}, "objects": [
      {"name": "box", "mesh": "builtin:box", "translation": [0, 0.5, 0], "receives": false},
      {"name": "ball", "mesh": "builtin:sphere", "translation": [0.6, 0.5, 0.2], "scale": 0.3, "casts": false}]})",
                           dir.path("scene.json"));
  const ScenePlan plan = planScene(scene, "opencl");
  ASSERT_EQ(plan.fields.size(), 1u);
  const std::vector<ReceiverPoint> receivers =
      sceneReceiversNear(scene, plan.meshes, plan.reach, plan.fields[0].objects, kEstimateReceivers, 7);
  // Which receivers the box encloses, from its extent alone: in its mesh coordinates (where
  // receivers are given) on or inside [-0.5, 0.5]^3, the ground at its bottom face.
  std::size_t enclosed = 0;
  for (const ReceiverPoint& r : receivers) {
    const glm::dvec3& p = r.position;
    if (std::fabs(p.x) < 0.5 && std::fabs(p.y) <= 0.5 + 1e-12 && std::fabs(p.z) < 0.5) ++enclosed;
  }
  ASSERT_GT(enclosed, 20u) << "the footprint and the sunk part of the ball hold receivers";

  const Mesh& box = plan.meshes[0];
  const Field field = bakeField(box, bakePreset("draft"), test::openCl());
  FieldErrorEstimator estimator(box, receivers);
  const FieldErrorEstimate estimate = estimator.estimate(field);
  EXPECT_EQ(estimate.hidden, enclosed) << "exactly the receivers inside the box or under it";
  EXPECT_EQ(estimate.receivers + estimate.hidden, receivers.size());

  // The same field over every receiver, hidden ones included: what the estimate was before.
  EvalReport all = traceGroundTruth(RayTracedOccluder(box), receivers, FieldErrorEstimator::kRays, 7);
  evaluateField(all, FieldEvaluator(field), receivers);
  std::printf("box: estimate %.4f on %zu near receivers (%zu hidden left out); with them %.4f on %zu\n",
              estimate.field.mae, estimate.field.count, estimate.hidden, all.fieldNear.mae, all.fieldNear.count);
  EXPECT_EQ(all.fieldNear.count, estimate.field.count + estimate.hidden) << "every hidden receiver has A = 1";
  EXPECT_LT(estimate.field.mae, 0.5 * all.fieldNear.mae) << "the hidden receivers would dominate the estimate";
}

// A missed target is a one-line error with exit status 5 after the work is done: the field
// stays in the cache, the line names the estimate, the step and the cap model's floor; a
// target that is met exits 0.
TEST(Batch, MissedTargetExitsFiveAndKeepsTheField) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"),
                  R"({"objects": [{"name": "box", "mesh": "builtin:box", "scale": 0.5, "restOn": "ground"}]})");
  const std::string bake = "bake " + dir.path("scene.json") + " -q --cache " + dir.path("cache") + " --max-error ";
  const auto missed = test::runAof(bake + "0.0001");
  EXPECT_EQ(missed.exitCode, 5) << missed.err;
  EXPECT_EQ(missed.err.rfind("aof: error: --max-error 0.000100 not met for 1 of 1 fields", 0), 0u) << missed.err;
  EXPECT_NE(missed.err.find("at high (the cap model's own error there"), std::string::npos) << missed.err;
  EXPECT_NE(missed.err.find("the target is below what the method can do"), std::string::npos) << missed.err;
  EXPECT_EQ(std::count(missed.err.begin(), missed.err.end(), '\n'), 1) << missed.err;
  EXPECT_EQ(cacheFiles(dir.path("cache")).size(), 1u) << "the field is kept";
  const auto met = test::runAof(bake + "0.5");
  EXPECT_EQ(met.exitCode, 0) << met.err;
}

// No ground, a small box under a torus: every receiver lies within 2 bounding radii of the
// torus, so its field's r_near and r_far shrink to what that needs; the render finds the
// same field in the cache, and the occlusion on the box is no worse against ground truth
// than with the preset's full range (its radial samples now cover only what is used).
TEST(Batch, FieldRangeShrinksToWhatTheReceiversNeed) {
  test::TempDir dir;
  const Scene scene = parseScene(R"({"ground": false, "objects": [
      {"name": "torus", "mesh": "builtin:torus", "translation": [0, 0.7, 0], "receives": false,
       "bake": {"preset": "draft"}},
      {"name": "table", "mesh": "builtin:box:x=2,y=0.2,z=2", "casts": false}]})",
                                 dir.path("scene.json"));
  SceneBakeOptions options;
  options.cacheDirectory = dir.path("cache");
  const SceneBakeReport report = bakeScene(scene, options);
  ASSERT_EQ(report.items.size(), 1u);
  const BakeSettings& baked = report.items[0].settings;
  EXPECT_LT(baked.rNear, 2.0f);
  EXPECT_GE(baked.rNear, 1.0f);
  EXPECT_FLOAT_EQ(baked.rFar / baked.rNear, 8.0f / 6.0f) << "the fade keeps its proportions";
  const auto files = cacheFiles(options.cacheDirectory);

  const FieldCache cache(options.cacheDirectory);
  const PreparedScene prepared = prepareScene(scene, "", {}, &cache);
  ASSERT_TRUE(prepared.fields[0] != nullptr);
  EXPECT_FLOAT_EQ(prepared.fields[0]->field().rFar, baked.rFar);
  EXPECT_EQ(cacheFiles(options.cacheDirectory), files) << "the render baked nothing";

  // The same occluder over the preset's full range, against ground truth on the table top.
  const SceneObject& torus = prepared.scene.objects[0];
  auto backend = makeOpenClBackend("");
  const FieldEvaluator fullRange(bakeField(prepared.meshes[0], bakePreset("draft"), *backend));
  const SceneGroundTruth truth(prepared);
  double fittedError = 0, fullError = 0, meanTruth = 0;
  int count = 0;
  for (double x = -0.9; x <= 0.9; x += 0.15)
    for (double z = -0.9; z <= 0.9; z += 0.15) {
      const glm::dvec3 point(x, 0.1, z), up(0, 1, 0);
      const double reference = truth.occlusion(point, up, 1, 1024, 11);
      if (reference < 0.02) continue;
      fittedError += std::fabs(sceneOcclusion(prepared, point, up, 1) - reference);
      fullError += std::fabs(fullRange.occlusion(torus.toMesh(point), up) - reference);
      meanTruth += reference;
      ++count;
    }
  ASSERT_GT(count, 20);
  std::printf("table top, %d points (mean A %.3f): MAE %.4f with r_far %.2f, %.4f with r_far 8\n", count,
              meanTruth / count, fittedError / count, baked.rFar, fullError / count);
  EXPECT_LE(fittedError / count, fullError / count + 0.002);
}

// The bound --max-error shrinks r_near with: an occluder within its unit bounding sphere gives
// A <= 1 / r^2 at r bounding radii from its centre, whatever the normal (ray traced).
TEST(Batch, OcclusionBeyondRIsAtMostOneOverRSquared) {
  for (const char* name : {"builtin:torus", "builtin:box:x=2,y=0.1,z=2"}) {
    const Mesh mesh = loadMesh(name);
    const FieldFrame frame = computeFieldFrame(mesh);
    const RayTracedOccluder occluder(mesh);
    double worst = 0.0;
    for (double r : {1.5, 2.0, 3.0, 5.0}) {
      for (int i = 0; i < 200; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / 200, phi = 2.399963 * i;  // spiral directions
        const glm::dvec3 w(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
        const glm::dvec3 point = frame.centre + r * frame.boundingRadius * w;
        const double facing = occluder.ambientOcclusion(point, -w, 1024, i);  // normal towards the occluder
        worst = std::max(worst, facing * r * r);
      }
    }
    std::printf("%s: max A r^2 = %.3f\n", name, worst);
    EXPECT_LE(worst, 1.0 + 0.05) << name;  // 1024 rays: a few hundredths of noise
  }
}

TEST(Batch, CommandLineErrors) {
  test::TempDir dir;
  test::writeText(dir.path("scene.json"), kBatchScene);
  const std::string bake = "bake " + dir.path("scene.json") + " --cache " + dir.path("cache");
  for (const auto& [extra, fragment] :
       {std::pair<std::string, std::string>{" -o x.aof", "a scene bake writes its fields to the cache"},
        {" --face-size 8", "bake settings come from the scene"},
        {" --preset high", "bake settings come from the scene"},
        {" --shard-index 3 --shard-count 2", "shard index 3 outside [0, 2)"},
        {" --devices ,", "--devices: empty entry"}}) {
    const auto result = test::runAof(bake + extra);
    EXPECT_EQ(result.exitCode, 1) << extra << ": " << result.err;
    EXPECT_NE(result.err.find(fragment), std::string::npos) << extra << ": " << result.err;
  }
  const auto noOutput = test::runAof("bake builtin:box");
  EXPECT_EQ(noOutput.exitCode, 1);
  EXPECT_NE(noOutput.err.find("-o,--output is required"), std::string::npos) << noOutput.err;
}

TEST(Batch, ShardsFromFlagsAndTheEnvironment) {
  SceneBakeOptions options;
  resolveShard(2u, 4u, options);
  EXPECT_EQ(options.shardIndex, 2u);
  EXPECT_EQ(options.shardCount, 4u);
  EXPECT_THROW(resolveShard(4u, 4u, options), Error);
  setenv("JOB_COMPLETION_INDEX", "3", 1);
  resolveShard(std::nullopt, 5u, options);
  EXPECT_EQ(options.shardIndex, 3u);
  EXPECT_THROW(resolveShard(std::nullopt, std::nullopt, options), Error);  // index 3 of 1
  setenv("JOB_COMPLETION_INDEX", "x", 1);
  EXPECT_THROW(resolveShard(std::nullopt, 5u, options), Error);
  unsetenv("JOB_COMPLETION_INDEX");
}

}  // namespace
}  // namespace aof
