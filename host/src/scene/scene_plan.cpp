#include <aof/field_cache.h>
#include <aof/scene_plan.h>

#include "bake/bake_settings_table.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

namespace aof {

namespace {

// bakeKey without a device class, once per distinct mesh and settings: instances share one
// mesh (SceneMeshes), so that thousands of them hash it once.
class ContentKeys {
 public:
  explicit ContentKeys(std::string sampler) : sampler_(std::move(sampler)) {}
  const std::string& operator()(const Mesh& mesh, const BakeSettings& settings) {
    auto [at, fresh] = keys_.try_emplace({&mesh, settingNumbers(settings)});
    if (fresh) at->second = bakeKey(mesh, settings, sampler_, "");
    return at->second;
  }

 private:
  std::string sampler_;
  std::map<std::pair<const Mesh*, std::vector<double>>, std::string> keys_;
};

// Distance from a point to the ground square (|x|, |z| <= size / 2 at y = height).
double distanceToGround(const Scene& scene, const glm::dvec3& p) {
  const double h = 0.5 * scene.groundSize;
  const glm::dvec3 nearest(std::clamp(p.x, -h, h), scene.groundHeight, std::clamp(p.z, -h, h));
  return glm::length(p - nearest);
}

// A receiver as seen from an occluder's field centre: the distances to its nearest and
// farthest points (the ground square's, or a receiving object's bounding sphere's).
struct ReceiverSpan {
  std::string name;
  double nearest = 0.0, farthest = 0.0;
};

// The receivers occluder k could shade: the ground first, then the other receiving objects.
std::vector<ReceiverSpan> receiverSpans(const Scene& scene, const SceneReach& reach, std::size_t k) {
  const glm::dvec3 centre = scene.objects[k].toWorld(reach.frames[k]->centre);
  std::vector<ReceiverSpan> spans;
  if (scene.hasGround) {
    const double h = 0.5 * scene.groundSize;
    const glm::dvec3 corner(centre.x < 0 ? h : -h, scene.groundHeight, centre.z < 0 ? h : -h);  // the farthest
    spans.push_back({"the ground", distanceToGround(scene, centre), glm::length(corner - centre)});
  }
  for (std::size_t j = 0; j < scene.objects.size(); ++j) {
    if (j == k || !scene.objects[j].receives) continue;
    const double toCentre = glm::length(reach.boundCentres[j] - centre), radius = reach.boundRadii[j];
    const std::string& name = scene.objects[j].name;
    spans.push_back({name.empty() ? "objects[" + std::to_string(j) + "]" : name, std::max(0.0, toCentre - radius),
                     toCentre + radius});
  }
  return spans;
}

// How far occluder k's field reaches, world units.
double fieldReach(const Scene& scene, const SceneReach& reach, std::size_t k) {
  const SceneObject& occluder = scene.objects[k];
  return reach.frames[k]->boundingRadius * occluder.scale * occluder.bake.rFar;
}

}  // namespace

SceneReach measureSceneReach(const Scene& scene, const SceneMeshes& meshes) {
  SceneReach reach;
  reach.frames.resize(scene.objects.size());
  reach.boundCentres.resize(scene.objects.size());
  reach.boundRadii.resize(scene.objects.size());
  std::map<std::string, std::size_t> computed;  // instances of one mesh: one convex hull
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const SceneObject& object = scene.objects[k];
    if (object.casts) {
      const auto [at, fresh] = computed.emplace(object.mesh, k);
      reach.frames[k] = fresh ? std::make_shared<const FieldFrame>(computeFieldFrame(meshes[k])) : reach.frames[at->second];
    }
    // The bounding sphere of the mesh's bounding box, placed.
    const MeshBounds box = meshBounds(meshes[k]);
    reach.boundCentres[k] = object.toWorld(box.centre());
    reach.boundRadii[k] = 0.5 * glm::length(box.size()) * object.scale;
  }
  return reach;
}

