// Scene-driven batch bakes: only the fields a scene needs, one per distinct mesh and
// settings, through the content-addressed cache; shards and devices give the same bytes.
#include <aof/batch.h>
#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_io.h>

#include <gtest/gtest.h>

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

std::map<std::string, std::string> cacheFiles(const std::string& directory) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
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
  for (const auto& item : bakeScene(scene, options).items) {
    EXPECT_EQ(item.preset, "draft");
    EXPECT_GE(item.estimatedError, 0.0);
    EXPECT_LE(item.estimatedError, 0.5);
  }
  options.maxError = 1e-4;  // below what the cap model itself can do
  for (const auto& item : bakeScene(scene, options).items) {
    EXPECT_EQ(item.preset, "high");
    EXPECT_GT(item.estimatedError, 1e-4);
    std::printf("%s: high, estimated error %.4f\n", item.mesh.c_str(), item.estimatedError);
  }
  for (const auto& item : bakeScene(scene, options).items) EXPECT_EQ(item.status, SceneBakeItem::Status::Cached);
}

// A scene bake takes its settings from the scene and writes to the cache: -o, bake settings
// on the command line and a bad shard are one-line usage errors; a mesh bake needs -o.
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
