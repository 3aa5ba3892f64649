// Test scenes (docs/SCENES.md): a camera, lights, a ground plane and objects placed by a
// rigid transform with uniform scale, each casting and/or receiving occlusion.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <aof/bake.h>
#include <aof/mesh.h>

namespace aof {

struct SceneObject {
  std::string name;
  std::string mesh;  // resolved path, or builtin:...
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  double scale = 1.0;
  bool casts = true, receives = true;
  glm::vec3 colour{0.8f, 0.8f, 0.8f};
  std::string fieldPath;  // empty: bake with `bake` when the scene is prepared
  std::string restOn;     // "ground" or an earlier object's name: placed so it rests on it
  BakeSettings bake;

  glm::dvec3 toWorld(const glm::dvec3& p) const { return translation + scale * (rotation * p); }
  glm::dvec3 toMesh(const glm::dvec3& p) const { return glm::inverse(rotation) * ((p - translation) / scale); }
};

// A render holds about 60 bytes per pixel (G-buffer, occlusion, image, read-backs): the
// largest image is 8192 pixels a side and 4096 x 4096 in all (about 1 GB), not 8192 x 8192
// (3.3 GB, issue 15).
constexpr int kMaxImageSide = 8192;
constexpr long long kMaxImagePixels = 4096LL * 4096LL;

struct Scene {
  std::string path;  // for messages
  int width = 640, height = 480;
  glm::dvec3 eye{3.0, 2.0, 4.0}, target{0.0}, up{0.0, 1.0, 0.0};
  double fovYDegrees = 45.0;
  // Clip distances from the eye (a glTF camera's znear, zfar); 0: from the eye-target
  // distance (1e-3 and 1e3 times it).
  double clipNear = 0.0, clipFar = 0.0;
  glm::vec3 ambient{0.9f, 0.92f, 1.0f};
  std::optional<glm::vec3> lightDirection;  // towards the light, unit
  glm::vec3 lightColour{0.0f};
  glm::vec3 background{0.55f, 0.62f, 0.72f};
  bool hasGround = true;
  bool groundGiven = false;  // the file said whether it wants a ground (key "ground")
  bool groundAdded = false;  // the reader put one under a scene that had no receiver (glTF)
  double groundHeight = 0.0, groundSize = 20.0;
  glm::vec3 groundColour{0.75f, 0.75f, 0.72f};
  // Each casting object's occlusion of itself (self_occlusion.h) shades it too (key
  // "selfOcclusion", --no-self).
  bool selfOcclusion = true;
  std::vector<SceneObject> objects;
  // Meshes that live in the scene file itself (glTF), by the name objects[i].mesh gives them.
  std::shared_ptr<const std::map<std::string, Mesh>> embeddedMeshes;
};

// Parses a scene file (JSON, or glTF 2.0 by extension); paths are resolved relative to it. Throws aof::Error (Input) with a
// one-line message naming the file and the key (`objects[2].scale: ...`).
Scene loadScene(const std::string& path);
Scene parseScene(const std::string& json, const std::string& path);

// glTF 2.0 scenes (.gltf, .glb; docs/SCENES.md): one object per node with a mesh, its
// triangles read into the scene (instances of one mesh share them), placed by the node's
// world transform; a non-uniform or mirrored one is applied to the vertices. Cameras,
// materials' base colour and `extras.aof` (scene and node options) are read. Throws
// aof::Error (Input) with one line naming the file and the glTF element.
bool isGltfScene(const std::string& path);
Scene loadGltfScene(const std::string& path);
// From the file's bytes (binary when they start with "glTF"); external buffers are read
// relative to `path`.
Scene parseGltfScene(const std::string& bytes, const std::string& path);

// Each object's mesh, by object index; instances of one file share one copy (and its hash),
// so that thousands of instances cost one mesh's memory.
class SceneMeshes {
 public:
  const Mesh& operator[](std::size_t object) const { return *meshes_[object]; }
  std::size_t size() const { return meshes_.size(); }
  bool empty() const { return meshes_.empty(); }
  // meshHash of object's mesh, computed once per distinct mesh.
  std::uint64_t hash(std::size_t object) const { return hashes_[object]; }
  // The next object's mesh: a new one, or another object's (shared).
  void add(Mesh mesh);
  void addShared(std::size_t sameAsObject);

 private:
  std::vector<std::shared_ptr<const Mesh>> meshes_;
  std::vector<std::uint64_t> hashes_;
};

// Reads every object's mesh and applies `restOn` (the scene's placements change): one mesh
// per object, each file read once.
SceneMeshes loadSceneMeshes(Scene& scene);

}  // namespace aof
