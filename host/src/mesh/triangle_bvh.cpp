#include "mesh/triangle_bvh.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace aof {

TriangleBvh::TriangleBvh(const std::vector<double>& triangles) {
  const std::uint32_t count = static_cast<std::uint32_t>(triangles.size() / 9);
  std::vector<glm::dvec3> input(3 * count);
  for (std::uint32_t i = 0; i < 3 * count; ++i)
    input[i] = {triangles[3 * i], triangles[3 * i + 1], triangles[3 * i + 2]};
  centroids_.resize(count);
  order_.resize(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    centroids_[t] = (input[3 * t] + input[3 * t + 1] + input[3 * t + 2]) / 3.0;
    order_[t] = t;
  }
  vertices_ = input;
  nodes_.reserve(2 * count + 1);
  nodes_.push_back({});
  if (count > 0) build(0, 0, count);
  std::vector<glm::dvec3> ordered(3 * count);
  for (std::uint32_t i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) ordered[3 * i + k] = input[3 * order_[i] + k];
  vertices_.swap(ordered);
}

void TriangleBvh::build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) {
  glm::dvec3 low(INFINITY), high(-INFINITY), centroidLow(INFINITY), centroidHigh(-INFINITY);
  for (std::uint32_t i = begin; i < end; ++i) {
    for (int k = 0; k < 3; ++k) {
      low = glm::min(low, vertices_[3 * order_[i] + k]);
      high = glm::max(high, vertices_[3 * order_[i] + k]);
    }
    centroidLow = glm::min(centroidLow, centroids_[order_[i]]);
    centroidHigh = glm::max(centroidHigh, centroids_[order_[i]]);
  }
  nodes_[node].low = low;
  nodes_[node].high = high;
  const glm::dvec3 extent = centroidHigh - centroidLow;
  if (end - begin <= 4 || std::max({extent.x, extent.y, extent.z}) <= 0.0) {
    nodes_[node].first = begin;
    nodes_[node].count = end - begin;
    return;
  }
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  const std::uint32_t middle = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) { return centroids_[a][axis] < centroids_[b][axis]; });
  const std::uint32_t left = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[node].first = left;
  nodes_[node].count = 0;
  build(left, begin, middle);
  build(left + 1, middle, end);
}

bool TriangleBvh::occluded(const glm::dvec3& origin, const glm::dvec3& direction) const {
  if (order_.empty()) return false;
  const glm::dvec3 inverse = 1.0 / direction;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    // Slab test; infinities from zero direction components behave correctly.
    const glm::dvec3 t0 = (node.low - origin) * inverse, t1 = (node.high - origin) * inverse;
    const glm::dvec3 tNear = glm::min(t0, t1), tFar = glm::max(t0, t1);
    double enter = std::max({tNear.x, tNear.y, tNear.z, 0.0});
    double exit = std::min({tFar.x, tFar.y, tFar.z});
    if (std::isnan(enter) || std::isnan(exit)) enter = 0.0, exit = INFINITY;  // 0 * inf on a slab
    if (enter > exit) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      // Moller-Trumbore with inclusive edges, like the rasteriser's edge functions.
      const glm::dvec3& v0 = vertices_[3 * i];
      const glm::dvec3 e1 = vertices_[3 * i + 1] - v0, e2 = vertices_[3 * i + 2] - v0;
      const glm::dvec3 pvec = glm::cross(direction, e2);
      const double det = glm::dot(e1, pvec);
      if (det == 0.0) continue;
      const double inv = 1.0 / det;
      const glm::dvec3 tvec = origin - v0;
      const double u = glm::dot(tvec, pvec) * inv;
      if (u < 0.0 || u > 1.0) continue;
      const glm::dvec3 qvec = glm::cross(tvec, e1);
      const double v = glm::dot(direction, qvec) * inv;
      if (v < 0.0 || u + v > 1.0) continue;
      if (glm::dot(e2, qvec) * inv > 0.0) return true;
    }
  }
  return false;
}

namespace {

double segmentDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// The plane's distance when the point projects inside the triangle, else the nearest edge's.
double triangleDistance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 normal = glm::cross(b - a, c - a);
  const double area2 = glm::dot(normal, normal);
  if (area2 > 0.0) {
    const glm::dvec3 q = p - normal * (glm::dot(p - a, normal) / area2);
    const bool inside = glm::dot(glm::cross(b - a, q - a), normal) >= 0.0 &&
                        glm::dot(glm::cross(c - b, q - b), normal) >= 0.0 &&
                        glm::dot(glm::cross(a - c, q - c), normal) >= 0.0;
    if (inside) return std::fabs(glm::dot(p - a, normal)) / std::sqrt(area2);
  }
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

double boxDistance(const glm::dvec3& p, const glm::dvec3& low, const glm::dvec3& high) {
  return glm::length(glm::max(glm::max(low - p, p - high), glm::dvec3(0.0)));
}

}  // namespace

double TriangleBvh::distanceBeyond(const glm::dvec3& point, double bound) const {
  double nearest = INFINITY;
  if (order_.empty()) return nearest;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (boxDistance(point, node.low, node.high) >= nearest) continue;
    if (node.count == 0) {
      // The nearer child last, so that it is searched first.
      const std::uint32_t left = node.first, right = node.first + 1;
      const bool leftNearer = boxDistance(point, nodes_[left].low, nodes_[left].high) <
                              boxDistance(point, nodes_[right].low, nodes_[right].high);
      stack[top++] = leftNearer ? right : left;
      stack[top++] = leftNearer ? left : right;
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
      nearest = std::min(nearest, triangleDistance(point, vertices_[3 * i], vertices_[3 * i + 1], vertices_[3 * i + 2]));
    if (nearest <= bound) return nearest;
  }
  return nearest;
}

}  // namespace aof
