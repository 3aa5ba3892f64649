// The settings table (host/src/bake/bake_settings_table.h) is the one list every surface is
// generated from: each setting reaches the same member from the command line and from a scene
// file, is reported under its key, changes the cache key when the field depends on it, and is
// range-checked with its key in the message.
#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_io.h>
#include <aof/opencl_device.h>
#include <aof/presets.h>
#include <aof/scene.h>

#include "bake/bake_settings_table.h"
#include "test_support.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <map>
#include <set>
#include <string>

namespace aof {
namespace {

// A value for every setting, none of them the default preset's, that bake a small field fast.
const std::map<std::string, std::string>& otherValues() {
  static const std::map<std::string, std::string> values{
      {"faceSize", "4"},      {"rFar", "3"},        {"rNear", "2"},           {"insideExponent", "3"},
      {"supersampling", "3"}, {"radialSamples", "3"}, {"depthCube", "8"},      {"nearest", "0.05"},
      {"filterWidth", "0.3"}, {"simplify", "200"},  {"simplifier", "openmesh"}, {"lod", "off"},
      {"batchPoints", "4096"}};
  return values;
}

std::string asJsonValue(const BakeSettingInfo& info, const std::string& text) {
  if (info.kind == SettingKind::Switch) return text == "on" ? "true" : "false";
  if (info.kind == SettingKind::Decimater) return "\"" + text + "\"";
  return text;
}

TEST(BakeSettings, EveryKeyMeansTheSameOnTheCommandLineAndInAScene) {
  ASSERT_EQ(otherValues().size(), kBakeSettingCount) << "a value for every setting of the table";
  std::string flags, keys;
  for (const BakeSettingInfo& info : kBakeSettings) {
    const std::string& value = otherValues().at(info.key);
    flags += " " + settingFlag(info) + " " + value;
    keys += std::string(keys.empty() ? "" : ", ") + "\"" + info.key + "\": " + asJsonValue(info, value);
  }
  test::TempDir dir;
  const auto bake = test::runAof("bake builtin:box -o " + dir.path("box.aof") + flags + " --no-self --json -q");
  ASSERT_EQ(bake.exitCode, 0) << bake.err;
  const nlohmann::json reported = nlohmann::json::parse(bake.out)["settings"];
  const Scene scene = parseScene(R"({"objects": [{"mesh": "builtin:box", "bake": {)" + keys + "}}]}", "s.json");
  const BakeSettings& fromScene = scene.objects[0].bake;
  const BakeSettings defaults = bakePreset("default");
  std::size_t index = 0;
  forEachBakeSetting(fromScene, [&](const BakeSettingInfo& info, const auto& member) {
    SCOPED_TRACE(info.key);
    const double value = settingNumber(member);
    ASSERT_TRUE(reported.contains(info.key)) << "the report uses the table's key";
    const nlohmann::json& cli = reported[info.key];
    if (info.kind == SettingKind::Switch) EXPECT_EQ(cli.get<bool>(), value != 0);
    else if (info.kind == SettingKind::Decimater) EXPECT_EQ(cli.get<std::string>(), decimaterName(value));
    else EXPECT_DOUBLE_EQ(cli.get<double>(), static_cast<double>(static_cast<float>(value)));
    double defaultValue = 0;
    std::size_t k = 0;
    forEachBakeSetting(defaults, [&](const BakeSettingInfo&, const auto& d) {
      if (k++ == index) defaultValue = settingNumber(d);
    });
    EXPECT_NE(value, defaultValue) << "the scene key reached its member";
    ++index;
  });
  // The field file records what the bake used (lod: whether levels were made; batchPoints: not at all).
  const auto info = test::runAof("info --json " + dir.path("box.aof"));
  const nlohmann::json recorded = nlohmann::json::parse(info.out)["bake"];
  for (const BakeSettingInfo& setting : kBakeSettings)
    EXPECT_EQ(recorded.contains(setting.key), setting.inKey) << setting.key;
  EXPECT_EQ(recorded["depthCube"], 8);
  EXPECT_EQ(recorded["simplifier"], "openmesh");
}

TEST(BakeSettings, TheCacheKeyHasEverySettingTheFieldDependsOn) {
  const Mesh mesh = loadMesh("builtin:box");
  const BakeSettings base = bakePreset("default");
  const std::string baseKey = bakeKey(mesh, base, "opencl", "");
  std::set<std::string> keys{baseKey};
  for (std::size_t changed = 0; changed < kBakeSettingCount; ++changed) {
    BakeSettings settings = base;
    std::size_t index = 0;
    forEachBakeSetting(settings, [&](const BakeSettingInfo& info, auto& member) {
      if (index++ != changed) return;
      // another valid value: the other choice, or one step inside the range
      const double value = settingNumber(member);
      const double other = info.kind == SettingKind::Switch || info.kind == SettingKind::Decimater
                               ? (value == info.low ? info.high : info.low)
                               : (value + 1 <= info.high ? value + 1 : value - 1);
      setSettingNumber(member, other);
    });
    ASSERT_EQ(firstDifferentSetting(base, settings) != nullptr, kBakeSettings[changed].inKey) << kBakeSettings[changed].key;
    const std::string key = bakeKey(mesh, settings, "opencl", "");
    EXPECT_EQ(key != baseKey, kBakeSettings[changed].inKey) << kBakeSettings[changed].key;
    if (kBakeSettings[changed].inKey) {
      EXPECT_TRUE(keys.insert(key).second) << kBakeSettings[changed].key;
    }
  }
}

// Every setting the header stores (its offset from the table) comes back from a written file,
// each at its own offset (no two overlap), inside the header, clear of its other fields.
TEST(BakeSettings, TheFieldHeaderStoresWhatTheTableSays) {
  std::set<unsigned> bytes;
  for (const BakeSettingInfo& info : kBakeSettings) {
    if (info.headerOffset == 0) continue;
    EXPECT_EQ(info.headerOffset % 4, 0u) << info.key;
    EXPECT_GE(info.headerOffset, 16u) << info.key << " on the magic or version";
    EXPECT_LE(info.headerOffset + 4, 124u) << info.key << " beyond version 1's 128-byte header or on the sheet normal";
    for (unsigned b = info.headerOffset; b < info.headerOffset + 4; ++b) EXPECT_TRUE(bytes.insert(b).second) << info.key;
  }
  for (const unsigned fixed : {20u, 24u, 48u, 64u, 92u, 96u, 104u})  // format, centre, radius, A0, mesh, payload
    EXPECT_FALSE(bytes.count(fixed)) << "offset " << fixed << " holds a field of its own";
  // A field whose settings are all unlike the default's reads back with them.
  BakeSettings settings = bakePreset("draft");
  settings.rFar = 5.5f, settings.rNear = 2.25f, settings.p = 3.5f, settings.sampling.supersampling = 3;
  settings.sampling.nearestDistance = 0.03f, settings.sampling.filterWidth = 0.75f;
  settings.sampling.simplifier = Simplifier::OpenMesh, settings.sampling.distanceLevels = false;
  Field field;
  field.faceSize = 2;
  field.rFar = settings.rFar, field.rNear = settings.rNear, field.p = settings.p;
  field.bake = settings.sampling;
  field.abcr0.assign(4 * field.texelCount(), 1.0f);
  field.C0.assign(3 * field.texelCount(), 0.0f);
  field.C1.assign(3 * field.texelCount(), 0.0f);
  field.d.assign(field.texelCount(), 0.0f);
  field.e.assign(field.texelCount(), 0.0f);
  field.C2.assign(3 * field.texelCount(), 0.0f);
  settings.faceSize = 2;
  const Field read = decodeField(encodeField(field, PayloadFormat::Float32), "settings.aof");
  EXPECT_EQ(firstDifferentSetting(bakeSettingsOf(read), settings), nullptr)
      << firstDifferentSetting(bakeSettingsOf(read), settings);
}

// What the key must hold, judged by the bakes themselves: a setting whose change changes the
// field changes the key (so a cache never serves a field of other settings), and one the key
// leaves out (batchPoints) leaves the field byte for byte as it was.
TEST(BakeSettings, ASettingThatChangesTheFieldChangesTheKey) {
  const Mesh mesh = loadMesh("builtin:torus");  // 1152 triangles: simplified, with levels of detail
  BakeSettings base = bakePreset("draft");
  base.faceSize = 4, base.sampling.radialSamples = 3, base.sampling.coverageFaceSize = 8;
  base.sampling.simplifyTriangles = 500;
  const std::map<std::string, double> variants{
      {"faceSize", 5},          {"rFar", 7},          {"rNear", 5},      {"insideExponent", 3},  {"supersampling", 2},
      {"radialSamples", 4},     {"depthCube", 12},    {"nearest", 0.05}, {"filterWidth", 0.3},  {"simplify", 400},
      {"simplifier", static_cast<double>(Simplifier::OpenMesh)}, {"lod", 0}, {"batchPoints", 2048}};
  ASSERT_EQ(variants.size(), kBakeSettingCount);
  auto backend = makeReferenceBackend();
  const std::vector<std::uint8_t> baseBytes = encodeField(bakeField(mesh, base, *backend), PayloadFormat::Float32);
  const std::string baseKey = bakeKey(mesh, base, "reference", "");
  for (std::size_t changed = 0; changed < kBakeSettingCount; ++changed) {
    const BakeSettingInfo& info = kBakeSettings[changed];
    SCOPED_TRACE(info.key);
    BakeSettings settings = base;
    std::size_t index = 0;
    forEachBakeSetting(settings, [&](const BakeSettingInfo&, auto& member) {
      if (index++ == changed) setSettingNumber(member, variants.at(info.key));
    });
    const bool fieldChanged =
        encodeField(bakeField(mesh, settings, *backend), PayloadFormat::Float32) != baseBytes;
    const bool keyChanged = bakeKey(mesh, settings, "reference", "") != baseKey;
    if (fieldChanged) {
      EXPECT_TRUE(keyChanged) << "the field changed, its cache key did not";
    }
    EXPECT_EQ(fieldChanged, info.inKey) << "the table says the field " << (info.inKey ? "depends" : "does not depend")
                                        << " on it";
  }
}

// The presets are the table's columns; BakeSettings{} (what scenes and the library start
// from) is the default column, every member of it, and each preset is valid.
TEST(BakeSettings, PresetsAreTheTablesColumns) {
  const std::vector<double> initialised = settingNumbers(BakeSettings{}), named = settingNumbers(bakePreset("default"));
  for (std::size_t k = 0; k < kBakeSettingCount; ++k)
    EXPECT_EQ(initialised[k], named[k]) << kBakeSettings[k].key << ": the struct's initialiser and the table's default differ";
  for (const std::string& name : bakePresetNames()) EXPECT_NO_THROW(bakePreset(name).validate()) << name;
  const BakeSettings draft = bakePreset("draft"), high = bakePreset("high");
  EXPECT_EQ(draft.faceSize, 8u);
  EXPECT_EQ(draft.sampling.coverageFaceSize, 24u);
  EXPECT_EQ(draft.sampling.simplifyTriangles, 500u);
  EXPECT_EQ(high.faceSize, 24u);
  EXPECT_EQ(high.sampling.supersampling, 2u);
  EXPECT_EQ(high.sampling.radialSamples, 8u);
  EXPECT_EQ(high.sampling.simplifier, Simplifier::MeshOptimizer);
  EXPECT_TRUE(high.sampling.distanceLevels);
}

TEST(BakeSettings, OutOfRangeValuesNameTheirKey) {
  for (const BakeSettingInfo& info : kBakeSettings) {
    if (info.kind == SettingKind::Switch || info.kind == SettingKind::Decimater) continue;
    BakeSettings settings = bakePreset("default");
    std::size_t index = 0, at = &info - kBakeSettings;
    forEachBakeSetting(settings, [&](const BakeSettingInfo&, auto& member) {
      if (index++ == at) setSettingNumber(member, info.high * 2 + 1);
    });
    try {
      settings.validate();
      ADD_FAILURE() << info.key << " accepted " << info.high * 2 + 1;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(info.key) + " = ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace aof
