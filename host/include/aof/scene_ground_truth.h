// Ray-traced ground truth for a prepared scene's receivers (Embree), what render's reference
// mode and eval --scene compare the fields with.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/prepared_scene.h>

namespace aof {

// Ray-traced ground truth for a scene's receivers: rays from a receiver hit any casting
// object other than the receiver itself (the true union, not the product of fields).
class SceneGroundTruth {
 public:
  explicit SceneGroundTruth(const PreparedScene& prepared);
  ~SceneGroundTruth();
  double occlusion(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver, int rays,
                   std::uint64_t seed) const;
  // Everything, the receiver itself included (what a render with self-occlusion shows): rays
  // meet the receiver's own mesh from the offset a self-occlusion bake uses above the point.
  double completeOcclusion(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver, int rays,
                           std::uint64_t seed) const;
  // The method with exact inputs: 1 - prod_k (1 - Acap(Omega_k, n . Upsilon_k)) over the
  // other casters, each Omega_k, Upsilon_k ray traced over the whole sphere.
  double exactCapModel(const glm::dvec3& pointWorld, const glm::dvec3& normalWorld, int receiver, int rays,
                       std::uint64_t seed) const;

 private:
  bool anyHit(const glm::dvec3& pointWorld, const glm::dvec3& direction, int receiver) const;
  bool hits(std::size_t occluder, const glm::dvec3& pointWorld, const glm::dvec3& direction) const;
  const PreparedScene& prepared_;
  // Per object, null if not casting; instances of one mesh share one.
  std::vector<std::shared_ptr<const class RayTracedOccluder>> occluders_;
};

}  // namespace aof
