// What a scene needs baked, planned once for every command that bakes or renders it (aof bake
// SCENE, render, eval --scene): the scene placed, each caster's reach, its field ranges fitted
// to the receivers it can shade, and one field per distinct mesh and settings for the objects
// (instances) that share it.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/field_frame.h>
#include <aof/scene.h>

namespace aof {

// What the reach tests need of a placed scene, computed once: each caster's field frame
// (centre, bounding radius, hull; one per distinct mesh, shared by its instances; null for
// objects that cast nothing) and each object's world bounding sphere (of its mesh's bounding
// box).
struct SceneReach {
  std::vector<std::shared_ptr<const FieldFrame>> frames;
  std::vector<glm::dvec3> boundCentres;
  std::vector<double> boundRadii;
};
// `meshes` as loadSceneMeshes gives them.
SceneReach measureSceneReach(const Scene& scene, const SceneMeshes& meshes);

// Shrinks each caster's r_near and r_far (keeping their ratio) to what the scene needs: when
// every receiver within its r_far lies closer than r_near, r_near becomes the farthest such
// distance (rounded up to a quarter bounding radius; the largest over instances that share a
// field). Shading is unchanged, since no receiver reaches the fade, while the radial samples
// and the proxy volume cover only distances that occur. With an accuracy target (maxError >
// 0, AO units), r_near is also at most 1 / sqrt(maxError) bounding radii, beyond which the
// occluder's A is at most maxError. Bakes and renders apply it alike, so their cache keys
// agree.
void fitFieldRanges(Scene& scene, const SceneMeshes& meshes, const SceneReach& reach, double maxError = 0.0);

// Why object k needs no field baked (nullopt: it needs one): it casts nothing, it names a
// baked field, or no receiver lies within its r_far (the field would add exactly 0 everywhere).
std::optional<std::string> fieldNotNeeded(const Scene& scene, const SceneReach& reach, std::size_t k);

// One field the scene needs baked: a distinct mesh content and bake settings.
struct PlannedField {
  std::string contentKey;            // bakeKey for the plan's sampler, no device class
  std::vector<std::size_t> objects;  // the instances it serves, in scene order
};

struct PlannedSkip {
  std::size_t object = 0;
  std::string reason;  // fieldNotNeeded's
};

struct ScenePlan {
  Scene scene;                      // placed (restOn) and with its field ranges fitted
  SceneMeshes meshes;               // per object; instances share one
  SceneReach reach;
  std::vector<PlannedField> fields;  // in content-key order
  std::vector<PlannedSkip> skipped;  // the objects no field is baked for, in scene order
  // With the scene's self-occlusion: per distinct casting mesh (in mesh-hash order) its
  // casters, in scene order; they share one self-occlusion.
  std::vector<std::vector<std::size_t>> selfMeshes;
};

// Reads the meshes (loadSceneMeshes), measures the reach, fits the ranges (fitFieldRanges
// with maxError) and groups the casters that need a field by content key (`sampler` is part
// of it: opencl, embree or reference). Each mesh is hashed once, whatever its instances.
ScenePlan planScene(const Scene& scene, const std::string& sampler, double maxError = 0.0);

}  // namespace aof
