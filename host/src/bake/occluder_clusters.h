// Internal: the occluder in clusters for the coverage kernel (kernels/coverage.cl):
// meshoptimizer meshlets, each with a bounding box and sphere that contain its vertices as
// the device rounds them, a cone around every triangle's normal, and its triangles as corner
// soups in blocks of AOF_SOUP_BLOCK.
#pragma once

#include <cstdint>
#include <vector>

#include <aof/bake.h>

#include "aof_types.h"

namespace aof {

struct OccluderClusters {
  std::vector<AofCluster> clusters;
  std::vector<float> soup;  // per cluster, AofCluster::soupOffset on
  // With OccluderGeometry::twinDeviation: cluster k's twin, its triangles simplified with
  // their border locked, with cluster k's box and sphere; its soup in `soup` too. Empty
  // otherwise. twinDeviation: the twins' measured deviation from the occluder (bounding
  // radii; 0 when the bound was not met and the twins are the clusters' own triangles).
  std::vector<AofCluster> twins;
  double twinDeviation = 0.0;
};

OccluderClusters buildOccluderClusters(const OccluderGeometry& occluder);

// Bounds of each AOF_CLUSTER_GROUP consecutive clusters (box and sphere; no cone): the kernel
// skips a group whole where it would skip each of them (kernels/coverage.cl).
std::vector<AofCluster> clusterGroups(const std::vector<AofCluster>& clusters);

}  // namespace aof
