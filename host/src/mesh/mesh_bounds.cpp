#include <aof/mesh.h>

#include <limits>

#include <glm/common.hpp>

namespace aof {

MeshBounds meshBounds(const Mesh& mesh) {
  const double inf = std::numeric_limits<double>::infinity();
  MeshBounds bounds{glm::dvec3(inf), glm::dvec3(-inf)};
  for (const auto& p : mesh.positions) {
    bounds.low = glm::min(bounds.low, p);
    bounds.high = glm::max(bounds.high, p);
  }
  return bounds;
}

}  // namespace aof
