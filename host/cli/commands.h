// Internal: the CLI's subcommands, each a function of its parsed options.
#pragma once

#include <optional>
#include <string>

#include <aof/bake.h>
#include <aof/field.h>
#include <aof/scene.h>

namespace aof {

struct BakeCommand {
  std::string mesh, output, device, backend = "opencl", preset = "default";
  BakeSettings settings;
  // The field file's payload: fp16 unless asked otherwise (half the size; docs/BAKE.md,
  // "Payload"). payloadChosen: --payload or --fp16 given, so a value fp16 cannot hold is an
  // error rather than a fallback to fp32.
  std::string payload = "fp16";
  bool payloadChosen = false;
  bool json = false;
  bool measureSimplification = false;  // mesh bakes: what simplification did to A (scene bakes always)
  // A scene file instead of a mesh (docs/BATCH.md).
  bool settingsGiven = false;
  std::string cache, devices;
  bool force = false;
  double maxError = 0.0;
  std::optional<std::uint32_t> shardIndex, shardCount;
  bool noGround = false;  // scene bakes: no ground where the reader would add one
  bool noSelf = false;    // no self-occlusion (mesh bakes: no .aofself beside the field)
  std::string selfOutput;  // mesh bakes: the self-occlusion file (default: beside -o, .aofself)
  std::optional<double> selfNearRadius;  // mesh bakes: SelfOcclusionSettings::nearRadius (0: no shared far field)
};
struct QueryCommand {
  std::string field, points, output;
};
struct ReferenceCommand {
  std::string mesh, points, output;
  int rays = 256;
  std::uint64_t seed = 1;
};
struct PointsCommand {
  std::string mesh, set = "shell", output;
  std::size_t count = 2000;
  std::uint64_t seed = 1;
};
struct EvalCommand {
  std::string mesh, field, points, set = "shell";
  std::string scene, size = "320x240";  // --scene: the receivers a render of it sees
  bool noGround = false;
  std::size_t count = 2000;
  int rays = 256;
  std::uint64_t seed = 1;
  bool json = false;
};
struct RenderCommand {
  std::string scene, output, aoOutput, device, cache;
  double maxError = 0.0;  // with cache: the fields aof bake --max-error chose
  std::string mode = "shaded";  // shaded, reference, error
  std::string size;             // WxH overriding the scene's image size
  bool lookupTable = false, halfFloatTextures = false, stats = false;
  int frames = 1, rays = 64;
  // The reference's rays: pixel i's seeded receiverSeed(seed, i), as eval --scene's receivers
  // (0: the images earlier versions made).
  std::uint64_t seed = 0;
  float errorScale = 0.1f;
  bool noGround = false;
  bool noSelf = false;  // fields only: no self-occlusion in the image or the reference
};

void runBake(const BakeCommand& command);
void runInfo(const std::string& fieldPath, bool json);
void runQuery(const QueryCommand& command);
void runDevices();
void runRender(const RenderCommand& command);
void runReference(const ReferenceCommand& command);
void runPoints(const PointsCommand& command);
void runEval(const EvalCommand& command);
void runDemo(const std::string& outputDirectory, const std::string& device);

// The built-in demo scene (the project's primitives on a ground plane), as scene JSON.
extern const char* const kDemoSceneJson;

// Applies --size WxH to a scene (throws a Usage error for anything else).
void applyImageSize(Scene& scene, const std::string& size);
// --no-ground: the scene without any ground; otherwise says so when the reader added one.
void applyGroundOption(Scene& scene, bool noGround);

// One-line bake summary: what was baked, where, how big, how long.
std::string bakeSummary(const std::string& source, const std::string& output, const BakeStats& stats,
                        std::uint64_t fileBytes);

}  // namespace aof
