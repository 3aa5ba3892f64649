// Scene-driven batch bakes (docs/BATCH.md): bake only the fields a scene needs (occluders
// that can reach a receiver within r_far, one field per distinct mesh and settings), through
// the content-addressed cache, on every listed OpenCL device, or on one shard of the list.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <aof/bake.h>
#include <aof/accuracy.h>
#include <aof/field_frame.h>
#include <aof/scene.h>
#include <aof/self_occlusion.h>
#include <aof/scene_receivers.h>

namespace aof {

struct SceneBakeOptions {
  std::string cacheDirectory;        // FieldCache folder
  bool force = false;                // rebake even what the cache holds
  std::vector<std::string> devices;  // OpenCL device specs (opencl_device.h); empty: the default
  std::string sampler = "opencl";    // opencl, embree or reference
  std::uint32_t shardIndex = 0, shardCount = 1;
  // > 0: per occluder, the cheapest step (draft, draft auto, default, default auto, high: a
  // preset, or it with simplify auto) whose error estimate is at most this (AO units). The
  // estimate is the field's MAE against ray-traced ground truth on the scene's own receivers
  // near the occluder (sceneReceiversNear); a target below the cap model's own error there
  // (the floor no bake beats) goes straight to the last step, and is reported as missed.
  double maxError = 0.0;
};

// One field the scene needs, shared by the objects (instances) listed.
struct SceneBakeItem {
  enum class Status { Baked, Cached, OtherShard };
  std::string contentKey;  // device-independent: orders and shards the list
  std::string cacheKey;    // the entry used or written (with the device class)
  std::string mesh;
  std::vector<std::size_t> objects;
  std::size_t triangles = 0;
  BakeSettings settings;
  Status status = Status::OtherShard;
  std::string device;
  double seconds = 0.0;
  std::string preset;            // with maxError: the step chosen ("default", "draft auto", ...)
  double estimatedError = -1.0;  // with maxError: its estimate (-1: not estimated)
  // With maxError: the estimate in full (receivers, the field's and the cap model's error
  // near the occluder, the ground truth's noise), and whether the step chosen meets it.
  FieldErrorEstimate estimate;
  bool targetMet = true;
  // When baked here: triangles baked, and when simplified, the decimater's deviation
  // (bounding radii) and what it did to occlusion (estimateSimplificationError; count 0: not
  // measured).
  std::uint64_t bakedTriangles = 0;
  double simplifyDeviation = 0.0;
  ErrorStats simplificationError;
};

struct SceneBakeSkip {
  std::size_t object = 0;
  std::string name, reason;
};

struct SceneBakeReport {
  std::vector<SceneBakeItem> items;  // in content-key order
  std::vector<SceneBakeSkip> skipped;
  // Self-occlusion (the scene's selfOcclusion): one per distinct casting mesh, this shard's
  // share, baked or found in the cache; seconds baking them.
  std::size_t selfBaked = 0, selfCached = 0;
  double selfSeconds = 0.0;
  double seconds = 0.0;
};

// Called as each of this shard's fields is settled: `finished` of `total` so far.
using SceneBakeProgress = std::function<void(const SceneBakeItem& item, std::size_t finished, std::size_t total)>;
SceneBakeReport bakeScene(const Scene& scene, const SceneBakeOptions& options, const SceneBakeProgress& done = {});

// The field a scene bake with these options settled on for a mesh with these settings (the
// preset --max-error chose, from the cache), when the cache holds it; nothing is baked.
class FieldCache;
// `receivers`: the scene's near the field's instances (sceneReceiversNear over the plan's
// PlannedField::objects), as the bake estimated on.
std::optional<Field> findSettledField(const Mesh& mesh, const BakeSettings& settings, const SceneBakeOptions& options,
                                      const FieldCache& cache, const std::string& deviceClassName,
                                      const std::vector<ReceiverPoint>& receivers);

// A mesh's self-occlusion (default settings) through `cache` (may be null): its entry when
// it holds one and not `force`, else baked on `backend()` and stored; *baked says which.
std::shared_ptr<const SelfOcclusion> settleSelfOcclusion(const Mesh& mesh, const FieldCache* cache,
                                                         const std::string& deviceClassName,
                                                         const std::function<BakeBackend&()>& backend, bool force,
                                                         bool* baked);

// How many points sceneReceiversNear draws per instance and receiver for --max-error.
constexpr std::size_t kEstimateReceivers = 400;

// What a bake's simplification did to occlusion: measureSimplificationEffect at the receivers
// 200 shell receivers 0.02 to 2 bounding radii off the hull, 256 rays each. About 0.1 s for
// a bunny.
ErrorStats estimateSimplificationError(const Mesh& full, const Mesh& simplified);

// What a level of detail by distance did to occlusion where samples see it: the same measure
// at 200 receivers between minDistance and maxDistance bounding radii outside the hull of
// `full` (whose frame is given), each facing the centre, 256 rays each.
ErrorStats estimateLevelError(const Mesh& full, const FieldFrame& frame, const Mesh& level, double minDistance,
                              double maxDistance);

// Each level of detail's estimateLevelError between its minDistance and levelReach (level 0,
// the occluder itself, unmeasured), for a bake's statistics.
std::vector<ErrorStats> estimateLevelErrors(const Mesh& full, const BakeStats& stats);
// Where level l's samples end: the next level's minDistance, or twice its own for the last.
double levelReach(const BakeStats& stats, std::size_t level);

// --shard-index / --shard-count when given, else SLURM_ARRAY_TASK_ID (minus
// SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT, else Kubernetes' JOB_COMPLETION_INDEX (with
// --shard-count). Throws aof::Error (Usage) for an index outside [0, count).
void resolveShard(std::optional<std::uint32_t> index, std::optional<std::uint32_t> count, SceneBakeOptions& options);

}  // namespace aof
