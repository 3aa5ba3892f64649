#include "bake/occluder_clusters.h"

#include <aof/error.h>
#include "mesh/simplify.h"
#include "util/parallel.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace aof {
namespace {

// Favours clusters whose normals agree (cone culling) over the tightest spheres, as
// meshoptimizer's documentation suggests for back-face culling.
constexpr float kConeWeight = 0.25f;

// The box's bounds; they are bounds of floats, so exact as floats.
void setBox(const glm::dvec3& low, const glm::dvec3& high, AofCluster& cluster) {
  cluster.lowX = static_cast<float>(low.x);
  cluster.lowY = static_cast<float>(low.y);
  cluster.lowZ = static_cast<float>(low.z);
  cluster.highX = static_cast<float>(high.x);
  cluster.highY = static_cast<float>(high.y);
  cluster.highZ = static_cast<float>(high.z);
}

glm::dvec3 asFloats(const glm::dvec3& p) {
  return glm::dvec3(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
}

// The sphere at centreF (floats) of `radius` (measured from centreF), grown by a relative
// margin that covers the device's float arithmetic on it.
void setSphere(const glm::dvec3& centreF, double radius, AofCluster& cluster) {
  cluster.centreX = static_cast<float>(centreF.x);
  cluster.centreY = static_cast<float>(centreF.y);
  cluster.centreZ = static_cast<float>(centreF.z);
  cluster.radius = static_cast<float>(radius * (1.0 + 1e-5) + 1e-6 * (1.0 + glm::length(centreF)));
}

// The box and a sphere around the vertices as floats: the centroid and the largest distance.
void boundingSphere(const std::vector<glm::dvec3>& points, AofCluster& cluster) {
  glm::dvec3 low(INFINITY), high(-INFINITY);
  for (const glm::dvec3& p : points) low = glm::min(low, p), high = glm::max(high, p);
  setBox(low, high, cluster);
  glm::dvec3 centre(0.0);
  for (const glm::dvec3& p : points) centre += p;
  const glm::dvec3 centreF = asFloats(centre / static_cast<double>(points.size()));
  double radius = 0.0;
  for (const glm::dvec3& p : points) radius = std::max(radius, glm::length(p - centreF));
  setSphere(centreF, radius, cluster);
}

// The cone around the unit normals (b - a) x (c - a) of the cluster's non-degenerate
// triangles: their mean direction and the sine of the widest angle to it, rounded up; 2 when
// the normals are not within a hemisphere of the mean.
void normalCone(const std::vector<glm::dvec3>& normals, AofCluster& cluster) {
  glm::dvec3 sum(0.0);
  for (const glm::dvec3& n : normals) sum += n;
  cluster.axisX = cluster.axisY = cluster.axisZ = 0.0f;
  cluster.sinSpread = 2.0f;
  if (normals.empty() || !(glm::length(sum) > 0.0)) return;
  const glm::dvec3 axis = glm::normalize(sum);
  double cosMin = 1.0;
  for (const glm::dvec3& n : normals) cosMin = std::min(cosMin, glm::dot(n, axis));
  if (!(cosMin > 0.05)) return;
  const double sinSpread = std::sqrt(std::max(0.0, 1.0 - cosMin * cosMin));
  cluster.axisX = static_cast<float>(axis.x);
  cluster.axisY = static_cast<float>(axis.y);
  cluster.axisZ = static_cast<float>(axis.z);
  cluster.sinSpread = static_cast<float>(std::min(1.0, sinSpread * (1.0 + 1e-4) + 1e-4));
}


// The order in which a cluster's triangles fill its soup blocks of AOF_SOUP_BLOCK: sorted
// along the direction in which their normals spread most (the principal axis of the normals'
// second moments about their mean), so that each block's triangles face alike and a block
// that faces wholly away from a sample point is dropped after one determinant (coverage.cl).
// Ties keep the meshlet's order: deterministic.
std::vector<unsigned> blockOrder(const std::vector<glm::dvec3>& normals) {
  std::vector<unsigned> order(normals.size());
  for (unsigned t = 0; t < order.size(); ++t) order[t] = t;
  if (normals.size() <= AOF_SOUP_BLOCK) return order;
  glm::dvec3 mean(0.0);
  for (const glm::dvec3& n : normals) mean += n;
  mean /= static_cast<double>(normals.size());
  glm::dmat3 moments(0.0);
  for (const glm::dvec3& n : normals) moments += glm::outerProduct(n - mean, n - mean);
  // power iteration from the axis of the largest diagonal moment
  glm::dvec3 axis(0.0);
  axis[moments[0][0] >= moments[1][1] && moments[0][0] >= moments[2][2] ? 0 : moments[1][1] >= moments[2][2] ? 1 : 2] = 1.0;
  for (int iteration = 0; iteration < 16; ++iteration) {
    const glm::dvec3 next = moments * axis;
    if (!(glm::length(next) > 0.0)) return order;
    axis = glm::normalize(next);
  }
  std::vector<double> along(normals.size());
  for (std::size_t t = 0; t < normals.size(); ++t) along[t] = glm::dot(normals[t], axis);
  std::stable_sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return along[a] < along[b]; });
  return order;
}
using Triangle = std::array<unsigned, 3>;

