#include <aof/batch.h>
#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_io.h>
#include "util/log.h"
#include <aof/opencl_device.h>
#include <aof/self_io.h>
#include "mesh/simplify.h"

#include <chrono>
#include <iostream>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_forms.h"
#include "progress_display.h"
#include "util/atomic_file.h"

namespace aof {
namespace {

std::string humanBytes(double bytes) {
  const char* units[] = {"B", "KB", "MB", "GB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 3) bytes /= 1000.0, ++unit;
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, units[unit]);
  return text;
}

}  // namespace

std::string bakeSummary(const std::string& source, const std::string& output, const BakeStats& stats,
                        std::uint64_t fileBytes) {
  char simplified[160] = "";
  if (stats.triangles < stats.inputTriangles)
    std::snprintf(simplified, sizeof simplified, " (simplified from %llu, deviation %.2g bounding radii)",
                  static_cast<unsigned long long>(stats.inputTriangles), stats.simplifyDeviation);
  char line[1200];
  std::snprintf(line, sizeof line,
                "baked %s on %s: %u texels (%u fine), %llu sample points, %llu triangles%s, %.2f s (coverage %.2f s, "
                "fit %.2f s), %s -> %s, peak memory %s",
                std::filesystem::path(source).filename().string().c_str(), stats.device.c_str(), stats.storedTexels,
                stats.fineTexels, static_cast<unsigned long long>(stats.samplePoints),
                static_cast<unsigned long long>(stats.triangles), simplified, stats.seconds, stats.coverageSeconds,
                stats.fitSeconds, humanBytes(fileBytes).c_str(), output.c_str(),
                humanBytes(static_cast<double>(peakMemoryBytes())).c_str());
  return line;
}

namespace {

bool isSceneFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".json" || isGltfScene(path);
}

std::vector<std::string> deviceList(const std::string& text) {
  std::vector<std::string> specs;
  if (text.empty()) return specs;
  if (text == "all") {
    const auto devices = listOpenClDevices();
    if (devices.empty()) fail(ErrorKind::Device, "--devices all: no OpenCL device found");
    for (std::size_t i = 0; i < devices.size(); ++i) specs.push_back("#" + std::to_string(i));
    return specs;
  }
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    if (comma == at) fail(ErrorKind::Usage, "--devices: empty entry in '", text, "'");
    specs.push_back(text.substr(at, comma - at));
    at = comma + 1;
  }
  return specs;
}

const char* statusName(SceneBakeItem::Status status) {
  return status == SceneBakeItem::Status::Baked ? "baked" : status == SceneBakeItem::Status::Cached ? "cached" : "other shard";
}

// ", 69451 -> 1210 triangles (deviation 0.0073 bounding radii), A changed by 0.0011 near (mean A 0.19)"
std::string simplificationNote(const SceneBakeItem& item) {
  if (item.status != SceneBakeItem::Status::Baked || item.bakedTriangles >= item.triangles) return "";
  char note[256];
  int length = std::snprintf(note, sizeof note, ", %zu -> %llu triangles (deviation %.2g bounding radii)",
                             item.triangles, static_cast<unsigned long long>(item.bakedTriangles),
                             item.simplifyDeviation);
  if (item.simplificationError.count > 0)
    std::snprintf(note + length, sizeof note - length, ", A changed by %.4f near (mean A %.3f)",
                  item.simplificationError.mae, item.simplificationError.meanReference);
  return note;
}

// ", preset high, estimated error 0.0121 on 180 receivers near it (mean A 0.114; the cap
// model's own 0.0079, ray noise 0.0011)"
std::string estimateNote(const SceneBakeItem& item) {
  if (item.preset.empty()) return "";
  const FieldErrorEstimate& e = item.estimate;
  char note[320];
  if (e.field.count == 0)
    std::snprintf(note, sizeof note, ", preset %s: no receiver of the scene within reach has A >= 0.02",
                  item.preset.c_str());
  else
    std::snprintf(note, sizeof note,
                  ", preset %s, estimated error %.4f on %zu receivers near it (mean A %.3f; the cap model's own "
                  "%.4f, ray noise %.4f)",
                  item.preset.c_str(), e.field.mae, e.field.count, e.field.meanReference, e.capModel.mae,
                  e.groundTruthNoise);
  std::string text = note;
  if (e.hidden > 0)
    text += ", " + std::to_string(e.hidden) + (e.hidden == 1 ? " hidden receiver" : " hidden receivers") +
            " left out (enclosed by it)";
  return text;
}

