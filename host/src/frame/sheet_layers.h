// Layered sheets (docs/BAKE.md, "Layers"): an occluder made of two to four thin, filled, convex
// flat parts in parallel planes (shelves, stacked plates, a table top over a lower board), none
// of whose triangles joins two of them. Its A is the union of the parts' regions seen from the
// receiver (aofClippedEdgeOcclusion over each region's edges outside the others').
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <aof/field_frame.h>

namespace aof {

// At most this many layers, each at most this many edges (AOF_LAYER_MAX_EDGES in total).
constexpr std::size_t kMaxSheetLayers = 4;
constexpr std::size_t kMaxLayerEdges = 32;

// points: vertices in field units (relative to o); normal: the least-spread axis; u, v: its
// plane basis (sheetPlaneBasis). Empty unless the occluder is layered as above.
std::vector<SheetLayerGeometry> sheetLayers(const std::vector<glm::dvec3>& points,
                                            const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                            const glm::dvec3& normal, const glm::dvec3& u, const glm::dvec3& v);

}  // namespace aof
