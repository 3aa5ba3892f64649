#include <aof/error.h>
#include <aof/field_io.h>
#include <aof/self_io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_forms.h"
#include "bake/bake_settings_table.h"

namespace aof {
namespace {

nlohmann::ordered_json selfInfo(const std::string& path) {
  const SelfOcclusion self = readSelfOcclusion(path);
  double mean = 0.0, largest = 0.0;
  for (float A : self.occlusion) mean += A, largest = std::max(largest, double(A));
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(self.meshHash));
  return {{"file", path},
          {"bytes", std::filesystem::file_size(path)},
          {"shadingVertices", self.occlusion.size()},
          {"sides", self.backOcclusion.empty() ? 1 : 2},
          {"meanA", self.occlusion.empty() ? 0.0 : mean / self.occlusion.size()},
          {"maxA", largest},
          {"depthCube", self.coverageFaceSize},
          {"offset", self.offset},
          {"mesh", {{"triangles", self.meshTriangles}, {"hash", hash}}}};
}

void printSelfInfo(const nlohmann::ordered_json& self, const char* indent) {
  std::printf("%s%llu shading vertices, %s, A mean %.4f, max %.4f (depth cube %u, offset %.3g bounding radii)\n",
              indent, static_cast<unsigned long long>(self["shadingVertices"].get<std::uint64_t>()),
              self["sides"].get<int>() == 2 ? "both sides (an open surface)" : "front side (a closed surface)",
              self["meanA"].get<double>(), self["maxA"].get<double>(), self["depthCube"].get<unsigned>(),
              self["offset"].get<double>());
}

}  // namespace

