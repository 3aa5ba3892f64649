// Each scene object's mesh, read once per file, and the objects placed to rest on others.
#include <aof/error.h>
#include <aof/scene.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace aof {

namespace {
// The lowest and highest world y of an object's mesh as placed.
std::pair<double, double> verticalExtent(const SceneObject& object, const Mesh& mesh) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& p : mesh.positions) {
    const double y = object.toWorld(p).y;
    low = std::min(low, y);
    high = std::max(high, y);
  }
  return {low, high};
}
}  // namespace

void SceneMeshes::add(Mesh mesh) {
  hashes_.push_back(meshHash(mesh));
  meshes_.push_back(std::make_shared<const Mesh>(std::move(mesh)));
}

void SceneMeshes::addShared(std::size_t sameAsObject) {
  AOF_CHECK(sameAsObject < meshes_.size());
  meshes_.push_back(meshes_[sameAsObject]);
  hashes_.push_back(hashes_[sameAsObject]);
}

SceneMeshes loadSceneMeshes(Scene& scene) {
  SceneMeshes meshes;
  std::map<std::string, std::size_t> loaded;  // instances of one file are read once
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    SceneObject& object = scene.objects[i];
    const auto [at, fresh] = loaded.emplace(object.mesh, meshes.size());
    if (!fresh) {
      meshes.addShared(at->second);
    } else if (scene.embeddedMeshes && scene.embeddedMeshes->count(object.mesh)) {
      meshes.add(scene.embeddedMeshes->at(object.mesh));
    } else {
      meshes.add(loadMesh(object.mesh));
    }
    if (!object.restOn.empty()) {
      double top = scene.groundHeight;
      for (std::size_t j = 0; j < i; ++j)
        if (scene.objects[j].name == object.restOn) top = verticalExtent(scene.objects[j], meshes[j]).second;
      object.translation.y += top - verticalExtent(object, meshes[i]).first;
    }
  }
  return meshes;
}

}  // namespace aof
