// An ambient occlusion field in memory: the field frame, the run-time parameters, the bake
// parameters that produced it, and the payload (METHOD.md, "Storing the field").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace aof {

enum class PayloadFormat : std::uint32_t { Float32 = 0, Float16 = 1 };

// How a field was baked; stored in the file for provenance and cache keys.
// The quadric edge-collapse decimater run before baking (file values: docs/FORMAT.md).
enum class Simplifier : std::uint32_t { OpenMesh = 0, MeshOptimizer = 1 };

struct BakeParameters {
  // Defaults are the `default` preset (aof/presets.h).
  std::uint32_t supersampling = 2;      // fine texels per stored texel, per axis
  std::uint32_t radialSamples = 6;      // sample points per fine texel
  std::uint32_t coverageFaceSize = 64;  // depth-cube face size at each sample point
  float nearestDistance = 0.02f;        // first sample's distance outside the hull (bounding radii)
  float filterWidth = 0.26f;            // Gaussian sigma of the low-pass filter, in stored texels
  std::uint32_t simplifyTriangles = 1000;  // occluder decimated to at most this many triangles (0: not)
  Simplifier simplifier = Simplifier::MeshOptimizer;  // which decimater, when simplifyTriangles > 0
  // Level of detail by distance: sample points far from the occluder see coarser versions
  // of it, simplified only as far as their depth cubes cannot resolve (docs/BAKE.md).
  bool distanceLevels = true;
};

// The bake's drift scale of the direction model's centre, bounding radii (Field::centreDriftScale).
constexpr float kCentreDriftScale = 0.04f;

// The direction model's second drift reach, bounding radii (format version 6; plane 5, C2).
constexpr float kCentreDriftFarScale = 0.3f;

// The bake's near scale of the Omega model, bounding radii (Field::omegaNearScale).
constexpr float kOmegaNearScale = 0.05f;

// Values per stored texel: a, b, c, r0 (plane 0), C0 (plane 1), C1 (plane 2), d (plane 3),
// e (plane 4), C2 (plane 5).
constexpr int kTexelValues = 15;

// One layer of a layered sheet (docs/BAKE.md, "Layers"): its mid-plane's height along the
// layers' normal and its half-thickness (field units), its convex outline counter-clockwise in
// the basis sheetPlaneBasis(layerNormal), at most 32 edges.
struct FieldLayer {
  float offset = 0.0f;
  float halfThickness = 0.0f;
  std::vector<glm::vec4> edges;
};

struct Field {
  std::uint32_t faceSize = 0;   // stored cube map: 6 x faceSize^2 texels
  glm::dvec3 centre{0.0};       // o, in the mesh's own (world) units
  double boundingRadius = 1.0;  // world units; lengths below are in bounding radii
  float rNear = 6.0f;           // fade starts
  float rFar = 8.0f;            // field ends: no occlusion at or beyond
  float A0 = 1.0f;              // occlusion deep inside the hull
  float p = 2.0f;               // inside-hull blend exponent
  // The direction model's drift scale k, bounding radii (aofCentreDrift in kernels/aof_runtime.h:
  // the bake's AOF_CENTRE_DRIFT_SCALE, bound to this default in field_io.cpp); 0 in files of
  // format versions 1 to 4, whose centre drifts as 1 / (1 + r).
  float centreDriftScale = kCentreDriftScale;
  // The Omega model's near scale k, bounding radii (aofOmegaNearTerm in kernels/aof_runtime.h:
  // the bake's AOF_OMEGA_NEAR_SCALE, bound to this default in field_io.cpp); 0 in files of
  // format versions 1 to 5, whose near variable is 1 / r.
  float omegaNearScale = kOmegaNearScale;
  // A sheet's unit plane normal (field frame), or 0: its cube map holds remapped directions
  // (aofSheetLookupSine in kernels/aof_runtime.h; docs/BAKE.md, "Sheets").
  glm::vec3 sheetNormal{0.0f};
  // A sheet's region in its plane (docs/BAKE.md, "Sheets"): boundary edges (ax, ay, bx, by) in
  // the plane basis sheetPlaneBasis(N) (field_frame.h), field units, the region on their left;
  // at most AOF_SHEET_MAX_EDGES. Empty for a field that is not a sheet's, and in files of
  // format versions 1 to 3 (the runtime then takes the convex outline from r0).
  std::vector<glm::vec4> sheetEdges;
  // A sheet's half-thickness (field units: the largest |N.x| of a vertex): the region stands at
  // the face on a receiver's side. -1 where unknown (files of format versions 1 to 3).
  float sheetHalfThickness = -1.0f;
  // Layered sheets (2 to 4 parallel thin convex parts; not a sheet): their unit normal and the
  // layers; A is their regions' union, the cube map unused. Empty otherwise and before version 4.
  glm::vec3 layerNormal{0.0f};
  std::vector<FieldLayer> layers;
  std::uint32_t fileVersion = 0;  // the format version it was read from (0: made in memory)
  BakeParameters bake;
  std::uint64_t meshHash = 0;
  std::uint32_t meshTriangles = 0;
  // Texel-major, texel = face * faceSize^2 + row * faceSize + column (GL order and orientation).
  std::vector<float> abcr0;  // a, b, c, r0 per texel (one RGBA cube map)
  std::vector<float> C0;     // C0x, C0y, C0z per texel (one RGB cube map)
  // C1x, C1y, C1z per texel (one RGB cube map): the centre's drift, Upsilon~ =
  // normalize(C0 + C1 g(r) - r w), g = k / (k + r - r0) - 1 with k = centreDriftScale
  // (aofCentreDrift; 0 in files of format versions 1, 2).
  std::vector<float> C1;
  // d and e per texel: the Omega model's near terms, Omega~ = 1 / (a r^2 + b r + c + d v + e v^2),
  // v = k / (k + r - r0) with k = omegaNearScale, or 1 / r in files before version 6
  // (aofModelOmega; d is 0 in files of format versions 1, 2, e before version 6).
  std::vector<float> d;
  std::vector<float> e;
  // C2x, C2y, C2z per texel (one RGB cube map): the centre's second drift, over the middle
  // distances, Upsilon~ = normalize(C0 + C1 g(r) + C2 g'(r) - r w), g' the drift with reach
  // kCentreDriftFarScale (aofCentreDrift; 0 in files before version 6).
  std::vector<float> C2;

  std::uint32_t texelCount() const { return 6u * faceSize * faceSize; }
};

}  // namespace aof
