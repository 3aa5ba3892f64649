// The run-time formula on the CPU (METHOD.md, "Run time"): the evaluator `aof query`, the
// tests and the GL runtime are checked against. Float arithmetic, like the shader.
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/field.h>

namespace aof {

class FieldEvaluator {
 public:
  explicit FieldEvaluator(Field field);

  // A at a receiver point and unit normal, both in the mesh's own coordinates.
  float occlusion(const glm::dvec3& pointMesh, const glm::dvec3& normal) const;

  // The texel values (a, b, c, r0, C0, C1, d) at a direction, bilinearly filtered with
  // seamless cube-map filtering as OpenGL defines it (GL 4.6, section 8.13.1): texels past
  // a face edge come from the adjacent face, a corner takes the mean of its three texels.
  std::array<float, kTexelValues> sample(const glm::vec3& direction) const;

  const Field& field() const { return field_; }

  // A sheet's outline polygon (field frame, AOF_SHEET_OUTLINE_VERTICES points in its plane
  // at equal azimuths around N, each at the r0 of its in-plane direction); empty for a field
  // that is not a sheet's. The GL runtime takes the same points.
  const std::vector<glm::vec3>& sheetOutline() const { return sheetOutline_; }

 private:
  void texel(std::uint32_t face, int column, int row, float values[kTexelValues]) const;
  Field field_;
  std::vector<glm::vec3> sheetOutline_;
};

// A of a polygon (points relative to the field frame's o, any orientation) at x for the unit
// normal n: the polygon clipped to n's side of x's tangent plane, Lambert's formula over its
// edges (aofLambertEdge). Exact for a flat polygon; field.frag's sheetLensOcclusion is the
// same loop in GLSL.
float polygonOcclusion(const std::vector<glm::vec3>& polygon, const glm::vec3& x, const glm::vec3& n);

}  // namespace aof
