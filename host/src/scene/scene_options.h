// What a glTF scene takes from the scene-file format (scene_json.cpp): its extras are read with
// the same keys, limits and messages as a scene file's.
#pragma once

#include <string>

#include <aof/scene.h>

namespace aof {

// `extrasJson` is an extras value as raw JSON (empty: none); only its `aof` member is read.
// Scene keys: image, camera, ambient, light, background, ground. `key` names the extras in
// messages (`scenes[0].extras`).
void applySceneExtras(const std::string& extrasJson, const std::string& file, const std::string& key, Scene& scene);
// Object keys: casts, receives, colour, field, bake.
void applyObjectExtras(const std::string& extrasJson, const std::string& file, const std::string& key,
                       SceneObject& object);

}  // namespace aof
