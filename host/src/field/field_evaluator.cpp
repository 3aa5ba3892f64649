#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include <aof/field_io.h>
#include "util/kernel_math.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace aof {

namespace {
constexpr float kTwoPi = 6.28318530717958647692f;
}  // namespace

FieldEvaluator::FieldEvaluator(Field field) : field_(std::move(field)) {
  // A sheet's or a layered sheet's plane basis; nothing more for any other field.
  const glm::vec3 N = field_.layers.empty() ? field_.sheetNormal : field_.layerNormal;
  if (N == glm::vec3(0.0f)) return;
  glm::dvec3 u, v;
  sheetPlaneBasis(glm::dvec3(N), &u, &v);
  sheetU_ = glm::vec3(u);
  sheetV_ = glm::vec3(v);
  if (!field_.layers.empty()) return;
  if (!field_.sheetEdges.empty()) {
    sheetEdges_ = field_.sheetEdges;
    sheetHalfThickness_ = field_.sheetHalfThickness;
    return;
  }
  // A file without the region: the convex outline, from the r0 of the in-plane directions.
  std::vector<glm::vec2> outline;
  for (int k = 0; k < AOF_SHEET_OUTLINE_VERTICES; ++k) {
    const float azimuth = kTwoPi * static_cast<float>(k) / AOF_SHEET_OUTLINE_VERTICES;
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
  return std::min(std::fabs(sum) / kTwoPi, 1.0f);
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
  values[11] = field_.e[index];
  std::copy(&field_.C2[3 * index], &field_.C2[3 * index] + 3, values + 12);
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

float layeredOcclusion(const std::vector<FieldLayer>& layers, const glm::vec3& N, const glm::vec3& u, const glm::vec3& v,
                       const glm::vec3& x, const glm::vec3& n) {
  const glm::vec3 along = glm::cross(N, n);
  const float alongLength = glm::length(along);
  const glm::vec3 e = alongLength > 0.0f ? along / alongLength : glm::vec3(0.0f);
  const float height = glm::dot(x, N);
  const glm::vec2 foot(glm::dot(x, u), glm::dot(x, v));
  // Each layer's signed distance from x to its face on x's side (0: x in its plane, edge-on).
  float distance[kMaxFieldLayers];
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const float above = height - layers[l].offset;
    distance[l] = std::fabs(above) < AOF_SHEET_PLANE_TOLERANCE ? 0.0f : mathf::aofSheetFaceHeight(above, layers[l].halfThickness);
  }
  float sums[2] = {0.0f, 0.0f};  // layers below x, above x
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (distance[i] == 0.0f) continue;
    for (const glm::vec4& edge : layers[i].edges) {
      const glm::vec2 a(edge.x, edge.y), b(edge.z, edge.w);
      // The parts of this edge inside another same-side region, as parameter intervals.
      float insideFrom[kMaxFieldLayers], insideTo[kMaxFieldLayers];
      std::size_t intervals = 0;
      for (std::size_t j = 0; j < layers.size(); ++j) {
        if (j == i || distance[j] == 0.0f || (distance[j] > 0.0f) != (distance[i] > 0.0f)) continue;
        const float scale = distance[j] / distance[i];  // onto layer j's face, seen from x
        const glm::vec2 pa = foot + (a - foot) * scale, pb = foot + (b - foot) * scale;
        float from = 0.0f, to = 1.0f;
        for (const glm::vec4& clip : layers[j].edges) {
          const glm::vec2 c(clip.x, clip.y), d = glm::vec2(clip.z, clip.w) - c;
          const float start = d.x * (pa.y - c.y) - d.y * (pa.x - c.x);  // >= 0: on the inner side
          const float slope = d.x * (pb.y - pa.y) - d.y * (pb.x - pa.x);
          if (slope == 0.0f) {
            if (start < 0.0f) from = 1.0f, to = 0.0f;
          } else if (slope > 0.0f) {
            from = std::max(from, -start / slope);
          } else {
            to = std::min(to, -start / slope);
          }
        }
        if (from < to) {
          insideFrom[intervals] = from;
          insideTo[intervals] = to;
          ++intervals;
        }
      }
      // Lambert over the pieces outside them all (intervals sorted by their start).
      for (std::size_t p = 1; p < intervals; ++p)
        for (std::size_t q = p; q > 0 && insideFrom[q] < insideFrom[q - 1]; --q) {
          std::swap(insideFrom[q], insideFrom[q - 1]);
          std::swap(insideTo[q], insideTo[q - 1]);
        }
      const glm::vec3 planeShift = (height - distance[i]) * N - x;
      const glm::vec3 pa = a.x * u + a.y * v + planeShift, pb = b.x * u + b.y * v + planeShift;
      float cursor = 0.0f;
      auto piece = [&](float from, float to) {
        if (!(to > from)) return;
        const glm::vec3 p0 = pa + from * (pb - pa), p1 = pa + to * (pb - pa);
        sums[distance[i] > 0.0f] += mathf::aofClippedEdgeOcclusion(p0.x, p0.y, p0.z, p1.x, p1.y, p1.z, n.x, n.y, n.z,
                                                                   e.x, e.y, e.z);
      };
      for (std::size_t p = 0; p < intervals; ++p) {
        piece(cursor, insideFrom[p]);
        cursor = std::max(cursor, insideTo[p]);
      }
      piece(cursor, 1.0f);
    }
  }
  return std::min((std::fabs(sums[0]) + std::fabs(sums[1])) / kTwoPi, 1.0f);
}

float FieldEvaluator::occlusion(const glm::dvec3& pointMesh, const glm::dvec3& normal) const {
  const glm::dvec3 local = (pointMesh - field_.centre) / field_.boundingRadius;
  const glm::vec3 x(local);
  const float r = std::sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
  if (!(r < field_.rFar)) return 0.0f;
  if (!field_.layers.empty())  // a layered sheet: its regions' union, not the cube map
    return layeredOcclusion(field_.layers, field_.layerNormal, sheetU_, sheetV_, x, glm::vec3(normal)) *
           mathf::aofFade(r, field_.rNear, field_.rFar);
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
                                  values[7], values[8], values[9], values[12], values[13], values[14], values[10], values[11], field_.centreDriftScale, field_.omegaNearScale, field_.A0, field_.p, field_.rNear, field_.rFar, x.x, x.y, x.z, n.x, n.y, n.z, N.x,
                                  N.y, N.z, regionA, regionWeight);
}

}  // namespace aof
