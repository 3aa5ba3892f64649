// Internal: the occluder in clusters for the coverage kernel (kernels/coverage.cl):
// meshoptimizer meshlets, each with a bounding sphere that contains its vertices as the
// device rounds them and a cone around every triangle's normal.
#pragma once

#include <cstdint>
#include <vector>

#include <aof/bake.h>

#include "aof_types.h"

namespace aof {

struct OccluderClusters {
  std::vector<AofCluster> clusters;
  std::vector<AofClusterVertex> vertices;  // per cluster, AofCluster::vertexOffset on
  std::vector<std::uint32_t> triangles;    // local corners a | b << 8 | c << 16
};

OccluderClusters buildOccluderClusters(const OccluderGeometry& occluder);

}  // namespace aof
