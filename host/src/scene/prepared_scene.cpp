// What a render or a scene evaluation needs: the scene bake's plan, its fields found (a named
// file, the cache, the field --max-error settled on) or baked, and the casters' self-occlusion.
#include <aof/batch.h>
#include <aof/error.h>
#include <aof/field_cache.h>
#include <aof/field_io.h>
#include <aof/opencl_device.h>
#include <aof/prepared_scene.h>
#include <aof/scene_plan.h>
#include <aof/scene_receivers.h>
#include <aof/self_io.h>

#include "mesh/shading_vertices.h"
#include "util/log.h"

#include <filesystem>
#include <map>
#include <optional>
#include <vector>

namespace aof {
namespace {

// The device, found when first needed, for every bake this preparation makes.
class LazyBackend {
 public:
  explicit LazyBackend(std::string device) : device_(std::move(device)) {}
  BakeBackend& operator()() {
    if (!backend_) backend_ = makeOpenClBackend(device_);
    return *backend_;
  }
  const std::string& deviceClass() {
    if (deviceClass_.empty()) deviceClass_ = openClDeviceClass(device_);
    return deviceClass_;
  }

 private:
  std::string device_, deviceClass_;
  std::unique_ptr<BakeBackend> backend_;
};

// One field the plan needs: with an accuracy target, the one the scene bake settled on; else
// the cache's entry for the object's own settings; else baked (and stored).
Field plannedField(const ScenePlan& plan, const PlannedField& planned, const FieldCache* cache, double maxError,
                   const BakeProgress& progress, LazyBackend& backend) {
  const std::size_t first = planned.objects.front();
  const SceneObject& object = plan.scene.objects[first];
  const Mesh& mesh = plan.meshes[first];
  std::string key;
  if (cache) {
    key = bakeKey(mesh, object.bake, "opencl", backend.deviceClass());
    if (maxError > 0) {
      SceneBakeOptions options;
      options.maxError = maxError;
      const std::vector<ReceiverPoint> receivers =
          sceneReceiversNear(plan.scene, plan.meshes, plan.reach, planned.objects, kEstimateReceivers, 7);
      if (auto settled = findSettledField(mesh, object.bake, options, *cache, backend.deviceClass(), receivers))
        return std::move(*settled);
      logWarning(object.name + ": no field for --max-error in the cache (aof bake --max-error fills it); "
                               "baking its own settings");
    }
    if (auto cached = cache->load(key, mesh, object.bake)) return std::move(*cached);
  }
  Field field = bakeField(mesh, object.bake, backend(), nullptr, progress);
  if (cache) cache->store(key, field);
  return field;
}

// The self-occlusion shared by `casters` (one mesh): the file beside a baked field one of
// them names, else the cache's entry, else baked (and stored).
std::shared_ptr<const SelfOcclusion> plannedSelfOcclusion(const PreparedScene& prepared,
                                                          const std::vector<std::size_t>& casters,
                                                          const FieldCache* cache, LazyBackend& backend) {
  const Mesh& mesh = prepared.meshes[casters.front()];
  for (const std::size_t k : casters) {
    const std::string& fieldPath = prepared.scene.objects[k].fieldPath;
    if (fieldPath.empty()) continue;
    const std::string besideField = selfOcclusionPathFor(fieldPath);
    if (!std::filesystem::exists(besideField)) continue;
    SelfOcclusion read = readSelfOcclusion(besideField);
    checkSelfOcclusionMatches(read, mesh, shadingVertices(mesh).positions.size(), besideField);
    return std::make_shared<const SelfOcclusion>(std::move(read));
  }
  bool baked = false;
  return settleSelfOcclusion(mesh, cache, cache ? backend.deviceClass() : "", [&]() -> BakeBackend& { return backend(); },
                             false, &baked);
}

}  // namespace

PreparedScene prepareScene(const Scene& scene, const std::string& device, const BakeProgress& progress,
                           const FieldCache* cache, double maxError) {
  ScenePlan plan = planScene(scene, "opencl", maxError);
  LazyBackend backend(device);
  const std::size_t count = plan.scene.objects.size();
  PreparedScene prepared;
  prepared.fields.assign(count, nullptr);
  // Baked fields the scene names: each file read once, for every object naming it.
  std::map<std::string, std::shared_ptr<const FieldEvaluator>> named;
  for (std::size_t k = 0; k < count; ++k) {
    const SceneObject& object = plan.scene.objects[k];
    if (!object.casts || object.fieldPath.empty()) continue;
    std::shared_ptr<const FieldEvaluator>& field = named[object.fieldPath];
    if (!field) field = std::make_shared<const FieldEvaluator>(readField(object.fieldPath));
    if (field->field().meshHash != plan.meshes.hash(k))
      fail(ErrorKind::Input, scene.path, ": objects[", k, "].field: ", object.fieldPath,
           " was baked from another mesh than ", object.mesh);
    prepared.fields[k] = field;
  }
  for (const PlannedField& planned : plan.fields) {
    const auto field =
        std::make_shared<const FieldEvaluator>(plannedField(plan, planned, cache, maxError, progress, backend));
    for (const std::size_t k : planned.objects) prepared.fields[k] = field;
  }
  prepared.scene = std::move(plan.scene);
  prepared.meshes = std::move(plan.meshes);
  prepared.selfOcclusion.assign(count, nullptr);
  for (const std::vector<std::size_t>& casters : plan.selfMeshes) {
    const auto self = plannedSelfOcclusion(prepared, casters, cache, backend);
    for (const std::size_t k : casters) prepared.selfOcclusion[k] = self;
  }
  return prepared;
}

float sceneOcclusion(const PreparedScene& prepared, const glm::dvec3& pointWorld, const glm::dvec3& normalWorld,
                     int receiver) {
  float visibility = 1.0f;
  for (std::size_t k = 0; k < prepared.scene.objects.size(); ++k) {
    if (static_cast<int>(k) == receiver || !prepared.fields[k]) continue;
    const SceneObject& occluder = prepared.scene.objects[k];
    const FieldEvaluator& evaluator = *prepared.fields[k];
    const glm::dvec3 normalMesh = glm::inverse(occluder.rotation) * normalWorld;
    visibility *= 1.0f - evaluator.occlusion(occluder.toMesh(pointWorld), normalMesh);
  }
  return 1.0f - visibility;
}

}  // namespace aof
