// The bake (METHOD.md, "Precomputation"): from a mesh to a field, through a backend that
// computes coverage at sample points and fits texels: OpenCL kernels, or the plain C++
// double-precision reference path.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <aof/cube_map.h>
#include <aof/field.h>
#include <aof/mesh.h>

namespace aof {

struct FieldFrame;

struct BakeSettings {
  std::uint32_t faceSize = 20;  // stored cube map face
  BakeParameters sampling;      // supersampling, radial samples, depth cube, filter
  float rFar = 8.0f;            // field's outer radius, bounding radii
  float rNear = 6.0f;           // fade starts, bounding radii
  float p = 2.0f;               // inside-hull blend exponent
  // Sample points computed per batch: bounds device and host memory for any resolution.
  std::uint64_t maxBatchPoints = 1u << 18;

  void validate() const;  // throws aof::Error (Usage) naming the absurd parameter
};

struct BakeStats {
  std::string device;
  std::uint32_t storedTexels = 0, fineTexels = 0, batches = 0;
  std::uint64_t samplePoints = 0, triangles = 0;  // triangles baked (after simplification)
  std::uint64_t inputTriangles = 0;
  double simplifyDeviation = 0.0;  // Simplification::deviation, bounding radii
  std::shared_ptr<const Mesh> bakedOccluder;  // the simplified mesh baked; null when not simplified
  std::uint32_t emptyTexels = 0, fallbackTexels = 0, clampedTexels = 0;
  // The levels of detail by distance (level 0: the occluder baked) and the points each served.
  struct Level {
    std::uint64_t triangles = 0;
    double deviation = 0.0, minDistance = 0.0;  // bounding radii
    std::uint64_t samplePoints = 0;
    std::shared_ptr<const Mesh> mesh;  // in the input's own coordinates
  };
  std::vector<Level> levels;
  // Wall time of the bake and of its phases: the field frame (hull, centre), simplification,
  // handing the occluder to the backend, the texel tables, footprints and radii, coverage and
  // the fit (their sum is at most `seconds`).
  double seconds = 0.0, frameSeconds = 0.0, simplifySeconds = 0.0, occluderSeconds = 0.0, tableSeconds = 0.0,
         coverageSeconds = 0.0, fitSeconds = 0.0;
};

// Called with (sample points done, total sample points).
using BakeProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

// The fit problem of one batch; arrays hold doubles, the backend converts as it needs.
struct FitProblem {
  struct Task {
    std::uint32_t neighbourBegin, neighbourEnd;
    double rMin, rMax;
    double r0;  // the stored texel's hull distance (the direction model's aofCentreDrift)
  };
  std::vector<Task> tasks;
  std::vector<std::uint32_t> fineIndex;  // batch-local fine texel per neighbour
  std::vector<double> fineWeight;
  std::uint32_t radialCount = 0;
  // Whether the model has the terms beyond METHOD.md's, the Omega model's d and the
  // direction model's C1 (aofModelOmega, aofCentreDrift): not for sheets, whose remapped
  // directions and lens METHOD.md's model already follows (docs/BAKE.md).
  bool extendedModel = true;
  // Whether the direction model also has its second drift (C2): only where a stored texel has
  // several fine texels (supersampling 2 or more), whose lines condition its nine unknowns; on
  // one line they fit the samples and miss between them (docs/BAKE.md, "A second drift").
  bool secondDrift = true;
  const std::vector<double>* points = nullptr;    // 4 per sample: x, y, z, r
  const std::vector<double>* coverage = nullptr;  // 4 per sample: Omega, integral of w
};

struct TexelModel {
  double a = 0, b = 0, c = 0, d = 0, e = 0;
  double C0[3] = {0, 0, 0};
  double C1[3] = {0, 0, 0};
  double C2[3] = {0, 0, 0};
  double omegaRms = 0;
  std::uint32_t flags = 0;
};

// The occluder as a backend sees it: positions in the field frame (bounding radii), triangles,
// and whether they form a closed oriented surface (isClosedOrientedSurface).
struct OccluderGeometry {
  std::vector<glm::dvec3> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  bool closedSurface = false;
  double deviation = 0.0;    // bounding radii: how far it is from the input mesh (0: it is the input)
  double minDistance = 0.0;  // bounding radii from the hull: the nearest sample points it serves
  // Self-occlusion's far passes (HemisphereCells): > 0 asks a backend that shares far fields
  // for each cluster's twin, its triangles simplified deviating at most this (bounding radii).
  double twinDeviation = 0.0;

