#include <aof/ground_truth.h>
#include <aof/scene.h>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>

namespace aof {

SceneGroundTruth::SceneGroundTruth(const PreparedScene& prepared) : prepared_(prepared) {
  for (std::size_t i = 0; i < prepared.scene.objects.size(); ++i)
    occluders_.push_back(prepared.scene.objects[i].casts ? std::make_unique<RayTracedOccluder>(prepared.meshes[i]) : nullptr);
}

SceneGroundTruth::~SceneGroundTruth() = default;

double SceneGroundTruth::occlusion(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver, int rays,
                                   std::uint64_t seed) const {
  // Stratified cosine-weighted rays, as RayTracedOccluder::ambientOcclusion, but tested
  // against every other caster in its own mesh coordinates.
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(rays)))));
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  const glm::dvec3 n = glm::normalize(normalWorld);
  const glm::dvec3 helper = std::fabs(n.x) > 0.5 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(helper, n)), b = glm::cross(n, t);
  int hits = 0;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double u1 = (i + jitter(random)) / side, u2 = (j + jitter(random)) / side;
      const double radial = std::sqrt(u1), phi = 6.283185307179586 * u2;
      const glm::dvec3 direction = radial * std::cos(phi) * t + radial * std::sin(phi) * b + std::sqrt(std::max(0.0, 1.0 - u1)) * n;
      for (std::size_t k = 0; k < occluders_.size(); ++k) {
        if (!occluders_[k] || static_cast<int>(k) == receiver) continue;
        const SceneObject& object = prepared_.scene.objects[k];
        if (occluders_[k]->occluded(object.toMesh(pointWorld), glm::inverse(object.rotation) * direction)) {
          ++hits;
          break;
        }
      }
    }
  }
  return static_cast<double>(hits) / (side * side);
}

}  // namespace aof