// The fields whose estimate misses --max-error, as one line; empty when all meet it.
std::string missedTargets(const SceneBakeReport& report, double maxError) {
  std::string missed;
  std::size_t count = 0, estimated = 0;
  for (const auto& item : report.items) {
    if (item.preset.empty()) continue;
    ++estimated;
    if (item.targetMet) continue;
    ++count;
    char part[320];
    std::snprintf(part, sizeof part, "%s%s %.4f at %s (the cap model's own error there %.4f%s)",
                  missed.empty() ? "" : "; ", std::filesystem::path(item.mesh).filename().string().c_str(),
                  item.estimatedError, item.preset.c_str(), item.estimate.capModel.mae,
                  maxError < item.estimate.capModel.mae ? ": the target is below what the method can do"
                                                        : ", the rest the bake's");
    missed += part;
  }
  if (count == 0) return "";
  return "--max-error " + std::to_string(maxError).substr(0, 8) + " not met for " + std::to_string(count) + " of " +
         std::to_string(estimated) + " fields (kept in the cache): " + missed;
}

void runSceneBake(const BakeCommand& command) {
  if (!command.output.empty())
    fail(ErrorKind::Usage, "-o: a scene bake writes its fields to the cache (--cache), not to one file");
  if (command.settingsGiven || command.payloadChosen)
    fail(ErrorKind::Usage, "bake settings come from the scene's objects[i].bake (docs/SCENES.md), not the command line");
  Scene scene = loadScene(command.mesh);
  applyGroundOption(scene, command.noGround);
  if (command.noSelf) scene.selfOcclusion = false;
  if (!command.selfOutput.empty()) fail(ErrorKind::Usage, "--self-out: a scene bake writes to the cache");
  if (command.selfNearRadius) fail(ErrorKind::Usage, "--self-near-radius: a scene bake's self-occlusion takes the defaults");
  SceneBakeOptions options;
  options.cacheDirectory = command.cache.empty() ? FieldCache::defaultDirectory() : command.cache;
  options.force = command.force;
  options.devices = deviceList(command.devices);
  options.sampler = command.backend;
  options.maxError = command.maxError;
  resolveShard(command.shardIndex, command.shardCount, options);
  const SceneBakeReport report = bakeScene(scene, options, [&](const SceneBakeItem& item, std::size_t finished,
                                                               std::size_t total) {
    logInfo("[" + std::to_string(finished) + "/" + std::to_string(total) + "] " + std::string(statusName(item.status)) +
            " " + std::filesystem::path(item.mesh).filename().string() + " (" +
            std::to_string(item.objects.size()) + (item.objects.size() == 1 ? " instance" : " instances") +
            (item.status == SceneBakeItem::Status::Baked
                 ? ", " + std::to_string(item.seconds).substr(0, 5) + " s on " + item.device
                 : "") +
            estimateNote(item) + simplificationNote(item) + ")");
  });
  std::size_t baked = 0, cached = 0, elsewhere = 0;
  for (const auto& item : report.items) {
    baked += item.status == SceneBakeItem::Status::Baked;
    cached += item.status == SceneBakeItem::Status::Cached;
    elsewhere += item.status == SceneBakeItem::Status::OtherShard;
  }
  for (const auto& skip : report.skipped)
    logInfo("skipped objects[" + std::to_string(skip.object) + "]" + (skip.name.empty() ? "" : " " + skip.name) + ": " +
            skip.reason);
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "scene %s: %zu objects, %zu fields needed (%zu baked, %zu cached, %zu on other shards), %zu objects "
                "skipped, self-occlusion of %zu meshes (%zu baked, %zu cached), %.2f s -> %s",
                command.mesh.c_str(), scene.objects.size(), report.items.size(), baked, cached, elsewhere,
                report.skipped.size(), report.selfBaked + report.selfCached, report.selfBaked, report.selfCached,
                report.seconds, options.cacheDirectory.c_str());
  logInfo(summary);
  if (command.json) {
    nlohmann::json items = nlohmann::json::array(), skipped = nlohmann::json::array();
    for (const auto& item : report.items)
      items.push_back({{"mesh", item.mesh},
                       {"objects", item.objects},
                       {"status", statusName(item.status)},
                       {"cacheKey", item.cacheKey},
                       {"contentKey", item.contentKey},
                       {"device", item.device},
                       {"triangles", item.triangles},
                       {"preset", item.preset},
                       {"estimatedError", item.estimatedError},
                       {"targetMet", item.targetMet},
                       {"estimate",
                        {{"receivers", item.estimate.receivers},
                         {"hiddenReceivers", item.estimate.hidden},
                         {"field", statsJson(item.estimate.field)},
                         {"capModel", statsJson(item.estimate.capModel)},
                         {"groundTruthNoise", item.estimate.groundTruthNoise}}},
                       {"settings", bakeSettingsJson(item.settings)},
                       {"bakedTriangles", item.bakedTriangles},
                       {"simplifyDeviation", item.simplifyDeviation},
                       {"simplificationError", statsJson(item.simplificationError)},
                       {"seconds", item.seconds}});
    for (const auto& skip : report.skipped)
      skipped.push_back({{"object", skip.object}, {"name", skip.name}, {"reason", skip.reason}});
    const nlohmann::json out = {{"scene", command.mesh},
                                {"cache", options.cacheDirectory},
                                {"shardIndex", options.shardIndex},
                                {"shardCount", options.shardCount},
                                {"fields", items},
                                {"skipped", skipped},
                                {"baked", baked},
                                {"cached", cached},
                                {"selfOcclusion",
                                 {{"baked", report.selfBaked},
                                  {"cached", report.selfCached},
                                  {"seconds", report.selfSeconds}}},
                                {"seconds", report.seconds}};
    std::cout << out.dump(2) << "\n";
  }
  if (options.maxError > 0)
    if (const std::string missed = missedTargets(report, options.maxError); !missed.empty())
      fail(ErrorKind::TargetMissed, missed);
}

