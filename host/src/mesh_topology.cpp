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

}  // namespace aof
