// The cube-map convention must be exactly OpenGL's, so that a samplerCube lookup at w
// returns the texel the bake computed for w.
#include <aof/cube_map.h>
#include "util/kernel_math.h"

#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

namespace aof {
namespace {

constexpr double kFourPi = 12.566370614359172;

TEST(CubeMap, TexelDirectionTexelRoundTrip) {
  for (std::uint32_t size : {1u, 2u, 3u, 7u, 16u, 64u}) {
    for (std::uint32_t texel = 0; texel < cubeTexelCount(size); ++texel) {
      ASSERT_EQ(directionToTexel(texelDirection(texel, size), size), texel) << "size " << size;
      float x, y, z;
      mathf::aofTexelDirection(texel, size, &x, &y, &z);
      ASSERT_EQ(mathf::aofDirectionToTexel(x, y, z, size), texel) << "float path, size " << size;
    }
  }
}

TEST(CubeMap, ExactTexelSolidAnglesSumToFourPi) {
  for (std::uint32_t size : {1u, 2u, 5u, 16u, 64u, 257u}) {
    double sum = 0.0;
    for (std::uint32_t texel = 0; texel < cubeTexelCount(size); ++texel) sum += texelSolidAngle(texel, size);
    EXPECT_NEAR(sum, kFourPi, 1e-10) << "size " << size;
  }
  // One face of size 1 is a sixth of the sphere; the float version agrees.
  EXPECT_NEAR(mathd::aofTexelSolidAngle(0, 0, 1), kFourPi / 6.0, 1e-14);
  EXPECT_NEAR(mathf::aofTexelSolidAngle(3, 5, 16), mathd::aofTexelSolidAngle(3, 5, 16), 1e-6);
}

// Expected texels worked out by hand from the GL 4.6 spec's Table 8.19 (major axis, sc, tc)
// and s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2 on a 10 x 10 face.
TEST(CubeMap, MatchesOpenGlFaceOrderAndOrientation) {
  struct Case {
    glm::dvec3 direction;
    std::uint32_t texel;
  } cases[] = {
      {{1.0, 0.2, -0.5}, 0 * 100 + 4 * 10 + 7},   // +X: sc = -z = 0.5, tc = -y = -0.2
      {{-1.0, 0.3, 0.6}, 1 * 100 + 3 * 10 + 8},   // -X: sc = z = 0.6, tc = -y = -0.3
      {{0.1, 1.0, 0.7}, 2 * 100 + 8 * 10 + 5},    // +Y: sc = x = 0.1, tc = z = 0.7
      {{0.1, -1.0, 0.7}, 3 * 100 + 1 * 10 + 5},   // -Y: sc = x = 0.1, tc = -z = -0.7
      {{0.3, -0.2, 1.0}, 4 * 100 + 6 * 10 + 6},   // +Z: sc = x = 0.3, tc = -y = 0.2
      {{0.3, -0.2, -1.0}, 5 * 100 + 6 * 10 + 3},  // -Z: sc = -x = -0.3, tc = -y = 0.2
  };
  for (const auto& c : cases) {
    EXPECT_EQ(directionToTexel(c.direction, 10), c.texel);
    EXPECT_EQ(directionToTexel(3.7 * c.direction, 10), c.texel) << "length must not matter";
  }
}

TEST(CubeMap, TexelTableMeanDirectionsStayInTheirTexels) {
  const CubeTexelTable table = makeCubeTexelTable(8);
  double sum = 0.0;
  for (std::uint32_t texel = 0; texel < cubeTexelCount(8); ++texel) {
    sum += table.solidAngle[texel];
    EXPECT_EQ(directionToTexel(table.meanDirection[texel], 8), texel);
    EXPECT_NEAR(glm::length(table.meanDirection[texel]), 1.0, 1e-12);
    // The mean direction of a texel lies close to its centre direction.
    EXPECT_GT(glm::dot(table.meanDirection[texel], table.centreDirection[texel]), std::cos(0.5 * 3.14159 / 16));
  }
  EXPECT_NEAR(sum, kFourPi, 1e-10);
}

}  // namespace
}  // namespace aof