void runInfo(const std::string& fieldPath, bool json) {
  if (std::filesystem::path(fieldPath).extension() == ".aofself") {
    const nlohmann::ordered_json self = selfInfo(fieldPath);
    if (json) {
      std::printf("%s\n", self.dump(2).c_str());
      return;
    }
    std::printf("%s: aofield self-occlusion v%u, %llu bytes\n", fieldPath.c_str(), kSelfFormatVersion,
                static_cast<unsigned long long>(self["bytes"].get<std::uint64_t>()));
    printSelfInfo(self, "  ");
    std::printf("  mesh          %u triangles, hash %s\n", self["mesh"]["triangles"].get<unsigned>(),
                self["mesh"]["hash"].get<std::string>().c_str());
    return;
  }
  PayloadFormat format;
  const Field field = readField(fieldPath, &format);
  std::uint32_t empty = 0;
  float r0Min = INFINITY, r0Max = 0.0f;
  for (std::uint32_t t = 0; t < field.texelCount(); ++t) {
    const float* v = &field.abcr0[4 * t];
    empty += v[0] == 0.0f && v[1] == 0.0f && v[2] >= 1e4f * 0.999f;
    r0Min = std::min(r0Min, v[3]);
    r0Max = std::max(r0Max, v[3]);
  }
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(field.meshHash));
  nlohmann::ordered_json info = {
      {"file", fieldPath},
      {"bytes", std::filesystem::file_size(fieldPath)},
      {"payload", format == PayloadFormat::Float16 ? "fp16" : "fp32"},
      {"faceSize", field.faceSize},
      {"texels", field.texelCount()},
      {"centre", {field.centre.x, field.centre.y, field.centre.z}},
      {"boundingRadius", field.boundingRadius},
      {"rNear", field.rNear},
      {"rFar", field.rFar},
      {"A0", field.A0},
      {"p", field.p},
      {"centreDriftScale", field.centreDriftScale},
      {"omegaNearScale", field.omegaNearScale},
      {"sheetNormal", field.sheetNormal == glm::vec3(0.0f) ? nlohmann::json(nullptr)
                                                            : nlohmann::json({field.sheetNormal.x, field.sheetNormal.y,
                                                                              field.sheetNormal.z})},
      {"sheetEdges", field.sheetEdges.size()},
      {"layers", field.layers.size()},
      {"r0Range", {r0Min, r0Max}},
      {"emptyTexels", empty},
      {"bake", bakeSettingsJson(bakeSettingsOf(field), true)},
      {"mesh", {{"triangles", field.meshTriangles}, {"hash", hash}}},
  };
  // The self-occlusion file beside the field, when there is one (aof bake writes it).
  const std::string selfPath = selfOcclusionPathFor(fieldPath);
  std::optional<nlohmann::ordered_json> self;
  if (std::filesystem::exists(selfPath)) {
    self = selfInfo(selfPath);
    if ((*self)["mesh"]["hash"] != info["mesh"]["hash"])
      fail(ErrorKind::Input, selfPath, ": baked from another mesh than the field beside it");
  }
  info["selfOcclusion"] = self ? *self : nlohmann::ordered_json(nullptr);
  if (json) {
    std::printf("%s\n", info.dump(2).c_str());
    return;
  }
  std::printf("%s: aofield v%u, %s payload, %llu bytes\n", fieldPath.c_str(),
              field.fileVersion, format == PayloadFormat::Float16 ? "fp16" : "fp32",
              static_cast<unsigned long long>(std::filesystem::file_size(fieldPath)));
  std::printf("  cube map      %u x %u x 6 (%u texels, %u see nothing)\n", field.faceSize, field.faceSize,
              field.texelCount(), empty);
  std::printf("  centre o      (%.9g, %.9g, %.9g), bounding radius %.9g (mesh units)\n", field.centre.x, field.centre.y,
              field.centre.z, field.boundingRadius);
  std::printf("  radii         r0 %.3f..%.3f, fade from r_near %.3g to r_far %.3g (bounding radii)\n", r0Min, r0Max,
              field.rNear, field.rFar);
  std::printf("  inside hull   A0 %.4f, p %.3g\n", field.A0, field.p);
  // The second drift (format version 6) is fitted only where a texel has several fine texels.
  std::size_t secondDriftTexels = 0;
  for (std::size_t t = 0; t < field.texelCount(); ++t)
    secondDriftTexels += field.C2[3 * t] != 0.0f || field.C2[3 * t + 1] != 0.0f || field.C2[3 * t + 2] != 0.0f;
  if (field.sheetNormal != glm::vec3(0.0f) || !field.layers.empty())
    std::printf("  direction     one centre per texel (a sheet's: METHOD.md's model)\n");
  else if (field.centreDriftScale > 0.0f && secondDriftTexels > 0)
    std::printf("  direction     the centre drifts within %.3g and within %.3g bounding radii of the hull (%zu texels)\n",
                field.centreDriftScale, kCentreDriftFarScale, secondDriftTexels);
  else if (field.centreDriftScale > 0.0f)
    std::printf("  direction     the centre drifts within %.3g bounding radii of the hull\n", field.centreDriftScale);
  else
    std::printf("  direction     the centre drifts as 1 / (1 + r) (a file from before version 5)\n");
  if (field.sheetNormal != glm::vec3(0.0f) || !field.layers.empty())
    std::printf("  Omega         1 / (a r^2 + b r + c) (a sheet's: METHOD.md's model)\n");
  else if (field.omegaNearScale > 0.0f)
    std::printf("  Omega         1 / (a r^2 + b r + c + d v + e v^2), v = k / (k + r - r0), k = %.3g bounding radii\n",
                field.omegaNearScale);
  else
    std::printf("  Omega         1 / (a r^2 + b r + c + d / r) (a file from before version 6)\n");
  if (field.sheetNormal != glm::vec3(0.0f))
    std::printf("  sheet         plane normal (%.6f, %.6f, %.6f): directions remapped near the plane; over it, %s\n",
                field.sheetNormal.x, field.sheetNormal.y, field.sheetNormal.z,
                field.sheetEdges.empty() ? "its convex outline from r0 (a file from before regions)"
                                         : (std::to_string(field.sheetEdges.size()) + " region edges").c_str());
  if (!field.layers.empty())
    std::printf("  layers        %zu parallel flat parts, normal (%.6f, %.6f, %.6f): A is their regions' union\n",
                field.layers.size(), field.layerNormal.x, field.layerNormal.y, field.layerNormal.z);
  std::printf("  bake          supersampling %u, %u radial samples, depth cube %u, nearest %.3g, filter %.3g, "
              "levels of detail by distance %s\n",
              field.bake.supersampling, field.bake.radialSamples, field.bake.coverageFaceSize,
              field.bake.nearestDistance, field.bake.filterWidth, field.bake.distanceLevels ? "on" : "off");
  std::printf("  mesh          %u triangles, hash %s\n", field.meshTriangles, hash);
  if (self) {
    std::printf("  self          %s:", selfPath.c_str());
    printSelfInfo(*self, " ");
  } else {
    std::printf("  self          none beside it (%s)\n", selfPath.c_str());
  }
}

}  // namespace aof