glm::dvec3 vertexAt(const std::vector<float>& positions, unsigned v) {
  return glm::dvec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
}

// A cluster of `triangles` (vertex indices into positions, 3 floats each), its triangles
// appended to `soup` in blocks: its box, sphere and normal cone.
AofCluster makeCluster(const std::vector<Triangle>& triangles, const std::vector<float>& positions,
                       std::vector<float>& soupStore) {
  AofCluster cluster{};
  cluster.soupOffset = static_cast<aof_u32>(soupStore.size());
  cluster.triangleCount = static_cast<aof_u32>(triangles.size());
  const std::size_t blocks = (triangles.size() + AOF_SOUP_BLOCK - 1) / AOF_SOUP_BLOCK;
  soupStore.resize(soupStore.size() + blocks * 9 * AOF_SOUP_BLOCK, 0.0f);
  float* soup = soupStore.data() + cluster.soupOffset;
  std::vector<unsigned> vertices;  // each once, in order of first use
  for (const Triangle& t : triangles)
    for (const unsigned v : t)
      if (std::find(vertices.begin(), vertices.end(), v) == vertices.end()) vertices.push_back(v);
  std::vector<glm::dvec3> points, normals;
  for (const unsigned v : vertices) points.push_back(vertexAt(positions, v));
  // every triangle's unit normal (zero for a degenerate one: sorted with the rest, left out
  // of the cone)
  std::vector<glm::dvec3> triangleNormals(triangles.size(), glm::dvec3(0.0));
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const glm::dvec3 a = vertexAt(positions, triangles[t][0]);
    const glm::dvec3 normal =
        glm::cross(vertexAt(positions, triangles[t][1]) - a, vertexAt(positions, triangles[t][2]) - a);
    if (glm::length(normal) > 0.0) {
      triangleNormals[t] = glm::normalize(normal);
      normals.push_back(triangleNormals[t]);
    }
  }
  const std::vector<unsigned> order = blockOrder(triangleNormals);
  for (unsigned slot = 0; slot < triangles.size(); ++slot) {
    const Triangle& corner = triangles[order[slot]];
    float* block = soup + (slot / AOF_SOUP_BLOCK) * 9 * AOF_SOUP_BLOCK + slot % AOF_SOUP_BLOCK;
    for (int k = 0; k < 3; ++k)
      for (int axis = 0; axis < 3; ++axis) block[(3 * k + axis) * AOF_SOUP_BLOCK] = positions[3 * corner[k] + axis];
  }
  if (!points.empty()) boundingSphere(points, cluster);
  normalCone(normals, cluster);
  return cluster;
}

constexpr double kTwinFirstTarget = 0.5;

