// A scene ready to render or evaluate: its plan (scene_plan.h) with every field it needs
// loaded or baked, once per distinct mesh and settings, and its casters' self-occlusion.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/bake.h>
#include <aof/field_evaluator.h>
#include <aof/scene.h>
#include <aof/self_occlusion.h>

namespace aof {

struct PreparedScene {
  Scene scene;         // placed, with its field ranges fitted (planScene)
  SceneMeshes meshes;  // per object
  // Per object: set for the casters that reach a receiver or name a baked field; instances
  // of one field share one evaluator (and the renderer one set of textures).
  std::vector<std::shared_ptr<const FieldEvaluator>> fields;
  // Per object: per shading vertex (shading_vertices.h) of its mesh, for casters when the
  // scene has self-occlusion; instances share one.
  std::vector<std::shared_ptr<const SelfOcclusion>> selfOcclusion;
};

// Fields only for the casters that can reach a receiver (fieldNotNeeded), with the field
// ranges fitFieldRanges gives, each baked or read once for all its instances. With a cache,
// fields come from it when it holds them and are stored when baked; with maxError > 0, the
// field `aof bake --max-error` chose.
class FieldCache;
PreparedScene prepareScene(const Scene& scene, const std::string& device, const BakeProgress& progress = {},
                           const FieldCache* cache = nullptr, double maxError = 0.0);

// The CPU evaluation of the scene's occlusion at a world-space receiver: 1 - prod (1 - A_k)
// over casting objects k other than `receiver` (an object index, or -1 for the ground).
float sceneOcclusion(const PreparedScene& prepared, const glm::dvec3& pointWorld, const glm::dvec3& normalWorld,
                     int receiver);

}  // namespace aof
