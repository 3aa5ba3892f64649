// The run-time formula on the CPU (METHOD.md, "Run time"): the evaluator `aof query`, the
// tests and the GL runtime are checked against. Float arithmetic, like the shader.
#pragma once

#include <array>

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

 private:
  void texel(std::uint32_t face, int column, int row, float values[kTexelValues]) const;
  Field field_;
};

}  // namespace aof
