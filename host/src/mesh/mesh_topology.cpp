#include <aof/mesh.h>

#include <algorithm>
#include <vector>

namespace aof {

bool isClosedOrientedSurface(const Mesh& mesh) {
  if (mesh.triangles.empty()) return false;
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t from = tri[k], to = tri[(k + 1) % 3];
      if (from == to) return false;  // degenerate triangle: do not reason about it
      edges.push_back(from << 32 | to);
    }
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;  // an edge used twice one way
  for (const std::uint64_t edge : edges) {
    const std::uint64_t reverse = (edge & 0xffffffffu) << 32 | edge >> 32;
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;  // a boundary edge
  }
  return true;
}

double boundaryEdgeFraction(const Mesh& mesh) {
  std::vector<std::uint64_t> edges;  // undirected
  edges.reserve(3 * mesh.triangles.size());
  for (const auto& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = tri[k], b = tri[(k + 1) % 3];
      if (a != b) edges.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::size_t distinct = 0, boundary = 0;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    ++distinct;
    boundary += j - i == 1;
    i = j;
  }
  return distinct == 0 ? 0.0 : static_cast<double>(boundary) / distinct;
}

}  // namespace aof
