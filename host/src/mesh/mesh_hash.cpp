#include <aof/mesh.h>

#include <xxhash.h>

namespace aof {

std::uint64_t meshHash(const Mesh& mesh) {
  XXH3_state_t* state = XXH3_createState();
  XXH3_64bits_reset(state);
  XXH3_64bits_update(state, mesh.positions.data(), mesh.positions.size() * sizeof(glm::dvec3));
  XXH3_64bits_update(state, mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  const std::uint64_t hash = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  return hash;
}

}  // namespace aof
