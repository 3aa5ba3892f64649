#include <aof/ground_truth.h>
#include <aof/scene.h>

#include <cmath>

#include <glm/geometric.hpp>

namespace aof {

SceneGroundTruth::SceneGroundTruth(const PreparedScene& prepared) : prepared_(prepared) {
  for (std::size_t i = 0; i < prepared.scene.objects.size(); ++i)
    occluders_.push_back(prepared.scene.objects[i].casts ? std::make_unique<RayTracedOccluder>(prepared.meshes[i]) : nullptr);
}

SceneGroundTruth::~SceneGroundTruth() = default;

bool SceneGroundTruth::anyHit(const glm::dvec3& pointWorld, const glm::dvec3& direction, int receiver) const {
  for (std::size_t k = 0; k < occluders_.size(); ++k) {
    if (!occluders_[k] || static_cast<int>(k) == receiver) continue;
    const SceneObject& object = prepared_.scene.objects[k];
    if (occluders_[k]->occluded(object.toMesh(pointWorld), glm::inverse(object.rotation) * direction)) return true;
  }
  return false;
}

double SceneGroundTruth::occlusion(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver, int rays,
                                   std::uint64_t seed) const {
  return cosineCoverage(glm::normalize(normalWorld), rays, seed,
                        [&](const glm::dvec3& direction) { return anyHit(pointWorld, direction, receiver); });
}

void SceneGroundTruth::solidAngle(const glm::dvec3& pointWorld, int receiver, int rays, std::uint64_t seed, double& Omega,
                                  glm::dvec3& Upsilon) const {
  sphereCoverage(rays, seed, [&](const glm::dvec3& direction) { return anyHit(pointWorld, direction, receiver); }, Omega, Upsilon);
}

}  // namespace aof
