#include <aof/bake.h>
#include <aof/error.h>
#include <aof/field_frame.h>
#include "util/kernel_math.h"
#include "util/parallel.h"
#include "bake/bake_settings_table.h"
#include "bake/radial_samples.h"
#include "mesh/simplify.h"

#include "bake/low_pass_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <sys/resource.h>
#include <glm/geometric.hpp>

namespace aof {
namespace {

constexpr double kFourPi = 12.566370614359172;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

std::vector<OccluderGeometry> bakeOccluderLevels(const Mesh& mesh, const FieldFrame& frame,
                                                 const BakeSettings& settings, Simplification* base,
                                                 std::vector<std::shared_ptr<const Mesh>>* levelMeshes) {
  Simplification simplified = simplifyForBake(mesh, settings.sampling, frame.boundingRadius);
  std::vector<DistanceLevel> levels = distanceLevels(simplified.mesh, simplified.deviation / frame.boundingRadius,
                                                     settings.sampling, settings.rFar, frame.boundingRadius);
  std::vector<OccluderGeometry> geometry;
  for (DistanceLevel& level : levels) {
    geometry.push_back(fieldOccluder(level.mesh, frame));
    geometry.back().deviation = level.deviation;
    geometry.back().minDistance = level.minDistance;
    if (levelMeshes) levelMeshes->push_back(std::make_shared<const Mesh>(std::move(level.mesh)));
  }
  if (base) *base = std::move(simplified);
  return geometry;
}

std::uint8_t levelForDistance(const std::vector<OccluderGeometry>& levels, double hullDistance) {
  std::uint8_t level = 0;
  while (level + 1u < levels.size() && levels[level + 1u].minDistance <= hullDistance) ++level;
  return level;
}

void BakeBackend::coverAndFit(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                              FitProblem& problem, std::vector<TexelModel>& models, const PointsDone& pointsDone,
                              double& coverageSeconds, double& fitSeconds) {
  std::vector<double> coverage;
  const auto coverageStart = Clock::now();
  computeCoverage(points, levels, coverage, true, pointsDone);
  coverageSeconds += secondsSince(coverageStart);
  problem.points = &points;
  problem.coverage = &coverage;
  const auto fitStart = Clock::now();
  fitTexels(problem, models);
  fitSeconds += secondsSince(fitStart);
  problem.coverage = nullptr;
}

std::vector<double> OccluderGeometry::soup() const {
  std::vector<double> result;
  result.reserve(9 * triangles.size());
  for (const auto& tri : triangles)
    for (const std::uint32_t v : tri) result.insert(result.end(), {positions[v].x, positions[v].y, positions[v].z});
  return result;
}

OccluderGeometry fieldOccluder(const Mesh& mesh, const FieldFrame& frame) {
  OccluderGeometry occluder;
  occluder.positions.reserve(mesh.positions.size());
  for (const glm::dvec3& p : mesh.positions) occluder.positions.push_back(frame.toField(p));
  occluder.triangles = mesh.triangles;
  occluder.closedSurface = isClosedOrientedSurface(mesh);
  return occluder;
}

void BakeSettings::validate() const {
  forEachBakeSetting(*this, [](const BakeSettingInfo& info, const auto& member) {
    const double value = settingNumber(member);
    if (const std::string problem = settingValueProblem(info, value); !problem.empty())
      fail(ErrorKind::Usage, info.key, " = ", value, " ", problem);
  });
  // What the table's ranges alone do not say.
  if (faceSize * sampling.supersampling > 1024)
    fail(ErrorKind::Usage, "faceSize x supersampling = ", faceSize * sampling.supersampling, " is outside [1, 1024]");
  if (rNear > rFar) fail(ErrorKind::Usage, "rNear = ", rNear, " is beyond rFar = ", rFar);
  static_assert(AOF_MAX_COVERAGE_FACE == 64, "the depthCube range in bake_settings_table.h");
}

std::unique_ptr<BakeBackend> makeBakeBackend(const std::string& sampler, const std::string& deviceSpec) {
  if (sampler == "opencl") return makeOpenClBackend(deviceSpec);
  if (sampler == "embree") return makeEmbreeBackend();
  if (sampler == "reference") return makeReferenceBackend();
  fail(ErrorKind::Usage, "unknown sampler '", sampler, "' (opencl, embree or reference)");
}

Field bakeField(const Mesh& mesh, const BakeSettings& settings, BakeBackend& backend, BakeStats* statsOut,
                const BakeProgress& progress) {
  settings.validate();
  const auto start = Clock::now();
  BakeStats stats;

  // 1. Field frame: centre, bounding radius, convex hull (field units).
  const FieldFrame frame = computeFieldFrame(mesh);
  stats.frameSeconds = secondsSince(start);

  // 2. The occluder in the field frame, simplified if asked, and its levels of detail by
  //    distance for the far samples (simplify.h).
  const auto simplifyStart = Clock::now();
  Simplification simplified;
  std::vector<std::shared_ptr<const Mesh>> levelMeshes;
  std::vector<OccluderGeometry> levelGeometry = bakeOccluderLevels(mesh, frame, settings, &simplified, &levelMeshes);
  const auto occluderHeld = std::make_shared<const Mesh>(std::move(simplified.mesh));
  const Mesh& occluder = *occluderHeld;
  if (occluder.triangles.size() < mesh.triangles.size()) stats.bakedOccluder = occluderHeld;
  stats.inputTriangles = simplified.inputTriangles;
  stats.simplifyDeviation = simplified.deviation / frame.boundingRadius;
  stats.simplifySeconds = secondsSince(simplifyStart);
  for (std::size_t l = 0; l < levelGeometry.size(); ++l)
    stats.levels.push_back({levelGeometry[l].triangles.size(), levelGeometry[l].deviation, levelGeometry[l].minDistance,
                            0, levelMeshes[l]});
  //    The depth cube's texels, exact solid angles.
  const auto occluderStart = Clock::now();
  backend.setOccluderLevels(levelGeometry, makeCubeTexelTable(settings.sampling.coverageFaceSize));
  stats.occluderSeconds = secondsSince(occluderStart);
  const auto tableStart = Clock::now();
  stats.triangles = occluder.triangles.size();

  // 3. Stored texels: r0 along each texel direction.
  const std::uint32_t size = settings.faceSize;
  const std::uint32_t storedCount = cubeTexelCount(size);
  std::vector<double> r0(storedCount);
  parallelFor(storedCount,
              [&](std::size_t t) { r0[t] = frame.r0(frame.sampleDirection(texelDirection(static_cast<std::uint32_t>(t), size))); });

  // 4. Fine texels (the finer angular resolution of step 5) and their radial samples.
  const std::uint32_t fineSize = size * settings.sampling.supersampling;
  const CubeTexelTable fine = makeCubeTexelTable(fineSize);
  const std::uint32_t fineCount = cubeTexelCount(fineSize);
  const std::uint32_t radialCount = settings.sampling.radialSamples;
  std::vector<double> fineRadii(static_cast<std::size_t>(fineCount) * radialCount);
  std::vector<std::uint8_t> fineLevels(fineRadii.size(), 0);  // the level each sample sees
  // Where the samples go: a sheet's stored directions are remapped (FieldFrame::sampleDirection).
  std::vector<glm::dvec3> fineDirection(fineCount);
  parallelFor(fineCount, [&](std::size_t f) { fineDirection[f] = frame.sampleDirection(fine.centreDirection[f]); });
  std::vector<double> fineR0 = r0;                            // the same directions without supersampling
  if (fineSize != size) {
    fineR0.resize(fineCount);
    parallelFor(fineCount, [&](std::size_t f) { fineR0[f] = frame.r0(fineDirection[f]); });
  }
  for (std::uint32_t f = 0; f < fineCount; ++f) {
    const double hullDistance = fineR0[f];
    radialSampleRadii(hullDistance, settings, &fineRadii[static_cast<std::size_t>(f) * radialCount]);
    for (std::uint32_t k = 0; k < radialCount; ++k) {
      const std::size_t i = static_cast<std::size_t>(f) * radialCount + k;
      fineLevels[i] = levelForDistance(levelGeometry, fineRadii[i] - hullDistance);
    }
  }

  // 5. Low-pass footprints of the stored texels.
  std::vector<LowPassFootprint> footprints(storedCount);
  parallelFor(storedCount, [&](std::size_t t) {
    footprints[t] = lowPassFootprint(static_cast<std::uint32_t>(t), settings, fine, fineSize, frame.sheetNormal);
  });

  stats.tableSeconds = secondsSince(tableStart);

  // 6. Batches of stored texels, sized so that their fine texels' samples fit the bound.
  std::vector<TexelModel> models(storedCount);
  std::vector<std::uint32_t> localIndex(fineCount, UINT32_MAX);
  std::uint64_t estimatedTotal = static_cast<std::uint64_t>(fineCount) * radialCount;
  std::uint64_t pointsDone = 0;
  std::uint32_t batchBegin = 0;
  while (batchBegin < storedCount) {
    std::vector<std::uint32_t> fineList;
    std::uint32_t batchEnd = batchBegin;
    while (batchEnd < storedCount) {
      std::size_t added = 0;
      for (const std::uint32_t f : footprints[batchEnd].fine) added += localIndex[f] == UINT32_MAX;
      if (batchEnd > batchBegin && (fineList.size() + added) * radialCount > settings.maxBatchPoints) break;
      for (const std::uint32_t f : footprints[batchEnd].fine) {
        if (localIndex[f] == UINT32_MAX) {
          localIndex[f] = static_cast<std::uint32_t>(fineList.size());
          fineList.push_back(f);
        }
      }
      ++batchEnd;
    }
    std::vector<double> points;
    std::vector<std::uint8_t> pointLevels;
    points.reserve(fineList.size() * radialCount * 4);
    for (const std::uint32_t f : fineList) {
      for (std::uint32_t k = 0; k < radialCount; ++k) {
        const std::size_t i = static_cast<std::size_t>(f) * radialCount + k;
        const glm::dvec3 x = fineRadii[i] * fineDirection[f];
        points.insert(points.end(), {x.x, x.y, x.z, fineRadii[i]});
        pointLevels.push_back(fineLevels[i]);
        ++stats.levels[fineLevels[i]].samplePoints;
      }
    }
    stats.samplePoints += points.size() / 4;

    FitProblem problem;
    problem.radialCount = radialCount;
    problem.extendedModel = !frame.isSheet();
    problem.secondDrift = settings.sampling.supersampling > 1;
    problem.points = &points;
    for (std::uint32_t t = batchBegin; t < batchEnd; ++t) {
      FitProblem::Task task;
      task.neighbourBegin = static_cast<std::uint32_t>(problem.fineIndex.size());
      double rMin = r0[t];
      for (std::size_t n = 0; n < footprints[t].fine.size(); ++n) {
        const std::uint32_t f = footprints[t].fine[n];
        problem.fineIndex.push_back(localIndex[f]);
        problem.fineWeight.push_back(footprints[t].weight[n]);
        rMin = std::min(rMin, fineRadii[static_cast<std::size_t>(f) * radialCount]);
      }
      task.neighbourEnd = static_cast<std::uint32_t>(problem.fineIndex.size());
      task.rMin = rMin;
      task.rMax = settings.rFar;
      task.r0 = r0[t];
      problem.tasks.push_back(task);
    }
    std::vector<TexelModel> batchModels;
    backend.coverAndFit(
        points, pointLevels, problem, batchModels,
        [&](std::uint64_t done) {
          pointsDone += done;
          estimatedTotal = std::max(estimatedTotal, pointsDone);
          if (progress) progress(pointsDone, estimatedTotal);
        },
        stats.coverageSeconds, stats.fitSeconds);
    AOF_CHECK(batchModels.size() == batchEnd - batchBegin);
    std::copy(batchModels.begin(), batchModels.end(), models.begin() + batchBegin);
    for (const std::uint32_t f : fineList) localIndex[f] = UINT32_MAX;
    ++stats.batches;
    batchBegin = batchEnd;
  }

  // 7. A0: the occlusion at o averaged over all normals, Omega(o) / 4 pi.
  std::vector<double> centreCoverage;
  backend.computeCoverage({0.0, 0.0, 0.0, 0.0}, centreCoverage, false, {});
  const double A0 = std::clamp(centreCoverage[0] / kFourPi, 0.0, 1.0);

  // 8. The field.
  Field field;
  field.faceSize = size;
  field.centre = frame.centre;
  field.boundingRadius = frame.boundingRadius;
  field.rNear = settings.rNear;
  field.rFar = settings.rFar;
  field.A0 = static_cast<float>(A0);
  field.sheetNormal = glm::vec3(frame.sheetNormal);
  for (const glm::dvec4& edge : frame.sheetEdges) field.sheetEdges.emplace_back(edge);
  field.sheetHalfThickness = frame.isSheet() ? static_cast<float>(frame.sheetHalfThickness) : -1.0f;
  field.layerNormal = glm::vec3(frame.layerNormal);
  for (const SheetLayerGeometry& layer : frame.layers) {
    FieldLayer stored;
    stored.offset = static_cast<float>(layer.offset);
    stored.halfThickness = static_cast<float>(layer.halfThickness);
    for (const glm::dvec4& edge : layer.edges) stored.edges.emplace_back(edge);
    field.layers.push_back(std::move(stored));
  }
  field.p = settings.p;
  field.bake = settings.sampling;
  field.bake.distanceLevels = levelGeometry.size() > 1;  // what the bake did: none made, none used
  field.meshHash = meshHash(mesh);
  field.meshTriangles = static_cast<std::uint32_t>(mesh.triangles.size());
  field.abcr0.resize(4ull * storedCount);
  field.C0.resize(3ull * storedCount);
  field.C1.resize(3ull * storedCount);
  field.d.resize(storedCount);
  field.e.resize(storedCount);
  field.C2.resize(3ull * storedCount);
  for (std::uint32_t t = 0; t < storedCount; ++t) {
    const TexelModel& m = models[t];
    const double values[kTexelValues] = {m.a,     m.b,     m.c,     r0[t],   m.C0[0], m.C0[1],
                                         m.C0[2], m.C1[0], m.C1[1], m.C1[2], m.d,   m.e, m.C2[0], m.C2[1], m.C2[2]};
    for (double v : values) AOF_CHECK(std::isfinite(v));
    for (int i = 0; i < 4; ++i) field.abcr0[4 * t + i] = static_cast<float>(values[i]);
    for (int i = 0; i < 3; ++i) field.C0[3 * t + i] = static_cast<float>(values[4 + i]);
    for (int i = 0; i < 3; ++i) field.C1[3 * t + i] = static_cast<float>(values[7 + i]);
    field.d[t] = static_cast<float>(values[10]);
    field.e[t] = static_cast<float>(values[11]);
    for (int i = 0; i < 3; ++i) field.C2[3 * t + i] = static_cast<float>(values[12 + i]);
    stats.emptyTexels += (m.flags & AOF_FIT_EMPTY) != 0;
    stats.fallbackTexels += (m.flags & AOF_FIT_OMEGA_FALLBACK) != 0;
    stats.clampedTexels += (m.flags & AOF_FIT_DIRECTION_CLAMPED) != 0;
  }
  stats.device = backend.deviceName();  // last: an OpenCL backend may still be setting up until step 2
  stats.storedTexels = storedCount;
  stats.fineTexels = fineCount;
  stats.seconds = secondsSince(start);
  if (statsOut) *statsOut = stats;
  return field;
}

std::uint64_t peakMemoryBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024u;  // Linux reports KiB
}

}  // namespace aof