// Each cluster's triangles simplified on their own, their border locked (meshoptimizer), so
// that the twins of neighbouring clusters still meet, and a twin lies within its cluster's
// box and sphere (its vertices are some of the cluster's). meshoptimizer's error is an
// estimate: the twins' deviation from the occluder is measured, and the target tightened
// until it is within occluder.twinDeviation.
void buildTwins(const OccluderGeometry& occluder, const std::vector<std::vector<Triangle>>& clusterTriangles,
                const std::vector<float>& positions, OccluderClusters& result) {
  Mesh original;
  original.positions = occluder.positions;
  original.triangles = occluder.triangles;
  // meshoptimizer's estimate read 0.0052 for a target of 0.0034 on the bunny: start lower
  double target = kTwinFirstTarget * occluder.twinDeviation;
  for (int pass = 0;; ++pass) {
    std::vector<std::vector<Triangle>> twins(clusterTriangles.size());
    parallelFor(clusterTriangles.size(), [&](std::size_t c) {
      const std::vector<Triangle>& triangles = clusterTriangles[c];
      // the cluster's own vertices, locally numbered: meshoptimizer's work is the cluster's
      std::vector<unsigned> vertices, local;
      for (const Triangle& t : triangles)
        for (const unsigned v : t) {
          auto found = std::find(vertices.begin(), vertices.end(), v);
          local.push_back(static_cast<unsigned>(found - vertices.begin()));
          if (found == vertices.end()) vertices.push_back(v);
        }
      std::vector<float> localPositions;
      for (const unsigned v : vertices)
        for (int k = 0; k < 3; ++k) localPositions.push_back(positions[3 * v + k]);
      const float scale = meshopt_simplifyScale(localPositions.data(), vertices.size(), 3 * sizeof(float));
      std::vector<unsigned> simplified(local.size());
      simplified.resize(meshopt_simplify(simplified.data(), local.data(), local.size(), localPositions.data(),
                                         vertices.size(), 3 * sizeof(float), 0,
                                         scale > 0.0f ? static_cast<float>(target / scale) : 0.0f,
                                         meshopt_SimplifyLockBorder, nullptr));
      std::vector<Triangle>& twin = twins[c];
      twin.resize(simplified.size() / 3);
      for (std::size_t t = 0; t < twin.size(); ++t)
        for (int k = 0; k < 3; ++k) twin[t][k] = vertices[simplified[3 * t + k]];
    });
    Mesh twinMesh;
    twinMesh.positions = occluder.positions;
    for (const std::vector<Triangle>& twin : twins)
      for (const Triangle& t : twin) twinMesh.triangles.push_back({t[0], t[1], t[2]});
    const double deviation = surfaceDeviation(original, twinMesh);
    if (deviation <= occluder.twinDeviation || pass == 3) {
      if (deviation > occluder.twinDeviation) twins = clusterTriangles;  // not met: the clusters as they are
      for (std::size_t c = 0; c < twins.size(); ++c) {
        AofCluster twin = makeCluster(twins[c], positions, result.soup);
        const AofCluster& own = result.clusters[c];
        // the cluster's bounds, which contain the twin's: the partition of self-occlusion's
        // passes tests the same spheres in both
        twin.lowX = own.lowX, twin.lowY = own.lowY, twin.lowZ = own.lowZ;
        twin.highX = own.highX, twin.highY = own.highY, twin.highZ = own.highZ;
        twin.centreX = own.centreX, twin.centreY = own.centreY, twin.centreZ = own.centreZ, twin.radius = own.radius;
        result.twins.push_back(twin);
      }
      result.twinDeviation = deviation > occluder.twinDeviation ? 0.0 : deviation;
      return;
    }
    target *= 0.9 * occluder.twinDeviation / deviation;
  }
}

}  // namespace

