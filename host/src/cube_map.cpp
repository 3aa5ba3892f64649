#include <aof/cube_map.h>

#include <aof/kernel_math.h>

#include <cmath>

#include <glm/geometric.hpp>

namespace aof {

glm::dvec3 texelDirection(std::uint32_t texel, std::uint32_t faceSize) {
  glm::dvec3 d;
  mathd::aofTexelDirection(texel, faceSize, &d.x, &d.y, &d.z);
  return d;
}

std::uint32_t directionToTexel(const glm::dvec3& direction, std::uint32_t faceSize) {
  return mathd::aofDirectionToTexel(direction.x, direction.y, direction.z, faceSize);
}

double texelSolidAngle(std::uint32_t texel, std::uint32_t faceSize) {
  std::uint32_t inFace = texel % (faceSize * faceSize);
  return mathd::aofTexelSolidAngle(inFace % faceSize, inFace / faceSize, faceSize);
}

CubeTexelTable makeCubeTexelTable(std::uint32_t faceSize) {
  // The mean direction integrates w over the texel on a kSub x kSub grid of sub-texels, each
  // weighted by its exact solid angle: error O((texel / kSub)^2), far below the fit's.
  constexpr std::uint32_t kSub = 8;
  CubeTexelTable table;
  table.faceSize = faceSize;
  const std::uint32_t count = cubeTexelCount(faceSize);
  table.solidAngle.resize(count);
  table.meanDirection.resize(count);
  table.centreDirection.resize(count);
  const std::uint32_t fineSize = faceSize * kSub;
  for (std::uint32_t texel = 0; texel < count; ++texel) {
    const std::uint32_t face = texel / (faceSize * faceSize);
    const std::uint32_t inFace = texel % (faceSize * faceSize);
    const std::uint32_t column = inFace % faceSize, row = inFace / faceSize;
    glm::dvec3 sum(0.0);
    for (std::uint32_t sj = 0; sj < kSub; ++sj) {
      for (std::uint32_t si = 0; si < kSub; ++si) {
        const std::uint32_t fc = column * kSub + si, fr = row * kSub + sj;
        const double weight = mathd::aofTexelSolidAngle(fc, fr, fineSize);
        sum += weight * texelDirection(face * fineSize * fineSize + fr * fineSize + fc, fineSize);
      }
    }
    table.solidAngle[texel] = texelSolidAngle(texel, faceSize);
    table.meanDirection[texel] = sum / std::sqrt(glm::dot(sum, sum));
    table.centreDirection[texel] = texelDirection(texel, faceSize);
  }
  return table;
}

}  // namespace aof