std::optional<std::string> fieldNotNeeded(const Scene& scene, const SceneReach& reach, std::size_t k) {
  const SceneObject& occluder = scene.objects[k];
  if (!occluder.casts) return "casts no occlusion (casts: false)";
  if (!occluder.fieldPath.empty()) return "uses its baked field " + occluder.fieldPath;
  const double limit = fieldReach(scene, reach, k);
  const std::vector<ReceiverSpan> spans = receiverSpans(scene, reach, k);
  const auto nearest = std::min_element(spans.begin(), spans.end(), [](const ReceiverSpan& a, const ReceiverSpan& b) {
    return a.nearest < b.nearest;
  });
  if (nearest != spans.end() && nearest->nearest < limit) return std::nullopt;
  std::ostringstream reason;
  if (nearest == spans.end()) {
    reason << "no receiver in the scene (give it a ground or an object with \"receives\": true)";
  } else {
    reason << "no receiver within r_far (" << limit << "): the nearest, " << nearest->name << ", is "
           << nearest->nearest << " away";
  }
  return reason.str();
}

void fitFieldRanges(Scene& scene, const SceneMeshes& meshes, const SceneReach& reach, double maxError) {
  // The farthest distance, in the occluder's bounding radii, at which a receiver within its
  // r_far can lie: per object, then the largest over the instances that share its field.
  std::vector<double> farthest(scene.objects.size(), -1.0);
  std::vector<std::string> fieldKeys(scene.objects.size());
  ContentKeys contentKeys("");
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const SceneObject& occluder = scene.objects[k];
    if (!occluder.casts || !occluder.fieldPath.empty()) continue;
    fieldKeys[k] = contentKeys(meshes[k], occluder.bake);
    const double limit = fieldReach(scene, reach, k);
    double far = -1.0;
    for (const ReceiverSpan& span : receiverSpans(scene, reach, k))
      if (span.nearest < limit) far = std::max(far, std::min(limit, span.farthest));
    if (far >= 0) farthest[k] = far / (reach.frames[k]->boundingRadius * occluder.scale);
  }
  std::map<std::string, double> shared;
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
    if (farthest[k] >= 0) shared[fieldKeys[k]] = std::max(shared[fieldKeys[k]], farthest[k]);
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    if (farthest[k] < 0) continue;
    BakeSettings& bake = scene.objects[k].bake;
    // An occluder inside its unit bounding sphere subtends a cap of sin(alpha) <= 1 / r, so
    // A <= 1 / r^2: past 1 / sqrt(maxError) the fade and the cut-off lose at most maxError.
    const double used = shared[fieldKeys[k]];
    const double distance = maxError > 0 ? std::min(used, 1.0 / std::sqrt(maxError)) : used;
    // Quarter bounding radii, rounded up: small moves keep the settings, and so the cache key.
    const double needed = std::max(1.0, std::ceil(4.0 * distance) / 4.0);
    if (needed >= bake.rNear) continue;
    const double ratio = static_cast<double>(bake.rFar) / bake.rNear;
    bake.rNear = static_cast<float>(needed);
    bake.rFar = static_cast<float>(std::max(1.5, needed * ratio));
  }
}

ScenePlan planScene(const Scene& input, const std::string& sampler, double maxError) {
  ScenePlan plan;
  plan.scene = input;
  plan.meshes = loadSceneMeshes(plan.scene);
  plan.reach = measureSceneReach(plan.scene, plan.meshes);
  fitFieldRanges(plan.scene, plan.meshes, plan.reach, maxError);
  ContentKeys contentKeys(sampler);
  std::map<std::string, std::size_t> byContent;
  for (std::size_t k = 0; k < plan.scene.objects.size(); ++k) {
    if (const auto reason = fieldNotNeeded(plan.scene, plan.reach, k)) {
      plan.skipped.push_back({k, *reason});
      continue;
    }
    const std::string& content = contentKeys(plan.meshes[k], plan.scene.objects[k].bake);
    const auto [slot, fresh] = byContent.emplace(content, plan.fields.size());
    if (fresh) plan.fields.push_back({content, {}});
    plan.fields[slot->second].objects.push_back(k);
  }
  std::sort(plan.fields.begin(), plan.fields.end(),
            [](const PlannedField& a, const PlannedField& b) { return a.contentKey < b.contentKey; });
  if (plan.scene.selfOcclusion) {
    std::map<std::uint64_t, std::vector<std::size_t>> casters;  // by mesh hash
    for (std::size_t k = 0; k < plan.scene.objects.size(); ++k)
      if (plan.scene.objects[k].casts) casters[plan.meshes.hash(k)].push_back(k);
    for (auto& [hash, objects] : casters) plan.selfMeshes.push_back(std::move(objects));
  }
  return plan;
}

}  // namespace aof
