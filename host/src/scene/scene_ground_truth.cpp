#include <aof/ground_truth.h>
#include "util/kernel_math.h"
#include <aof/scene.h>
#include <aof/scene_ground_truth.h>
#include <aof/prepared_scene.h>

#include <cmath>
#include <map>

#include <glm/geometric.hpp>

namespace aof {

SceneGroundTruth::SceneGroundTruth(const PreparedScene& prepared) : prepared_(prepared) {
  std::map<std::uint64_t, std::shared_ptr<const RayTracedOccluder>> byMesh;  // one Embree scene per mesh
  for (std::size_t i = 0; i < prepared.scene.objects.size(); ++i) {
    if (!prepared.scene.objects[i].casts) {
      occluders_.push_back(nullptr);
      continue;
    }
    auto& shared = byMesh[prepared.meshes.hash(i)];
    if (!shared) shared = std::make_shared<const RayTracedOccluder>(prepared.meshes[i]);
    occluders_.push_back(shared);
  }
}

SceneGroundTruth::~SceneGroundTruth() = default;

bool SceneGroundTruth::hits(std::size_t k, const glm::dvec3& pointWorld, const glm::dvec3& direction) const {
  const SceneObject& object = prepared_.scene.objects[k];
  return occluders_[k]->occluded(object.toMesh(pointWorld), glm::inverse(object.rotation) * direction);
}

bool SceneGroundTruth::anyHit(const glm::dvec3& pointWorld, const glm::dvec3& direction, int receiver) const {
  for (std::size_t k = 0; k < occluders_.size(); ++k)
    if (occluders_[k] && static_cast<int>(k) != receiver && hits(k, pointWorld, direction)) return true;
  return false;
}

double SceneGroundTruth::occlusion(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver, int rays,
                                   std::uint64_t seed) const {
  return cosineCoverage(glm::normalize(normalWorld), rays, seed,
                        [&](const glm::dvec3& direction) { return anyHit(pointWorld, direction, receiver); });
}

double SceneGroundTruth::completeOcclusion(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver,
                                           int rays, std::uint64_t seed) const {
  const glm::dvec3 n = glm::normalize(normalWorld);
  const bool own = receiver >= 0 && static_cast<std::size_t>(receiver) < occluders_.size() && occluders_[receiver];
  const glm::dvec3 above =
      own ? pointWorld + SelfOcclusionSettings().offset * occluders_[receiver]->boundingRadius() *
                             prepared_.scene.objects[receiver].scale * n
          : pointWorld;
  return cosineCoverage(n, rays, seed, [&](const glm::dvec3& direction) {
    return anyHit(pointWorld, direction, receiver) || (own && hits(static_cast<std::size_t>(receiver), above, direction));
  });
}

double SceneGroundTruth::exactCapModel(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver,
                                       int rays, std::uint64_t seed) const {
  const glm::dvec3 n = glm::normalize(normalWorld);
  double visibility = 1.0;
  for (std::size_t k = 0; k < occluders_.size(); ++k) {
    if (!occluders_[k] || static_cast<int>(k) == receiver) continue;
    double Omega;
    glm::dvec3 Upsilon;
    sphereCoverage(
        rays, seed + k, [&](const glm::dvec3& direction) { return hits(k, pointWorld, direction); }, Omega, Upsilon);
    if (Omega > 0) visibility *= 1.0 - mathd::aofAcap(Omega, glm::dot(n, Upsilon));
  }
  return 1.0 - visibility;
}

}  // namespace aof
