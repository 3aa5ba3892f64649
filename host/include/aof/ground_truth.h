// Ray-traced ground truth (Embree 3): ambient occlusion by stratified cosine-weighted rays,
// and the exact Omega and Upsilon of METHOD.md by rays over the whole sphere, so that the cap
// model can be evaluated with exact inputs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <aof/mesh.h>

namespace aof {

// Calls visit(direction) for `rays` stratified directions (rounded up to a square grid),
// jittered by a generator seeded with `seed`: cosine-weighted around the unit normal n, so
// that the mean visibility is A (1/pi of the cosine-weighted integral).
template <typename Visit>
void forEachCosineDirection(const glm::dvec3& n, int rays, std::uint64_t seed, Visit visit) {
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(rays)))));
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  // An orthonormal basis around n (Duff et al. 2017).
  const double sign = std::copysign(1.0, n.z), a = -1.0 / (sign + n.z), c = n.x * n.y * a;
  const glm::dvec3 t(1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x), b(c, sign + n.y * n.y * a, -n.y);
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double u1 = (i + jitter(random)) / side, u2 = (j + jitter(random)) / side;
      const double radial = std::sqrt(u1), phi = 6.283185307179586 * u2;
      visit(radial * std::cos(phi) * t + radial * std::sin(phi) * b + std::sqrt(std::max(0.0, 1.0 - u1)) * n);
    }
  }
}

// Calls visit(direction) for `rays` stratified directions uniform over the sphere.
template <typename Visit>
void forEachSphereDirection(int rays, std::uint64_t seed, Visit visit) {
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(rays)))));
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double z = 1.0 - 2.0 * (i + jitter(random)) / side, phi = 6.283185307179586 * (j + jitter(random)) / side;
      const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
      visit(glm::dvec3(s * std::cos(phi), s * std::sin(phi), z));
    }
  }
}

// Omega and Upsilon from directions over the sphere and a hit test.
template <typename Occluded>
void sphereCoverage(int rays, std::uint64_t seed, Occluded occluded, double& Omega, glm::dvec3& Upsilon) {
  int hits = 0, count = 0;
  glm::dvec3 sum(0.0);
  forEachSphereDirection(rays, seed, [&](const glm::dvec3& direction) {
    ++count;
    if (occluded(direction)) {
      ++hits;
      sum += direction;
    }
  });
  Omega = 12.566370614359172 * hits / count;
  Upsilon = hits > 0 && glm::length(sum) > 0.0 ? glm::normalize(sum) : glm::dvec3(0.0);
}

// Mean visibility over cosine-weighted directions: the ambient occlusion A.
template <typename Occluded>
double cosineCoverage(const glm::dvec3& n, int rays, std::uint64_t seed, Occluded occluded) {
  int hits = 0, count = 0;
  forEachCosineDirection(n, rays, seed, [&](const glm::dvec3& direction) {
    ++count;
    hits += occluded(direction);
  });
  return static_cast<double>(hits) / count;
}

struct SolidAngle {
  double Omega = 0.0;       // sr
  glm::dvec3 Upsilon{0.0};  // unit average occluded direction (0 when Omega = 0)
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
