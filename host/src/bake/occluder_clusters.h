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
};

OccluderClusters buildOccluderClusters(const OccluderGeometry& occluder);

// Bounds of each AOF_CLUSTER_GROUP consecutive clusters (box and sphere; no cone): the kernel
// skips a group whole where it would skip each of them (kernels/coverage.cl).
std::vector<AofCluster> clusterGroups(const std::vector<AofCluster>& clusters);

}  // namespace aof