OccluderClusters buildOccluderClusters(const OccluderGeometry& occluder) {
  OccluderClusters result;
  const std::size_t vertexCount = occluder.positions.size();
  std::vector<float> positions(3 * vertexCount);
  for (std::size_t v = 0; v < vertexCount; ++v)
    for (int k = 0; k < 3; ++k) positions[3 * v + k] = static_cast<float>(occluder.positions[v][k]);
  std::vector<unsigned> indices;
  indices.reserve(3 * occluder.triangles.size());
  for (const auto& tri : occluder.triangles) {
    for (const std::uint32_t v : tri) AOF_CHECK(v < vertexCount);
    indices.insert(indices.end(), tri.begin(), tri.end());
  }
  if (indices.empty()) return result;
  static_assert(AOF_CLUSTER_MAX_TRIANGLES <= AOF_LOCAL_SIZE, "the work-group layout gives each triangle of a cluster a lane");
  const std::size_t bound =
      meshopt_buildMeshletsBound(indices.size(), AOF_CLUSTER_MAX_VERTICES, AOF_CLUSTER_MAX_TRIANGLES);
  std::vector<meshopt_Meshlet> meshlets(bound);
  std::vector<unsigned> meshletVertices(bound * AOF_CLUSTER_MAX_VERTICES);
  std::vector<unsigned char> meshletTriangles(bound * AOF_CLUSTER_MAX_TRIANGLES * 3);
  meshlets.resize(meshopt_buildMeshlets(meshlets.data(), meshletVertices.data(), meshletTriangles.data(),
                                        indices.data(), indices.size(), positions.data(), vertexCount,
                                        3 * sizeof(float), AOF_CLUSTER_MAX_VERTICES, AOF_CLUSTER_MAX_TRIANGLES,
                                        kConeWeight));
  std::vector<std::vector<Triangle>> clusterTriangles;
  for (const meshopt_Meshlet& meshlet : meshlets) {
    std::vector<Triangle> triangles(meshlet.triangle_count);
    for (unsigned t = 0; t < meshlet.triangle_count; ++t)
      for (int k = 0; k < 3; ++k)
        triangles[t][k] = meshletVertices[meshlet.vertex_offset + meshletTriangles[meshlet.triangle_offset + 3 * t + k]];
    result.clusters.push_back(makeCluster(triangles, positions, result.soup));
    clusterTriangles.push_back(std::move(triangles));
  }
  if (occluder.twinDeviation > 0.0) buildTwins(occluder, clusterTriangles, positions, result);
  // Clusters along a Morton curve of their centres: AOF_CLUSTER_GROUP consecutive ones are
  // near each other, so that their group's bounds are tight (coverage does not depend on the
  // order: it is an OR).
  if (result.clusters.size() > 1) {
    glm::dvec3 low(INFINITY), high(-INFINITY);
    for (const AofCluster& c : result.clusters) {
      low = glm::min(low, glm::dvec3(c.centreX, c.centreY, c.centreZ));
      high = glm::max(high, glm::dvec3(c.centreX, c.centreY, c.centreZ));
    }
    const glm::dvec3 extent = glm::max(high - low, glm::dvec3(1e-30));
    auto morton = [&](const AofCluster& c) {
      const glm::dvec3 unit = (glm::dvec3(c.centreX, c.centreY, c.centreZ) - low) / extent;
      std::uint64_t code = 0;
      const auto quantise = [](double x) { return static_cast<std::uint64_t>(std::clamp(x, 0.0, 1.0) * 1023.0); };
      const std::uint64_t q[3] = {quantise(unit.x), quantise(unit.y), quantise(unit.z)};
      for (int bit = 9; bit >= 0; --bit)
        for (int axis = 0; axis < 3; ++axis) code = code << 1 | ((q[axis] >> bit) & 1u);
      return code;
    };
    std::vector<std::pair<std::uint64_t, std::size_t>> keys;
    for (std::size_t i = 0; i < result.clusters.size(); ++i) keys.emplace_back(morton(result.clusters[i]), i);
    std::sort(keys.begin(), keys.end());
    std::vector<AofCluster> ordered, orderedTwins;
    for (const auto& key : keys) {
      ordered.push_back(result.clusters[key.second]);
      if (!result.twins.empty()) orderedTwins.push_back(result.twins[key.second]);
    }
    result.clusters = std::move(ordered);
    result.twins = std::move(orderedTwins);
  }
  return result;
}

std::vector<AofCluster> clusterGroups(const std::vector<AofCluster>& clusters) {
  std::vector<AofCluster> groups;
  for (std::size_t first = 0; first < clusters.size(); first += AOF_CLUSTER_GROUP) {
    const std::size_t end = std::min(clusters.size(), first + AOF_CLUSTER_GROUP);
    glm::dvec3 low(INFINITY), high(-INFINITY);
    for (std::size_t i = first; i < end; ++i) {
      low = glm::min(low, glm::dvec3(clusters[i].lowX, clusters[i].lowY, clusters[i].lowZ));
      high = glm::max(high, glm::dvec3(clusters[i].highX, clusters[i].highY, clusters[i].highZ));
    }
    AofCluster group{};
    setBox(low, high, group);
    const glm::dvec3 centreF = asFloats(0.5 * (low + high));
    double radius = 0.0;  // around its clusters' spheres
    for (std::size_t i = first; i < end; ++i)
      radius = std::max(radius, glm::length(glm::dvec3(clusters[i].centreX, clusters[i].centreY, clusters[i].centreZ) -
                                            centreF) + clusters[i].radius);
    setSphere(centreF, radius, group);
    group.sinSpread = 2.0f;  // no cone: the saturation and plane tests only
    group.triangleCount = 0;
    groups.push_back(group);
  }
  return groups;
}

}  // namespace aof
