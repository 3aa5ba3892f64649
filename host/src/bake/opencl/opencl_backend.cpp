// The bake's OpenCL backend: coverage (kernels/coverage.cl) and fit (kernels/fit.cl).
#include "bake/occluder_clusters.h"
#include "bake/opencl/opencl.h"

#include <aof/bake.h>
#include <aof/error.h>
#include "util/kernel_math.h"
#include "util/log.h"
#include <aof/opencl_device.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>

namespace aof {
namespace {

// Points per enqueue: keeps each launch short (GPU watchdogs, progress updates) while
// amortising launch overhead.
constexpr std::size_t kPointsPerLaunch = 4096;

// AOF_FAULT_INJECT_LAUNCH_LIMIT=N makes every coverage launch above N points fail as if
// out of resources: the tests' way to reach the retry path on a device that never fails.
std::size_t faultInjectionLaunchLimit() {
  static const std::size_t limit = [] {
    const char* text = std::getenv("AOF_FAULT_INJECT_LAUNCH_LIMIT");
    return text && *text ? static_cast<std::size_t>(std::strtoull(text, nullptr, 10)) : SIZE_MAX;
  }();
  return limit;
}

std::size_t roundUp(std::size_t value, std::size_t multiple) { return (value + multiple - 1) / multiple * multiple; }

template <typename T>
cl::Buffer upload(cl::Context& context, const std::vector<T>& data, cl_mem_flags access = CL_MEM_READ_ONLY) {
  std::vector<T> one(1);  // OpenCL has no empty buffers
  const std::vector<T>& source = data.empty() ? one : data;
  return cl::Buffer(context, access | CL_MEM_COPY_HOST_PTR, source.size() * sizeof(T), const_cast<T*>(source.data()));
}

// Per depth-cube row (face, row), the running sums over its texels, accumulated in double.
std::vector<AofRowPrefix> makeRowPrefix(const CubeTexelTable& table) {
  const std::uint32_t size = table.faceSize;
  std::vector<AofRowPrefix> prefix(static_cast<std::size_t>(6) * size * (size + 1));
  for (std::uint32_t row = 0; row < 6 * size; ++row) {
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::uint32_t column = 0; column <= size; ++column) {
      prefix[row * (size + 1) + column] = {static_cast<float>(sum[0]), static_cast<float>(sum[1]),
                                           static_cast<float>(sum[2]), static_cast<float>(sum[3])};
      if (column == size) break;
      const std::uint32_t texel = row * size + column;
      const double solidAngle = table.solidAngle[texel];
      sum[0] += solidAngle;
      sum[1] += solidAngle * table.meanDirection[texel].x;
      sum[2] += solidAngle * table.meanDirection[texel].y;
      sum[3] += solidAngle * table.meanDirection[texel].z;
    }
  }
  return prefix;
}

class OpenClBackend final : public BakeBackend {
 public:
  // The device is found and its program built or loaded on a thread of its own, while the
  // caller reads and simplifies the mesh; the first call that needs it waits (and rethrows
  // what the set-up threw).
  explicit OpenClBackend(const std::string& spec)
      : pending_(std::async(std::launch::async, [spec] { return &openClRuntime(spec); }).share()) {}

  std::string deviceName() const override { return runtime().deviceName; }
  BackendSetup setup() const override { return {runtime().setupSeconds, runtime().programOrigin}; }

  void setOccluderLevels(const std::vector<OccluderGeometry>& levels, const CubeTexelTable& table) override {
    AOF_CHECK(!levels.empty() && levels.size() <= 255);
    // Every level's clusters in one set of buffers; a level is a range of clusters.
    OccluderClusters all;
    std::vector<AofLevel> levelTable;
    std::vector<AofCluster> twins;
    for (const OccluderGeometry& level : levels) {
      OccluderClusters clusters = buildOccluderClusters(level);
      const auto soupBase = static_cast<aof_u32>(all.soup.size());
      levelTable.push_back({static_cast<aof_u32>(all.clusters.size()), static_cast<aof_u32>(clusters.clusters.size()),
                            level.closedSurface ? 1u : 0u, 0u});
      for (AofCluster cluster : clusters.clusters) {
        cluster.soupOffset += soupBase;
        all.clusters.push_back(cluster);
      }
      all.soup.insert(all.soup.end(), clusters.soup.begin(), clusters.soup.end());
      if (!clusters.twins.empty()) {
        // the twins: a level of their own, after every other, for AOF_PASS_FAR
        AOF_CHECK(levels.size() == 1);
        twins = std::move(clusters.twins);
        for (AofCluster& twin : twins) twin.soupOffset += soupBase;
      }
    }
    twinLevel_ = 0;
    if (!twins.empty()) {
      twinLevel_ = static_cast<std::uint8_t>(levelTable.size());
      levelTable.push_back({static_cast<aof_u32>(all.clusters.size()), static_cast<aof_u32>(twins.size()),
                            levelTable[0].closedSurface, 0u});
      all.clusters.insert(all.clusters.end(), twins.begin(), twins.end());
    }
    uploadClusters(all, levelTable, table);
  }

