// Internal: a bounding-volume hierarchy over triangles in double precision, for any-hit ray
// queries (the reference path's coverage) and nearest-distance queries (simplification). Median split on the longest axis; leaves of <= 4.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace aof {

class TriangleBvh {
 public:
  explicit TriangleBvh(const std::vector<double>& triangles);  // 9 doubles per triangle
  // True when the ray origin + t direction, t > 0, hits a triangle (edges inclusive).
  bool occluded(const glm::dvec3& origin, const glm::dvec3& direction) const;
  // The distance from the point to the nearest triangle (infinite when there are none).
  double distance(const glm::dvec3& point) const { return distanceBeyond(point, 0.0); }
  // The same where it exceeds `bound`; otherwise some distance at most `bound`, found as soon
  // as any triangle is that near (what a largest-distance search needs, much sooner).
  double distanceBeyond(const glm::dvec3& point, double bound) const;

 private:
  struct Node {
    glm::dvec3 low, high;
    std::uint32_t first, count;  // leaf: triangle range; inner: count 0, children first, first + 1
  };
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end);
  std::vector<Node> nodes_;
  std::vector<glm::dvec3> vertices_;  // 3 per triangle, in BVH order
  std::vector<std::uint32_t> order_;
  std::vector<glm::dvec3> centroids_;
};

}  // namespace aof
