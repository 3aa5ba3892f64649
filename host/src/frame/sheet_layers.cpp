#include "frame/sheet_layers.h"
#include "frame/sheet_region.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace aof {
namespace {

// Layers stand this far apart at least (field units); each is a thin sheet (kThinSheet).
constexpr double kLayerGap = 0.05;

}  // namespace

std::vector<SheetLayerGeometry> sheetLayers(const std::vector<glm::dvec3>& points,
                                            const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                            const glm::dvec3& normal, const glm::dvec3& u, const glm::dvec3& v) {
  if (points.empty() || triangles.empty()) return {};
  std::vector<double> heights(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) heights[i] = glm::dot(points[i], normal);
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return heights[a] < heights[b]; });
  // Clusters of heights split at gaps of kLayerGap.
  std::vector<int> layerOf(points.size(), 0);
  std::vector<double> low{heights[order[0]]}, high{heights[order[0]]};
  for (std::size_t k = 1; k < order.size(); ++k) {
    const double h = heights[order[k]];
    if (h - high.back() > kLayerGap) {
      low.push_back(h);
      high.push_back(h);
    }
    high.back() = h;
    layerOf[order[k]] = static_cast<int>(low.size()) - 1;
  }
  const std::size_t count = low.size();
  if (count < 2 || count > kMaxSheetLayers) return {};
  for (std::size_t k = 0; k < count; ++k)
    if (0.5 * (high[k] - low[k]) > kThinSheet) return {};
  std::vector<std::vector<std::array<std::uint32_t, 3>>> layerTriangles(count);
  for (const auto& t : triangles) {
    const int layer = layerOf[t[0]];
    if (layerOf[t[1]] != layer || layerOf[t[2]] != layer) return {};  // a wall between layers: a solid
    layerTriangles[layer].push_back(t);
  }
  std::vector<glm::dvec2> projected(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) projected[i] = {glm::dot(points[i], u), glm::dot(points[i], v)};
  std::vector<SheetLayerGeometry> layers(count);
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<glm::dvec2> corners;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (layerOf[i] == static_cast<int>(k)) corners.push_back(projected[i]);
    const std::vector<glm::dvec2> outline = convexHull2d(std::move(corners));
    if (outline.size() < 3) return {};
    SheetRegion region = sheetRegion(outline, projected, layerTriangles[k], kSheetFilled, kMaxLayerEdges);
    if (region.fill < kSheetFilled || region.edges.size() < 3) return {};  // not convex: not a layer
    layers[k].offset = 0.5 * (low[k] + high[k]);
    layers[k].halfThickness = 0.5 * (high[k] - low[k]);
    layers[k].edges = std::move(region.edges);
  }
  return layers;
}

}  // namespace aof