// Writes the field in the payload asked for and returns the one written: fp16 by default, and
// fp32, with a warning, for a field holding a value fp16 cannot (unless fp16 was asked for by
// name, where that is the error encodeField gives).
PayloadFormat writeBakedField(const BakeCommand& command, const Field& field) {
  const PayloadFormat asked = command.payload == "fp32" ? PayloadFormat::Float32 : PayloadFormat::Float16;
  if (asked == PayloadFormat::Float32 || command.payloadChosen) {
    writeField(command.output, field, asked);
    return asked;
  }
  std::string fallback;
  const PayloadFormat written = writeFieldCompact(command.output, field, &fallback);
  if (!fallback.empty()) logWarning("wrote " + command.output + " as fp32: " + fallback);
  return written;
}

}  // namespace

void runBake(const BakeCommand& command) {
  if (isSceneFile(command.mesh)) return runSceneBake(command);
  if (command.output.empty()) fail(ErrorKind::Usage, "-o,--output is required when baking a mesh");
  if (command.noSelf && !command.selfOutput.empty()) fail(ErrorKind::Usage, "--self-out with --no-self");
  if (command.noSelf && command.selfNearRadius) fail(ErrorKind::Usage, "--self-near-radius with --no-self");
  SelfOcclusionSettings selfSettings;
  if (command.selfNearRadius) selfSettings.nearRadius = *command.selfNearRadius;
  selfSettings.validate();
  const std::string selfOutput =
      command.noSelf ? "" : command.selfOutput.empty() ? selfOcclusionPathFor(command.output) : command.selfOutput;
  checkOutputPaths(selfOutput.empty() ? std::vector<std::string>{command.output}
                                      : std::vector<std::string>{command.output, selfOutput},
                   {command.mesh});
  command.settings.validate();
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const auto loadStart = Clock::now();
  const Mesh mesh = loadMesh(command.mesh);
  const double loadSeconds = since(loadStart);
  const auto deviceStart = Clock::now();
  auto backend = makeBakeBackend(command.backend, command.device);
  const double deviceSeconds = since(deviceStart);
  BakeStats stats;
  Field field;
  {
    ProgressDisplay progress("bake " + std::filesystem::path(command.mesh).filename().string(), "sample points");
    field = bakeField(mesh, command.settings, *backend, &stats, std::ref(progress));
  }
  const auto writeStart = Clock::now();
  const PayloadFormat payload = writeBakedField(command, field);
  const double writeSeconds = since(writeStart);
  const std::uint64_t fileBytes = std::filesystem::file_size(command.output);
  logInfo(bakeSummary(command.mesh, command.output, stats, fileBytes));
  SelfOcclusion self;
  if (!selfOutput.empty()) {
    {
      ProgressDisplay progress("self-occlusion of " + std::filesystem::path(command.mesh).filename().string(),
                               "vertex sides");
      self = bakeSelfOcclusion(mesh, selfSettings, *backend, std::ref(progress));
    }
    writeSelfOcclusion(selfOutput, self);
    char line[400];
    char farField[80] = "every vertex on its own";
    if (self.sharedFarField)
      std::snprintf(farField, sizeof farField, "far field shared, %.1f vertices per cell", self.verticesPerCell);
    std::snprintf(line, sizeof line, "self-occlusion of %zu shading vertices (depth cube %u, %s), %.2f s -> %s",
                  self.occlusion.size(), self.coverageFaceSize, farField, self.seconds, selfOutput.c_str());
    logInfo(line);
  }
  ErrorStats simplificationError;
  if (command.measureSimplification && stats.bakedOccluder) {
    simplificationError = estimateSimplificationError(mesh, *stats.bakedOccluder);
    char line[256];
    std::snprintf(line, sizeof line,
                  "simplification changed A near the occluder by MAE %.4f, p95 %.4f (mean A %.3f, %zu receivers)",
                  simplificationError.mae, simplificationError.p95, simplificationError.meanReference,
                  simplificationError.count);
    logInfo(line);
  }
  // Each level of detail's own effect on A where its samples are (--simplification-error).
  std::vector<ErrorStats> levelErrors(stats.levels.size());
  if (command.measureSimplification) {
    levelErrors = estimateLevelErrors(mesh, stats);
    for (std::size_t l = 1; l < stats.levels.size(); ++l) {
      const auto& level = stats.levels[l];
      const double until = levelReach(stats, l);
      char line[320];
      std::snprintf(line, sizeof line,
                    "level of detail %zu (%llu triangles, deviation %.3g, from %.3g to %.3g bounding radii out): A "
                    "changed by MAE %.4f, p95 %.4f (mean A %.3f, %zu receivers)",
                    l, static_cast<unsigned long long>(level.triangles), level.deviation, level.minDistance, until,
                    levelErrors[l].mae, levelErrors[l].p95, levelErrors[l].meanReference, levelErrors[l].count);
      logInfo(line);
    }
  }
  if (command.json) {
    const auto& s = command.settings;
    nlohmann::json levels = nlohmann::json::array();
    for (std::size_t l = 0; l < stats.levels.size(); ++l)
      levels.push_back({{"triangles", stats.levels[l].triangles},
                        {"deviation", stats.levels[l].deviation},
                        {"minDistance", stats.levels[l].minDistance},
                        {"samplePoints", stats.levels[l].samplePoints},
                        {"aChange", statsJson(levelErrors[l])}});
    nlohmann::ordered_json settingsReport = bakeSettingsJson(s);
    settingsReport["fp16"] = payload == PayloadFormat::Float16;
    const nlohmann::json report = {
        {"mesh", command.mesh},
        {"output", command.output},
        {"preset", command.preset},
        {"sampler", command.backend},
        {"device", stats.device},
        {"settings", settingsReport},
        {"meshTriangles", mesh.triangles.size()},
        {"bakedTriangles", stats.triangles},
        {"simplifyDeviation", stats.simplifyDeviation},
        {"distanceLevels", levels},
        {"simplificationError", statsJson(simplificationError)},
        {"samplePoints", stats.samplePoints},
        {"seconds", stats.seconds},
        {"simplifySeconds", stats.simplifySeconds},
        {"coverageSeconds", stats.coverageSeconds},
        {"fitSeconds", stats.fitSeconds},
        // Every phase of the command: reading the mesh, creating the backend (an OpenCL one
        // then sets up on its own thread, deviceSetup, beside the next phases), the bake's own
        // phases (the first that needs the device waits for it), writing the field.
        {"deviceSetup", {{"seconds", backend->setup().seconds}, {"program", backend->setup().program}}},
        {"phases",
         {{"loadMesh", loadSeconds},
          {"device", deviceSeconds},
          {"fieldFrame", stats.frameSeconds},
          {"simplify", stats.simplifySeconds},
          {"occluder", stats.occluderSeconds},
          {"tables", stats.tableSeconds},
          {"coverage", stats.coverageSeconds},
          {"fit", stats.fitSeconds},
          {"write", writeSeconds}}},
        {"selfOcclusion", selfOutput.empty() ? nlohmann::json(nullptr)
                                             : nlohmann::json{{"output", selfOutput},
                                                              {"shadingVertices", self.occlusion.size()},
                                                              {"depthCube", self.coverageFaceSize},
                                                              {"offset", self.offset},
                                                              {"sharedFarField", self.sharedFarField},
                                                              {"verticesPerCell", self.verticesPerCell},
                                                              {"seconds", self.seconds}}},
        {"fileBytes", fileBytes},
        {"peakMemoryBytes", peakMemoryBytes()}};
    std::cout << report.dump(2) << "\n";
  }
  if (stats.emptyTexels == stats.storedTexels)
    logWarning(command.mesh + ": no sample point saw the occluder; the field is empty");
}

}  // namespace aof
