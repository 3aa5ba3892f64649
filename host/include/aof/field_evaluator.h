// The run-time formula on the CPU (METHOD.md, "Run time"): the evaluator `aof query`, the
// tests and the GL runtime are checked against. Float arithmetic, like the shader.
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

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

  // A sheet's region for the runtime (docs/BAKE.md, "Sheets"): its boundary edges in the
  // plane basis (sheetU, sheetV) below, the field's stored ones or, for a file without them
  // (format versions 1 to 3), its convex outline from r0 (AOF_SHEET_OUTLINE_VERTICES points
  // at equal azimuths); empty for a field that is not a sheet's. The GL runtime takes the same.
  const std::vector<glm::vec4>& sheetEdges() const { return sheetEdges_; }
  const glm::vec3& sheetU() const { return sheetU_; }
  const glm::vec3& sheetV() const { return sheetV_; }
  // The sheet's half-thickness for aofSheetRegionWeight and aofSheetFaceHeight: the file's, or
  // -1 (unknown: the region only inside the lens) where the region is the convex outline.
  float sheetHalfThickness() const { return sheetHalfThickness_; }

 private:
  void texel(std::uint32_t face, int column, int row, float values[kTexelValues]) const;
  Field field_;
  std::vector<glm::vec4> sheetEdges_;
  glm::vec3 sheetU_{0.0f}, sheetV_{0.0f};
  float sheetHalfThickness_ = -1.0f;
};

// A of a flat region at x for the unit normal n: its boundary edges (ax, ay, bx, by) in the
// plane through o spanned by (u, v), the region on their left, clipped to n's side of x's
// tangent plane, Lambert's formula (aofClippedEdgeOcclusion). Exact for any flat region,
// holes and bays included; field.frag's sheetRegionOcclusion is the same sum in GLSL.
float regionOcclusion(const std::vector<glm::vec4>& edges, const glm::vec3& u, const glm::vec3& v, const glm::vec3& x,
                      const glm::vec3& n);

// A of a layered sheet (docs/BAKE.md, "Layers") at x for the unit normal n: the union of its
// layers' regions as x sees them. Each layer's region stands at its face on x's side; a layer
// whose plane x lies in is edge-on. The union's boundary is each region's edges where they lie
// outside every other region on the same side of x (central projection between parallel
// planes is a scaling about x's foot; each outline is convex, so "inside" is a clip of the
// edge by the other's edges), and Lambert's formula runs over those pieces
// (aofClippedEdgeOcclusion), layers above and below x summed apart. field.frag's
// layeredOcclusion is the same loop in GLSL.
float layeredOcclusion(const std::vector<FieldLayer>& layers, const glm::vec3& N, const glm::vec3& u, const glm::vec3& v,
                       const glm::vec3& x, const glm::vec3& n);

}  // namespace aof
