#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include "util/kernel_math.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace aof {

FieldEvaluator::FieldEvaluator(Field field) : field_(std::move(field)) {
  const glm::vec3& N = field_.sheetNormal;
  if (N == glm::vec3(0.0f)) return;
  glm::dvec3 u, v;
  sheetPlaneBasis(glm::dvec3(N), &u, &v);
  sheetU_ = glm::vec3(u);
  sheetV_ = glm::vec3(v);
  if (!field_.sheetEdges.empty()) {
    sheetEdges_ = field_.sheetEdges;
    sheetHalfThickness_ = field_.sheetHalfThickness;
    return;
  }
  // A file without the region: the convex outline, from the r0 of the in-plane directions.
  std::vector<glm::vec2> outline;
  for (int k = 0; k < AOF_SHEET_OUTLINE_VERTICES; ++k) {
    const float azimuth = 6.28318530717958647692f * static_cast<float>(k) / AOF_SHEET_OUTLINE_VERTICES;
    const glm::vec3 direction = std::cos(azimuth) * sheetU_ + std::sin(azimuth) * sheetV_;
    outline.push_back(sample(direction)[3] * glm::vec2(std::cos(azimuth), std::sin(azimuth)));  // in-plane: looked up as is
  }
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const glm::vec2 a = outline[k], b = outline[(k + 1) % outline.size()];
    sheetEdges_.emplace_back(a.x, a.y, b.x, b.y);
  }
}

float regionOcclusion(const std::vector<glm::vec4>& edges, const glm::vec3& u, const glm::vec3& v, const glm::vec3& x,
                      const glm::vec3& n) {
  // In the region's plane it is seen edge-on (and the horizon line would pass through x).
  const glm::vec3 N = glm::cross(u, v);
  if (std::fabs(glm::dot(N, x)) < AOF_SHEET_PLANE_TOLERANCE) return 0.0f;
  // The horizon line, where the region's plane meets x's tangent plane: along N x n.
  const glm::vec3 along = glm::cross(N, n);
  const float alongLength = glm::length(along);
  const glm::vec3 e = alongLength > 0.0f ? along / alongLength : glm::vec3(0.0f);
  float sum = 0.0f;
  for (const glm::vec4& edge : edges) {
    const glm::vec3 a = edge.x * u + edge.y * v - x, b = edge.z * u + edge.w * v - x;
    sum += mathf::aofClippedEdgeOcclusion(a.x, a.y, a.z, b.x, b.y, b.z, n.x, n.y, n.z, e.x, e.y, e.z);
  }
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
  float regionA = 0.0f, regionWeight = 0.0f;
  if (!sheetEdges_.empty()) {
    const float height = glm::dot(x, N), halfThickness = sheetHalfThickness_;
    regionWeight = mathf::aofSheetRegionWeight(r, values[3], height, halfThickness);
    // In the plane itself (height 0 within the tolerance) the region is edge-on: no face to see.
    if (regionWeight > 0.0f && std::fabs(height) >= AOF_SHEET_PLANE_TOLERANCE)
      regionA = regionOcclusion(sheetEdges_, sheetU_, sheetV_,
                                x + (mathf::aofSheetFaceHeight(height, halfThickness) - height) * N, n);
  }
  return mathf::aofFieldOcclusion(values[0], values[1], values[2], values[3], values[4], values[5], values[6],
                                  values[7], values[8], values[9], values[10], field_.A0, field_.p, field_.rNear, field_.rFar, x.x, x.y, x.z, n.x, n.y, n.z, N.x,
                                  N.y, N.z, regionA, regionWeight);
}

}  // namespace aof
