// A sheet's region in its plane (docs/BAKE.md, "Sheets"): what its triangles cover, as the
// share of its convex outline they fill and as the oriented boundary edges that the runtime's
// Lambert sum runs over (aofClippedEdgeOcclusion, kernels/aof_runtime.h).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace aof {

struct SheetRegion {
  double fill = 0.0;  // share of the outline's area covered (cells of the grid)
  // Boundary edges (ax, ay, bx, by) in the plane basis, the region on their left: closed
  // loops, outer ones counter-clockwise, holes clockwise. At most the maxEdges asked for.
  std::vector<glm::dvec4> edges;
};

// The convex hull of 2-D points, counter-clockwise, collinear points dropped (fewer than 3
// points back when they are all on a line).
std::vector<glm::dvec2> convexHull2d(std::vector<glm::dvec2> points);

// outline: the convex outline, counter-clockwise; corners: every vertex projected on the plane
// (same units); triangles: indices into corners. A sheet that fills its outline (fill at least
// filledShare) is its outline (simplified to maxEdges if it has more corners); any other is the
// boundary of its triangles' union on a grid of gridCells across, its staircase simplified
// (Douglas-Peucker) within the smallest tolerance that leaves at most maxEdges edges.
SheetRegion sheetRegion(const std::vector<glm::dvec2>& outline, const std::vector<glm::dvec2>& corners,
                        const std::vector<std::array<std::uint32_t, 3>>& triangles, double filledShare,
                        std::size_t maxEdges, int gridCells = 256);

}  // namespace aof
