#include <aof/field_evaluator.h>
#include "util/kernel_math.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace aof {

FieldEvaluator::FieldEvaluator(Field field) : field_(std::move(field)) {
  const glm::vec3& N = field_.sheetNormal;
  if (N == glm::vec3(0.0f)) return;
  // In-plane axes: any pair will do, one fixed rule so that the GL runtime gets these points.
  const glm::vec3 T = glm::normalize(glm::cross(N, std::fabs(N.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
  const glm::vec3 B = glm::cross(N, T);
  sheetOutline_.reserve(AOF_SHEET_OUTLINE_VERTICES);
  for (int k = 0; k < AOF_SHEET_OUTLINE_VERTICES; ++k) {
    const float azimuth = 6.28318530717958647692f * static_cast<float>(k) / AOF_SHEET_OUTLINE_VERTICES;
    const glm::vec3 u = std::cos(azimuth) * T + std::sin(azimuth) * B;
    sheetOutline_.push_back(sample(u)[3] * u);  // in-plane: the remapped look-up is u itself
  }
}

float polygonOcclusion(const std::vector<glm::vec3>& polygon, const glm::vec3& x, const glm::vec3& n) {
  // Sutherland-Hodgman against the tangent plane, streamed into the sum: each exit from n's
  // side is joined to the next entry along the plane (for a polygon that is not convex the
  // extra edges along the plane cancel in the sum).
  auto edge = [&](const glm::vec3& a, const glm::vec3& b) {
    return mathf::aofLambertEdge(a.x, a.y, a.z, b.x, b.y, b.z, n.x, n.y, n.z);
  };
  if (polygon.size() < 3) return 0.0f;
  float sum = 0.0f;
  glm::vec3 previous = polygon.back() - x, exitPoint(0.0f), firstEntry(0.0f);
  float previousSide = glm::dot(n, previous);
  bool exited = false, entryPending = false;
  for (const glm::vec3& point : polygon) {
    const glm::vec3 current = point - x;
    const float side = glm::dot(n, current);
    if (previousSide >= 0.0f && side >= 0.0f) {
      sum += edge(previous, current);
    } else if (previousSide >= 0.0f || side >= 0.0f) {
      const glm::vec3 crossing = previous + (current - previous) * (previousSide / (previousSide - side));
      if (previousSide >= 0.0f) {  // leaves n's side
        sum += edge(previous, crossing);
        exitPoint = crossing;
        exited = true;
      } else {  // comes back
        if (exited) {
          sum += edge(exitPoint, crossing);
          exited = false;
        } else {
          firstEntry = crossing;
          entryPending = true;
        }
        sum += edge(crossing, current);
      }
    }
    previous = current;
    previousSide = side;
  }
  if (exited && entryPending) sum += edge(exitPoint, firstEntry);
  return std::min(std::fabs(sum) / 6.28318530717958647692f, 1.0f);
}

void FieldEvaluator::texel(std::uint32_t face, int column, int row, float values[kTexelValues]) const {
  const int size = static_cast<int>(field_.faceSize);
  const bool columnInside = column >= 0 && column < size, rowInside = row >= 0 && row < size;
  std::uint32_t index;
  if (columnInside && rowInside) {
    index = face * field_.faceSize * field_.faceSize + static_cast<std::uint32_t>(row * size + column);
  } else if (columnInside || rowInside) {
    // Past one edge: the texel centre extended over the face's plane lands in the adjacent
    // face's edge texel at the same position along the edge.
    const float u = (2.0f * column + 1.0f) / size - 1.0f, v = (2.0f * row + 1.0f) / size - 1.0f;
    float x, y, z;
    mathf::aofFaceDirection(face, u, v, &x, &y, &z);
    index = mathf::aofDirectionToTexel(x, y, z, field_.faceSize);
  } else {
    float a[kTexelValues], b[kTexelValues], c[kTexelValues];
    const int clampedColumn = std::clamp(column, 0, size - 1), clampedRow = std::clamp(row, 0, size - 1);
    texel(face, clampedColumn, clampedRow, a);
    texel(face, column, clampedRow, b);
    texel(face, clampedColumn, row, c);
    for (int k = 0; k < kTexelValues; ++k) values[k] = (a[k] + b[k] + c[k]) / 3.0f;
    return;
  }
  std::copy(&field_.abcr0[4 * index], &field_.abcr0[4 * index] + 4, values);
  std::copy(&field_.C0[3 * index], &field_.C0[3 * index] + 3, values + 4);
  std::copy(&field_.C1[3 * index], &field_.C1[3 * index] + 3, values + 7);
  values[10] = field_.d[index];
}

std::array<float, kTexelValues> FieldEvaluator::sample(const glm::vec3& direction) const {
  std::array<float, kTexelValues> values;
  std::uint32_t face;
  float u, v;
  mathf::aofFaceCoords(direction.x, direction.y, direction.z, &face, &u, &v);
  const float size = static_cast<float>(field_.faceSize);
  const float x = (u + 1.0f) * 0.5f * size - 0.5f, y = (v + 1.0f) * 0.5f * size - 0.5f;
  const float column = std::floor(x), row = std::floor(y);
  const float fx = x - column, fy = y - row;
  float corner[4][kTexelValues];
  texel(face, static_cast<int>(column), static_cast<int>(row), corner[0]);
  texel(face, static_cast<int>(column) + 1, static_cast<int>(row), corner[1]);
  texel(face, static_cast<int>(column), static_cast<int>(row) + 1, corner[2]);
  texel(face, static_cast<int>(column) + 1, static_cast<int>(row) + 1, corner[3]);
  for (int k = 0; k < kTexelValues; ++k) {
    values[k] = (1.0f - fy) * ((1.0f - fx) * corner[0][k] + fx * corner[1][k]) +
                fy * ((1.0f - fx) * corner[2][k] + fx * corner[3][k]);
  }
  return values;
}

float FieldEvaluator::occlusion(const glm::dvec3& pointMesh, const glm::dvec3& normal) const {
  const glm::dvec3 local = (pointMesh - field_.centre) / field_.boundingRadius;
  const glm::vec3 x(local);
  const float r = std::sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
  if (!(r < field_.rFar)) return 0.0f;
  const glm::vec3 w = r > 0.0f ? x / r : glm::vec3(0.0f, 0.0f, 1.0f);
  const glm::vec3& N = field_.sheetNormal;
  std::array<float, kTexelValues> values;
  if (N == glm::vec3(0.0f)) {
    values = sample(w);
  } else {  // a sheet's look-up is remapped
    const float s = glm::dot(w, N), lookup = mathf::aofSheetLookupSine(s);
    values = sample(mathf::aofSheetLookupScale(s, lookup) * (w - s * N) + lookup * N);
  }
  const glm::vec3 n(normal);
  const float lensA = !sheetOutline_.empty() && r < values[3] ? polygonOcclusion(sheetOutline_, x, n) : 0.0f;
  return mathf::aofFieldOcclusion(values[0], values[1], values[2], values[3], values[4], values[5], values[6],
                                  values[7], values[8], values[9], values[10], field_.A0, field_.p, field_.rNear, field_.rFar, x.x, x.y, x.z, n.x, n.y, n.z, N.x,
                                  N.y, N.z, lensA);
}

}  // namespace aof
