// Cube-map geometry on the host in double precision, following OpenGL's convention exactly
// (the same functions the kernels use, from kernels/aof_math.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace aof {

inline std::uint32_t cubeTexelCount(std::uint32_t faceSize) { return 6u * faceSize * faceSize; }

glm::dvec3 texelDirection(std::uint32_t texel, std::uint32_t faceSize);
std::uint32_t directionToTexel(const glm::dvec3& direction, std::uint32_t faceSize);
double texelSolidAngle(std::uint32_t texel, std::uint32_t faceSize);

// Per texel: exact solid angle and solid-angle-weighted mean direction (unit), the table the
// coverage reduction sums over.
struct CubeTexelTable {
  std::uint32_t faceSize = 0;
  std::vector<double> solidAngle;
  std::vector<glm::dvec3> meanDirection;
  std::vector<glm::dvec3> centreDirection;
};
CubeTexelTable makeCubeTexelTable(std::uint32_t faceSize);

}  // namespace aof