  std::vector<double> soup() const;  // 9 doubles per triangle
};

// The mesh in the field frame (FieldFrame::toField), with its closedness.
OccluderGeometry fieldOccluder(const Mesh& mesh, const FieldFrame& frame);

// What a bake samples, level by level, in the field frame: level 0 what simplifyForBake
// makes of the mesh (returned in `base` too, when given), then its levels of detail by
// distance (distanceLevels in simplify.h).
// `levelMeshes`, when given, receives every level as a mesh in the input's own coordinates.
struct Simplification;
std::vector<OccluderGeometry> bakeOccluderLevels(const Mesh& mesh, const FieldFrame& frame, const BakeSettings& settings,
                                                 Simplification* base = nullptr,
                                                 std::vector<std::shared_ptr<const Mesh>>* levelMeshes = nullptr);

// The level a sample point `hullDistance` bounding radii outside the hull sees: the
// coarsest whose minDistance is at most that.
std::uint8_t levelForDistance(const std::vector<OccluderGeometry>& levels, double hullDistance);

// Called with the number of sample points just finished.
using PointsDone = std::function<void(std::uint64_t)>;

// Self-occlusion's shared far field (AofSelfCell in kernels/aof_types.h): shading vertices
// near each other with similar normals form a cell; a point of no cell is computed alone.
struct HemisphereCells {
  double nearRadius = 0.0;               // the cells' near/far split, bounding radii
  std::vector<double> centres, normals;  // 3 doubles per cell; normals unit, the members' mean
  std::vector<double> spread;            // per cell: the most any member's normal is from its mean (|n - mean|)
  std::vector<double> reach;             // per cell: the farthest any member point is from its centre
  std::vector<std::uint32_t> pointCell;  // per point: its cell, or kNoCell
  static constexpr std::uint32_t kNoCell = 0xffffffffu;
};

// How a backend got ready: seconds (for OpenCL: finding the device, the context and the
// program, on a thread of its own) and where its program came from ("" when it has none).
struct BackendSetup {
  double seconds = 0.0;
  std::string program;
};

class BakeBackend {
 public:
  virtual ~BakeBackend() = default;
  virtual std::string deviceName() const = 0;
  virtual BackendSetup setup() const { return {}; }
  // The occluder and the depth-cube texel table every later coverage uses: levels of detail,
  // level 0 the occluder itself, later ones coarser versions for far sample points.
  virtual void setOccluderLevels(const std::vector<OccluderGeometry>& levels, const CubeTexelTable& table) = 0;
  void setOccluder(const OccluderGeometry& occluder, const CubeTexelTable& table) {
    setOccluderLevels({occluder}, table);
  }
  // points: 4 doubles each (x, y, z, r); levels: the occluder level each point sees (empty:
  // level 0 for all); writes 4 doubles each (Omega, integral of w dw). outsideHull: every
  // point lies outside the occluder's convex hull, so a backend may use what that implies
  // (one facing of a closed surface covers all).
  virtual void computeCoverage(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                               std::vector<double>& coverage, bool outsideHull, const PointsDone& pointsDone) = 0;
  void computeCoverage(const std::vector<double>& points, std::vector<double>& coverage, bool outsideHull,
                       const PointsDone& pointsDone) {
    computeCoverage(points, {}, coverage, outsideHull, pointsDone);
  }
  // Self-occlusion's coverage (self_occlusion.h): at each point (4 doubles, the r unused), of
  // the hemisphere n . w > 0 around its unit normal (3 doubles per point) only, on level 0,
  // from points anywhere (no culling hints); 4 doubles each (Omega, integral of w dw).
  virtual void computeHemisphereCoverage(const std::vector<double>& points, const std::vector<double>& normals,
                                         std::vector<double>& coverage, const PointsDone& pointsDone) = 0;
  // The same with a far field shared per cell (HemisphereCells): where a backend implements
  // it, the clusters wholly beyond cells.nearRadius of a point's cell centre are seen from
  // that centre, once per cell; this default computes every point on its own (exact).
  virtual void computeSharedHemisphereCoverage(const std::vector<double>& points, const std::vector<double>& normals,
                                               const HemisphereCells& cells, std::vector<double>& coverage,
                                               const PointsDone& pointsDone) {
    (void)cells;
    computeHemisphereCoverage(points, normals, coverage, pointsDone);
  }
  virtual void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) = 0;

  // One batch of the bake: coverage at the points outside the hull, then the fit of
  // `problem` on those points and that coverage (problem.points is set, problem.coverage is
  // filled here). This default goes through the host; a device backend overrides it to keep
  // the coverage where it computed it. Adds the seconds each took to the two counters.
  virtual void coverAndFit(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                           FitProblem& problem, std::vector<TexelModel>& models, const PointsDone& pointsDone,
                           double& coverageSeconds, double& fitSeconds);
};

// OpenCL device chosen by `deviceSpec` (see opencl_device.h); throws aof::Error (Device).
std::unique_ptr<BakeBackend> makeOpenClBackend(const std::string& deviceSpec);
std::unique_ptr<BakeBackend> makeReferenceBackend();
// Omega and Upsilon by Embree rays through the depth-cube texel centres (coherent packets of
// 8 or 16 rays over tiles of one face, every core), the fit in double.
std::unique_ptr<BakeBackend> makeEmbreeBackend(int packetRays = 16);

// By sampler name, as `aof bake --sampler` takes it: "opencl" (on the device `deviceSpec`
// selects), "embree" or "reference"; any other name is a usage error.
std::unique_ptr<BakeBackend> makeBakeBackend(const std::string& sampler, const std::string& deviceSpec);

// The double-precision fit of the reference path, for backends that compute only coverage.
void fitTexelsReference(const FitProblem& problem, std::vector<TexelModel>& models);

Field bakeField(const Mesh& mesh, const BakeSettings& settings, BakeBackend& backend, BakeStats* stats = nullptr,
                const BakeProgress& progress = {});

// Process peak resident memory so far, bytes.
std::uint64_t peakMemoryBytes();

}  // namespace aof
