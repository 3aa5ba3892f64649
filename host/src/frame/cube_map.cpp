#include <aof/cube_map.h>

#include "util/kernel_math.h"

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
  // The mean direction is the integral of w over the texel, in closed form: a texel is a
  // spherical quadrilateral (its edges, lines on the cube face, are great-circle arcs), and
  // the integral of w over a spherical polygon is half the sum over its edges of the edge's
  // angle times the unit normal of its great circle (Arvo, "Applications of irradiance
  // tensors", SIGGRAPH 1995), pointing into the polygon for the order used here.
  CubeTexelTable table;
  table.faceSize = faceSize;
  const std::uint32_t count = cubeTexelCount(faceSize);
  table.solidAngle.resize(count);
  table.meanDirection.resize(count);
  table.centreDirection.resize(count);
  for (std::uint32_t texel = 0; texel < count; ++texel) {
    const std::uint32_t face = texel / (faceSize * faceSize);
    const std::uint32_t inFace = texel % (faceSize * faceSize);
    const std::uint32_t column = inFace % faceSize, row = inFace / faceSize;
    const double u0 = 2.0 * column / faceSize - 1.0, u1 = 2.0 * (column + 1) / faceSize - 1.0;
    const double v0 = 2.0 * row / faceSize - 1.0, v1 = 2.0 * (row + 1) / faceSize - 1.0;
    glm::dvec3 corner[4];
    const double us[4] = {u0, u1, u1, u0}, vs[4] = {v0, v0, v1, v1};
    for (int k = 0; k < 4; ++k) {
      mathd::aofFaceDirection(face, us[k], vs[k], &corner[k].x, &corner[k].y, &corner[k].z);
      corner[k] = glm::normalize(corner[k]);
    }
    glm::dvec3 sum(0.0);
    for (int k = 0; k < 4; ++k) {
      const glm::dvec3 &a = corner[k], &b = corner[(k + 1) % 4];
      const glm::dvec3 normal = glm::cross(a, b);
      const double sine = glm::length(normal);
      sum += std::atan2(sine, glm::dot(a, b)) * (normal / sine);
    }
    // GL's faces are left-handed in (u, v, major): this corner order runs clockwise seen
    // from outside, so the edge normals point out of the texel.
    sum *= -0.5;
    table.solidAngle[texel] = texelSolidAngle(texel, faceSize);
    table.meanDirection[texel] = sum / std::sqrt(glm::dot(sum, sum));
    table.centreDirection[texel] = texelDirection(texel, faceSize);
  }
  return table;
}

}  // namespace aof
