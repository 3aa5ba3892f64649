// Ray-traced ground truth (Embree 3): ambient occlusion by stratified cosine-weighted rays,
// and the exact Omega and Upsilon of METHOD.md by rays over the whole sphere, so that the cap
// model can be evaluated with exact inputs.
#pragma once

#include <cstdint>
#include <memory>

#include <glm/vec3.hpp>

#include <aof/mesh.h>

namespace aof {

struct SolidAngle {
  double Omega = 0.0;             // sr
  glm::dvec3 Upsilon{0.0};        // unit average occluded direction (0 when Omega = 0)
};

class RayTracedOccluder {
 public:
  // Builds an Embree scene (robust flag) of the mesh, in its own coordinates; the mesh is
  // recentred internally so that float precision does not depend on where it sits.
  explicit RayTracedOccluder(const Mesh& mesh);
  ~RayTracedOccluder();
  RayTracedOccluder(const RayTracedOccluder&) = delete;
  RayTracedOccluder& operator=(const RayTracedOccluder&) = delete;

  // A(x, n) from `rays` stratified cosine-weighted rays (rounded up to a square grid),
  // jittered by a generator seeded with `seed`: deterministic for the same arguments.
  double ambientOcclusion(const glm::dvec3& point, const glm::dvec3& normal, int rays, std::uint64_t seed) const;

  // Omega and Upsilon from `rays` stratified directions over the whole sphere.
  SolidAngle solidAngle(const glm::dvec3& point, int rays, std::uint64_t seed) const;

  // Whether the ray origin + t direction (mesh coordinates, t > 0) hits the mesh.
  bool occluded(const glm::dvec3& origin, const glm::dvec3& direction) const;

  double boundingRadius() const { return radius_; }

 private:
  struct Scene;
  std::unique_ptr<Scene> scene_;
  glm::dvec3 offset_{0.0};
  double radius_ = 1.0;
};

}  // namespace aof