  void uploadClusters(const OccluderClusters& all, const std::vector<AofLevel>& levelTable,
                      const CubeTexelTable& table) {
    levelCount_ = levelTable.size();
    coverageFaceSize_ = table.faceSize;
    try {
      clusters_ = upload(runtime().context, all.clusters);
      soup_ = upload(runtime().context, all.soup);
      levels_ = upload(runtime().context, levelTable);
      rowPrefix_ = upload(runtime().context, makeRowPrefix(table));
      groups_ = upload(runtime().context, clusterGroups(all.clusters));
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime().deviceName);
    }
  }

  void computeCoverage(const std::vector<double>& points, const std::vector<std::uint8_t>& levels,
                       std::vector<double>& coverage, bool outsideHull, const PointsDone& pointsDone) override {
    const std::size_t count = points.size() / 4;
    std::vector<AofCoverage> result(count);
    try {
      cl::Buffer pointBuffer = uploadPoints(points);
      cl::Buffer coverageBuffer = runCoverage(pointBuffer, levels, count, outsideHull, pointsDone);
      runtime().queue.enqueueReadBuffer(coverageBuffer, CL_TRUE, 0, count * sizeof(AofCoverage), result.data());
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime().deviceName);
    }
    widen(result, coverage);
  }

  void computeHemisphereCoverage(const std::vector<double>& points, const std::vector<double>& normals,
                                 std::vector<double>& coverage, const PointsDone& pointsDone) override {
    const std::size_t count = points.size() / 4;
    AOF_CHECK(normals.size() == 3 * count);
    std::vector<AofSamplePoint> normalsF(count);
    for (std::size_t i = 0; i < count; ++i) normalsF[i] = asKernelNormal(&normals[3 * i]);
    std::vector<AofCoverage> result(count);
    try {
      cl::Buffer pointBuffer = uploadPoints(points);
      cl::Buffer normalBuffer = upload(runtime().context, normalsF);
      // No one-facing cull: a closed mesh's parts may intersect, putting vertices inside its solid.
      cl::Buffer coverageBuffer = runCoverage(pointBuffer, {}, count, false, pointsDone, &normalBuffer);
      runtime().queue.enqueueReadBuffer(coverageBuffer, CL_TRUE, 0, count * sizeof(AofCoverage), result.data());
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime().deviceName);
    }
    widen(result, coverage);
  }

  // Cells a chunk at a time, so that their far masks (6 x face rows of 8 bytes each) stay
  // bounded: a chunk's far pass, then the near pass of its cells' points; the points of no
  // cell last, each on its own.
  void computeSharedHemisphereCoverage(const std::vector<double>& points, const std::vector<double>& normals,
                                       const HemisphereCells& cells, std::vector<double>& coverage,
                                       const PointsDone& pointsDone) override {
    const std::size_t count = points.size() / 4, cellCount = cells.centres.size() / 3;
    AOF_CHECK(normals.size() == 3 * count && cells.pointCell.size() == count && cells.normals.size() == 3 * cellCount &&
              cells.spread.size() == cellCount && cells.reach.size() == cellCount);
    // The points in cell order (the points of no cell after every cell's).
    std::vector<std::uint32_t> order(count);
    for (std::size_t i = 0; i < count; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return cells.pointCell[a] < cells.pointCell[b]; });
    for (const std::uint32_t cell : cells.pointCell) AOF_CHECK(cell == HemisphereCells::kNoCell || cell < cellCount);
    std::vector<AofCoverage> result(count);
    const std::size_t rows = 6 * static_cast<std::size_t>(coverageFaceSize_);
    try {
      std::size_t next = 0;  // into order
      for (std::size_t cellBegin = 0; cellBegin <= cellCount; cellBegin += kCellsPerChunk) {
        const bool lastChunk = cellBegin + kCellsPerChunk > cellCount;
        const std::size_t cellEnd = std::min(cellCount, cellBegin + kCellsPerChunk);
        const std::size_t chunkCells = cellEnd - cellBegin;
        // This chunk's points: those of its cells, and in the last chunk those of no cell too.
        std::size_t end = next;
        while (end < count && (cells.pointCell[order[end]] < cellEnd ||
                               (lastChunk && cells.pointCell[order[end]] == HemisphereCells::kNoCell)))
          ++end;
        if (end == next) continue;
        std::vector<AofSelfCell> cellTable(std::max<std::size_t>(chunkCells, 1));
        std::vector<double> centres(4 * std::max<std::size_t>(chunkCells, 1), 0.0);
        std::vector<AofSamplePoint> cellNormals(std::max<std::size_t>(chunkCells, 1));
        for (std::size_t c = 0; c < chunkCells; ++c) {
          const std::size_t at = cellBegin + c;
          const auto f = [](double v) { return static_cast<float>(v); };
          cellTable[c] = {f(cells.centres[3 * at]), f(cells.centres[3 * at + 1]), f(cells.centres[3 * at + 2]),
                          f(cells.nearRadius), f(cells.spread[at]), f(cells.reach[at]), 0.0f, 0.0f};
          for (int k = 0; k < 3; ++k) centres[4 * c + k] = cells.centres[3 * at + k];
          cellNormals[c] = asKernelNormal(&cells.normals[3 * at]);
        }
        cl::Buffer cellBuffer = upload(runtime().context, cellTable);
        cl::Buffer maskBuffer(runtime().context, CL_MEM_READ_WRITE,
                              std::max<std::size_t>(chunkCells, 1) * rows * sizeof(cl_ulong));
        if (chunkCells > 0) {
          cl::Buffer centreBuffer = uploadPoints(centres), cellNormalBuffer = upload(runtime().context, cellNormals);
          std::vector<std::uint32_t> unused(1, 0);
          cl::Buffer unusedBuffer = upload(runtime().context, unused);
          const SelfPass far{AOF_PASS_FAR, &cellBuffer, &unusedBuffer, &maskBuffer};
          // the far clusters as their twins (level twinLevel_), where the occluder has them
          runCoverage(centreBuffer, std::vector<std::uint8_t>(chunkCells, twinLevel_), chunkCells, false, {},
                      &cellNormalBuffer, &far);
        }
        const std::size_t chunkPoints = end - next;
        std::vector<double> chunkPointData(4 * chunkPoints);
        std::vector<AofSamplePoint> chunkNormals(chunkPoints);
        std::vector<std::uint32_t> chunkCellOf(chunkPoints);
        for (std::size_t k = 0; k < chunkPoints; ++k) {
          const std::uint32_t i = order[next + k];
          for (int j = 0; j < 4; ++j) chunkPointData[4 * k + j] = points[4 * i + j];
          chunkNormals[k] = asKernelNormal(&normals[3 * i]);
          const std::uint32_t cell = cells.pointCell[i];
          chunkCellOf[k] = cell == HemisphereCells::kNoCell ? AOF_NO_CELL : static_cast<std::uint32_t>(cell - cellBegin);
        }
        cl::Buffer pointBuffer = uploadPoints(chunkPointData), normalBuffer = upload(runtime().context, chunkNormals);
        cl::Buffer cellOfBuffer = upload(runtime().context, chunkCellOf);
        const SelfPass near{AOF_PASS_NEAR, &cellBuffer, &cellOfBuffer, &maskBuffer};
        cl::Buffer coverageBuffer = runCoverage(pointBuffer, {}, chunkPoints, false, pointsDone, &normalBuffer, &near);
        std::vector<AofCoverage> chunkResult(chunkPoints);
        runtime().queue.enqueueReadBuffer(coverageBuffer, CL_TRUE, 0, chunkPoints * sizeof(AofCoverage),
                                          chunkResult.data());
        for (std::size_t k = 0; k < chunkPoints; ++k) result[order[next + k]] = chunkResult[k];
        next = end;
      }
      AOF_CHECK(next == count);
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime().deviceName);
    }
    widen(result, coverage);
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override {
    try {
      const std::vector<float> coverage(problem.coverage->begin(), problem.coverage->end());
      runFit(problem, uploadPoints(*problem.points), upload(runtime().context, coverage), models);
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime().deviceName);
    }
  }

  // The coverage stays on the device, where the fit reads it (AofCoverage and the fit's four
  // floats per sample are one layout, as are AofSamplePoint and its points).
  void coverAndFit(const std::vector<double>& points, const std::vector<std::uint8_t>& levels, FitProblem& problem,
                   std::vector<TexelModel>& models, const PointsDone& pointsDone, double& coverageSeconds,
                   double& fitSeconds) override {
    using Clock = std::chrono::steady_clock;
    try {
      const auto coverageStart = Clock::now();
      cl::Buffer pointBuffer = uploadPoints(points);
      cl::Buffer coverageBuffer = runCoverage(pointBuffer, levels, points.size() / 4, true, pointsDone);
      const auto fitStart = Clock::now();
      coverageSeconds += std::chrono::duration<double>(fitStart - coverageStart).count();
      problem.points = &points;
      runFit(problem, pointBuffer, coverageBuffer, models);
      fitSeconds += std::chrono::duration<double>(Clock::now() - fitStart).count();
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime().deviceName);
    }
  }

 private:
  // Cells per chunk of computeSharedHemisphereCoverage: 6 MB of far masks at a 32 cube.
  static constexpr std::size_t kCellsPerChunk = 4096;
  std::uint8_t twinLevel_ = 0;  // the level of the clusters' twins (0: none, the clusters themselves)

  // Self-occlusion's pass (AOF_PASS_*) and its buffers: the cells (AofSelfCell), each
  // point's cell, and the cells' far masks.
  struct SelfPass {
    cl_uint farPass;
    const cl::Buffer* cells;
    const cl::Buffer* pointCells;
    const cl::Buffer* masks;
  };

  // A unit normal (3 doubles) as the kernel's hemisphereNormals read it: 4 floats.
  static AofSamplePoint asKernelNormal(const double* n) {
    return {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]), 0.0f};
  }

  static void widen(const std::vector<AofCoverage>& result, std::vector<double>& coverage) {
    coverage.resize(4 * result.size());
    for (std::size_t i = 0; i < result.size(); ++i) {
      coverage[4 * i] = result[i].Omega;
      coverage[4 * i + 1] = result[i].upsilonX;
      coverage[4 * i + 2] = result[i].upsilonY;
      coverage[4 * i + 3] = result[i].upsilonZ;
    }
  }

  cl::Buffer uploadPoints(const std::vector<double>& points) {
    const std::size_t count = points.size() / 4;
    std::vector<AofSamplePoint> pointsF(count);
    for (std::size_t i = 0; i < count; ++i)
      pointsF[i] = {static_cast<float>(points[4 * i]), static_cast<float>(points[4 * i + 1]),
                    static_cast<float>(points[4 * i + 2]), static_cast<float>(points[4 * i + 3])};
    return upload(runtime().context, pointsF);
  }

  // Runs the coverage kernel over `count` points in launches of at most pointsPerLaunch_;
  // returns the coverage buffer (AofCoverage per point), complete. With hemisphereNormals (4
  // floats per point), only the hemisphere around each point's normal.
  cl::Buffer runCoverage(const cl::Buffer& pointBuffer, const std::vector<std::uint8_t>& levels, std::size_t count,
                         bool outsideHull, const PointsDone& pointsDone,
                         const cl::Buffer* hemisphereNormals = nullptr, const SelfPass* selfPass = nullptr) {
    for (const std::uint8_t level : levels) AOF_CHECK(level < levelCount_);
    std::vector<std::uint8_t> pointLevels(levels);
    pointLevels.resize(count, 0);
    cl::Buffer levelBuffer = upload(runtime().context, pointLevels);
    cl::Buffer coverageBuffer(runtime().context, CL_MEM_READ_WRITE,
                              std::max<std::size_t>(count, 1) * sizeof(AofCoverage));
    coverageKernel_.setArg(0, clusters_);
    coverageKernel_.setArg(1, soup_);
    coverageKernel_.setArg(2, levels_);
    coverageKernel_.setArg(3, levelBuffer);
    coverageKernel_.setArg(4, static_cast<cl_uint>(outsideHull ? 1 : 0));
    coverageKernel_.setArg(5, pointBuffer);
    coverageKernel_.setArg(6, static_cast<cl_uint>(count));
    coverageKernel_.setArg(7, rowPrefix_);
    coverageKernel_.setArg(8, coverageFaceSize_);
    coverageKernel_.setArg(9, coverageBuffer);
    std::vector<cl_uint> statistics(AOF_STAT_COUNT * AOF_STAT_LEVELS, 0);
    cl::Buffer statisticsBuffer = upload(runtime().context, statistics, CL_MEM_READ_WRITE);
    coverageKernel_.setArg(10, statisticsBuffer);
    coverageKernel_.setArg(11, hemisphereNormals ? *hemisphereNormals : pointBuffer);  // unread without
    coverageKernel_.setArg(12, static_cast<cl_uint>(hemisphereNormals ? 1 : 0));
    coverageKernel_.setArg(13, groups_);
    // Without a self-occlusion pass the cell arguments are unread.
    coverageKernel_.setArg(14, selfPass ? *selfPass->cells : groups_);
    coverageKernel_.setArg(15, selfPass ? *selfPass->pointCells : levelBuffer);
    coverageKernel_.setArg(16, selfPass ? *selfPass->masks : coverageBuffer);
    coverageKernel_.setArg(17, static_cast<cl_uint>(selfPass ? selfPass->farPass : AOF_PASS_WHOLE));
    for (std::size_t offset = 0; offset < count;) {
      const std::size_t launch = std::min(pointsPerLaunch_, count - offset);
      try {
        if (launch > faultInjectionLaunchLimit()) throw cl::Error(CL_OUT_OF_RESOURCES, "injected (tests)");
        // Work-item layout: one work-item per point; work-group layout: one group per point.
        if (runtime().pointPerWorkItem)
          runtime().queue.enqueueNDRangeKernel(coverageKernel_, cl::NDRange(offset),
                                               cl::NDRange(roundUp(launch, AOF_LOCAL_SIZE)),
                                               cl::NDRange(AOF_LOCAL_SIZE));
        else
          runtime().queue.enqueueNDRangeKernel(coverageKernel_, cl::NDRange(offset * AOF_LOCAL_SIZE),
                                               cl::NDRange(launch * AOF_LOCAL_SIZE), cl::NDRange(AOF_LOCAL_SIZE));
        runtime().queue.finish();
      } catch (const cl::Error& error) {
        // A launch too large for the device (resources, or a GPU watchdog reported as out of
        // resources): retry this part in smaller launches, down to one work-group.
        const bool resources = error.err() == CL_OUT_OF_RESOURCES || error.err() == CL_OUT_OF_HOST_MEMORY ||
                               error.err() == CL_MEM_OBJECT_ALLOCATION_FAILURE;
        if (!resources || pointsPerLaunch_ <= AOF_LOCAL_SIZE) throw;
        pointsPerLaunch_ = std::max<std::size_t>(pointsPerLaunch_ / 4, AOF_LOCAL_SIZE);
        logWarning(runtime().deviceName + ": " + openClErrorName(error.err()) + " on a launch of " +
                   std::to_string(launch) + " sample points; retrying in launches of " +
                   std::to_string(pointsPerLaunch_));
        continue;
      }
      offset += launch;
      if (pointsDone) pointsDone(launch);
    }
    if (runtime().coverageStatistics) logStatistics(statisticsBuffer, statistics);
    return coverageBuffer;
  }

  // A statistics build's counters, per level, one line each, per sample point.
  void logStatistics(const cl::Buffer& buffer, std::vector<cl_uint>& statistics) {
    runtime().queue.enqueueReadBuffer(buffer, CL_TRUE, 0, statistics.size() * sizeof(cl_uint), statistics.data());
    for (std::size_t level = 0; level < levelCount_; ++level) {
      const cl_uint* c = &statistics[AOF_STAT_COUNT * level];
      if (c[AOF_STAT_POINTS] == 0) continue;
      const double n = c[AOF_STAT_POINTS];
      char line[400];
      std::snprintf(line, sizeof line,
                    "coverage statistics, level %zu, %u points, per point: clusters %.1f, kept %.1f, triangles %.1f, "
                    "spanning %.1f, covered %.1f, rasterised %.1f, rows %.1f, blocks with one- or two-row boxes %.1f, "
                    "such boxes rasterised %.1f, blocks %.1f, facing away %.1f",
                    level, c[AOF_STAT_POINTS], c[AOF_STAT_CLUSTERS] / n, c[AOF_STAT_CLUSTERS_KEPT] / n,
                    c[AOF_STAT_TRIANGLES] / n, c[AOF_STAT_SPANNING] / n, c[AOF_STAT_COVERED] / n,
                    c[AOF_STAT_RASTERISED] / n, c[AOF_STAT_ROWS] / n, c[AOF_STAT_LOW_BLOCKS] / n,
                    c[AOF_STAT_LOW_RASTERISED] / n, c[AOF_STAT_BLOCKS] / n, c[AOF_STAT_BLOCKS_AWAY] / n);
      logInfo(line);
    }
  }

  void runFit(const FitProblem& problem, const cl::Buffer& pointBuffer, const cl::Buffer& coverageBuffer,
              std::vector<TexelModel>& models) {
    const std::size_t taskCount = problem.tasks.size();
    std::vector<AofFitTask> tasks(taskCount);
    for (std::size_t i = 0; i < taskCount; ++i) {
      const auto& t = problem.tasks[i];
      tasks[i] = {t.neighbourBegin, t.neighbourEnd, static_cast<float>(t.rMin), static_cast<float>(t.rMax),
                  static_cast<float>(t.r0)};
    }
    const std::vector<float> weights(problem.fineWeight.begin(), problem.fineWeight.end());
    std::vector<AofTexelFit> fits(taskCount);
    cl::Buffer taskBuffer = upload(runtime().context, tasks);
    cl::Buffer indexBuffer = upload(runtime().context, problem.fineIndex);
    cl::Buffer weightBuffer = upload(runtime().context, weights);
    cl::Buffer fitBuffer(runtime().context, CL_MEM_WRITE_ONLY,
                         std::max<std::size_t>(taskCount, 1) * sizeof(AofTexelFit));
    fitKernel_.setArg(0, taskBuffer);
    fitKernel_.setArg(1, static_cast<cl_uint>(taskCount));
    fitKernel_.setArg(2, indexBuffer);
    fitKernel_.setArg(3, weightBuffer);
    fitKernel_.setArg(4, static_cast<cl_uint>(problem.radialCount));
    fitKernel_.setArg(5, pointBuffer);
    fitKernel_.setArg(6, coverageBuffer);
    fitKernel_.setArg(7, fitBuffer);
    fitKernel_.setArg(8, static_cast<cl_uint>(problem.extendedModel ? (problem.secondDrift ? 2u : 1u) : 0u));
    runtime().queue.enqueueNDRangeKernel(fitKernel_, cl::NullRange, cl::NDRange(roundUp(taskCount, AOF_LOCAL_SIZE)),
                                         cl::NDRange(AOF_LOCAL_SIZE));
    runtime().queue.enqueueReadBuffer(fitBuffer, CL_TRUE, 0, taskCount * sizeof(AofTexelFit), fits.data());
    models.resize(taskCount);
    for (std::size_t i = 0; i < taskCount; ++i) {
      const auto& f = fits[i];
      models[i].a = f.a;
      models[i].b = f.b;
      models[i].c = f.c;
      models[i].C0[0] = f.C0x;
      models[i].C0[1] = f.C0y;
      models[i].C0[2] = f.C0z;
      models[i].C1[0] = f.C1x;
      models[i].C1[1] = f.C1y;
      models[i].C1[2] = f.C1z;
      models[i].d = f.d;
      models[i].e = f.e;
      models[i].C2[0] = f.C2x;
      models[i].C2[1] = f.C2y;
      models[i].C2[2] = f.C2z;
      models[i].omegaRms = f.omegaRms;
      models[i].flags = f.flags;
    }
  }

  OpenClRuntime& runtime() const {
    if (!runtime_) {
      OpenClRuntime* runtime = pending_.get();
      try {
        coverageKernel_ = cl::Kernel(runtime->program, "aofRenderCoverage");
        fitKernel_ = cl::Kernel(runtime->program, "aofFitTexels");
      } catch (const cl::Error& error) {
        rethrowOpenCl(error, runtime->deviceName);
      }
      runtime_ = runtime;
    }
    return *runtime_;
  }

  std::shared_future<OpenClRuntime*> pending_;
  mutable OpenClRuntime* runtime_ = nullptr;
  mutable cl::Kernel coverageKernel_, fitKernel_;
  cl::Buffer clusters_, soup_, levels_, rowPrefix_, groups_;
  std::size_t levelCount_ = 0;
  cl_uint coverageFaceSize_ = 0;
  std::size_t pointsPerLaunch_ = kPointsPerLaunch;
};

}  // namespace

std::unique_ptr<BakeBackend> makeOpenClBackend(const std::string& deviceSpec) {
  return std::make_unique<OpenClBackend>(deviceSpec);
}

}  // namespace aof
