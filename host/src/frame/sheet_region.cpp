#include "frame/sheet_region.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

namespace aof {
namespace {

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Which cells of a grid over the outline's box have their centre in some triangle. A grid,
// not a polygon union: overlapping and doubled (two-sided) triangles count once, edge-on
// ones (a rim face) not at all.
struct CoverageGrid {
  glm::dvec2 low{0.0}, cell{0.0};
  int columns = 0, rows = 0;
  std::vector<char> covered;
  bool at(int i, int j) const { return i >= 0 && j >= 0 && i < columns && j < rows && covered[j * columns + i]; }
  glm::dvec2 centre(int i, int j) const { return low + (glm::dvec2(i, j) + 0.5) * cell; }
  glm::dvec2 corner(int i, int j) const { return low + glm::dvec2(i, j) * cell; }
};

CoverageGrid rasterise(const std::vector<glm::dvec2>& outline, const std::vector<glm::dvec2>& corners,
                       const std::vector<std::array<std::uint32_t, 3>>& triangles, int gridCells) {
  CoverageGrid grid;
  glm::dvec2 high(-std::numeric_limits<double>::max());
  grid.low = glm::dvec2(std::numeric_limits<double>::max());
  for (const auto& p : outline) {
    grid.low = glm::min(grid.low, p);
    high = glm::max(high, p);
  }
  const double side = std::max(high.x - grid.low.x, high.y - grid.low.y) / gridCells;  // square cells
  if (!(side > 0.0)) return grid;
  grid.cell = glm::dvec2(side);
  grid.columns = std::max(1, static_cast<int>(std::ceil((high.x - grid.low.x) / side)));
  grid.rows = std::max(1, static_cast<int>(std::ceil((high.y - grid.low.y) / side)));
  grid.covered.assign(static_cast<std::size_t>(grid.columns) * grid.rows, 0);
  for (const auto& t : triangles) {
    const glm::dvec2 a = corners[t[0]], b = corners[t[1]], c = corners[t[2]];
    const double area = cross(a, b, c);
    if (!(std::fabs(area) > 0.0)) continue;
    const glm::dvec2 tLow = glm::min(a, glm::min(b, c)), tHigh = glm::max(a, glm::max(b, c));
    const int i0 = std::max(0, static_cast<int>(std::floor((tLow.x - grid.low.x) / side - 0.5)));
    const int i1 = std::min(grid.columns - 1, static_cast<int>(std::ceil((tHigh.x - grid.low.x) / side - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((tLow.y - grid.low.y) / side - 0.5)));
    const int j1 = std::min(grid.rows - 1, static_cast<int>(std::ceil((tHigh.y - grid.low.y) / side - 0.5)));
    const double sign = area > 0.0 ? 1.0 : -1.0, slack = -1e-9 * std::fabs(area);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const glm::dvec2 q = grid.centre(i, j);
        if (sign * cross(a, b, q) >= slack && sign * cross(b, c, q) >= slack && sign * cross(c, a, q) >= slack)
          grid.covered[static_cast<std::size_t>(j) * grid.columns + i] = 1;
      }
  }
  return grid;
}

// The covered cells' boundary as closed loops of grid corners, covered cells on the left,
// straight runs merged. Where two loops touch at a corner (cells meeting diagonally) each
// loop turns left there, so loops never cross.
std::vector<std::vector<glm::ivec2>> boundaryLoops(const CoverageGrid& grid) {
  // Unit boundary steps, keyed by start corner; at most two leave one corner.
  std::multimap<std::pair<int, int>, glm::ivec2> steps;
  for (int j = 0; j < grid.rows; ++j)
    for (int i = 0; i < grid.columns; ++i) {
      if (!grid.at(i, j)) continue;
      if (!grid.at(i, j - 1)) steps.emplace(std::make_pair(i, j), glm::ivec2(1, 0));
      if (!grid.at(i + 1, j)) steps.emplace(std::make_pair(i + 1, j), glm::ivec2(0, 1));
      if (!grid.at(i, j + 1)) steps.emplace(std::make_pair(i + 1, j + 1), glm::ivec2(-1, 0));
      if (!grid.at(i - 1, j)) steps.emplace(std::make_pair(i, j + 1), glm::ivec2(0, -1));
    }
  std::vector<std::vector<glm::ivec2>> loops;
  while (!steps.empty()) {
    auto first = steps.begin();
    const glm::ivec2 start(first->first.first, first->first.second);
    glm::ivec2 at = start, direction = first->second;
    steps.erase(first);
    std::vector<glm::ivec2> loop{start};
    for (;;) {
      const glm::ivec2 next = at + direction;
      if (next == start) break;
      auto [begin, end] = steps.equal_range({next.x, next.y});
      if (begin == end) break;  // cannot happen on a closed boundary; stop rather than loop
      auto chosen = begin;
      if (std::next(begin) != end) {  // two ways on: take the left turn
        const glm::ivec2 left(-direction.y, direction.x);
        for (auto it = begin; it != end; ++it)
          if (it->second == left) chosen = it;
      }
      if (chosen->second != direction) loop.push_back(next);  // a corner of the loop
      at = next;
      direction = chosen->second;
      steps.erase(chosen);
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

double distanceToSegment(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b) {
  const glm::dvec2 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// Douglas-Peucker on points[first..last] (indices modulo the loop), keeping the ends.
void simplifyChain(const std::vector<glm::dvec2>& points, std::size_t first, std::size_t last, double tolerance,
                   std::vector<char>& keep) {
  const std::size_t n = points.size();
  if ((last + n - first) % n < 2) return;
  double farthest = -1.0;
  std::size_t split = first;
  for (std::size_t k = (first + 1) % n; k != last; k = (k + 1) % n) {
    const double d = distanceToSegment(points[k], points[first], points[last]);
    if (d > farthest) {
      farthest = d;
      split = k;
    }
  }
  if (farthest <= tolerance) return;
  keep[split] = 1;
  simplifyChain(points, first, split, tolerance, keep);
  simplifyChain(points, split, last, tolerance, keep);
}

// A closed loop simplified within tolerance: anchored at its first point and the point
// farthest from it, both kept.
std::vector<glm::dvec2> simplifyLoop(const std::vector<glm::dvec2>& loop, double tolerance) {
  const std::size_t n = loop.size();
  std::size_t opposite = 0;
  double farthest = -1.0;
  for (std::size_t k = 1; k < n; ++k) {
    const double d = glm::length(loop[k] - loop[0]);
    if (d > farthest) {
      farthest = d;
      opposite = k;
    }
  }
  std::vector<char> keep(n, 0);
  keep[0] = keep[opposite] = 1;
  simplifyChain(loop, 0, opposite, tolerance, keep);
  simplifyChain(loop, opposite, 0, tolerance, keep);
  std::vector<glm::dvec2> kept;
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) kept.push_back(loop[k]);
  return kept;
}

double loopArea(const std::vector<glm::dvec2>& loop) {
  double twice = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const glm::dvec2 a = loop[k], b = loop[(k + 1) % loop.size()];
    twice += a.x * b.y - a.y * b.x;
  }
  return 0.5 * twice;
}

void appendLoop(const std::vector<glm::dvec2>& loop, std::vector<glm::dvec4>& edges) {
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const glm::dvec2 a = loop[k], b = loop[(k + 1) % loop.size()];
    edges.emplace_back(a.x, a.y, b.x, b.y);
  }
}

}  // namespace

// The convex hull of 2-D points, counter-clockwise, collinear points dropped (Andrew's
// monotone chain: O(n log n), where qhull took minutes on a 30000-gon made a little thick).
std::vector<glm::dvec2> convexHull2d(std::vector<glm::dvec2> points) {
  std::sort(points.begin(), points.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  auto turn = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<glm::dvec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // lower chain
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && turn(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

SheetRegion sheetRegion(const std::vector<glm::dvec2>& outline, const std::vector<glm::dvec2>& corners,
                        const std::vector<std::array<std::uint32_t, 3>>& triangles, double filledShare,
                        std::size_t maxEdges, int gridCells) {
  SheetRegion region;
  if (outline.size() < 3 || maxEdges < 3) return region;
  const CoverageGrid grid = rasterise(outline, corners, triangles, gridCells);
  std::size_t inside = 0, filled = 0;
  for (int j = 0; j < grid.rows; ++j)
    for (int i = 0; i < grid.columns; ++i) {
      const glm::dvec2 q = grid.centre(i, j);
      bool in = true;
      for (std::size_t k = 0; k < outline.size() && in; ++k) in = cross(outline[k], outline[(k + 1) % outline.size()], q) >= 0.0;
      if (!in) continue;
      ++inside;
      filled += grid.covered[static_cast<std::size_t>(j) * grid.columns + i];
    }
  region.fill = inside > 0 ? static_cast<double>(filled) / static_cast<double>(inside) : 0.0;

  std::vector<std::vector<glm::dvec2>> loops;
  if (region.fill >= filledShare) {
    loops.push_back(outline);  // exact corners, not the grid's
  } else {
    for (const auto& cornerLoop : boundaryLoops(grid)) {
      std::vector<glm::dvec2> loop;
      for (const glm::ivec2& c : cornerLoop) loop.push_back(grid.corner(c.x, c.y));
      loops.push_back(std::move(loop));
    }
  }
  // The smallest tolerance (from a tenth of a cell, doubling) that fits the budget; loops
  // smaller than a few cells go first when even coarse tolerances do not.
  const double cell = grid.cell.x > 0.0 ? grid.cell.x : 1e-3;
  for (double tolerance = 0.1 * cell;; tolerance *= 2.0) {
    std::vector<glm::dvec4> edges;
    for (const auto& loop : loops) {
      if (tolerance > 4.0 * cell && std::fabs(loopArea(loop)) < tolerance * tolerance) continue;
      const std::vector<glm::dvec2> kept = loop.size() > 3 ? simplifyLoop(loop, tolerance) : loop;
      if (kept.size() >= 3) appendLoop(kept, edges);
    }
    if (edges.size() <= maxEdges || tolerance > 1e3 * cell) {
      if (edges.size() <= maxEdges) region.edges = std::move(edges);
      return region;
    }
  }
}

}  // namespace aof
