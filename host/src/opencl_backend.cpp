// The bake's OpenCL backend: coverage (kernels/coverage.cl) and fit (kernels/fit.cl).
#include "occluder_clusters.h"
#include "opencl.h"

#include <aof/bake.h>
#include <aof/error.h>
#include <aof/kernel_math.h>
#include <aof/log.h>
#include <aof/opencl_device.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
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
cl::Buffer upload(cl::Context& context, const std::vector<T>& data) {
  return cl::Buffer(context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, std::max<std::size_t>(data.size(), 1) * sizeof(T),
                    const_cast<T*>(data.data()));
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
  explicit OpenClBackend(const std::string& spec) : runtime_(openClRuntime(spec)) {
    try {
      coverageKernel_ = cl::Kernel(runtime_.program, "aofRenderCoverage");
      fitKernel_ = cl::Kernel(runtime_.program, "aofFitTexels");
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime_.deviceName);
    }
  }

  std::string deviceName() const override { return runtime_.deviceName; }

  void setOccluder(const OccluderGeometry& occluder, const CubeTexelTable& table) override {
    const OccluderClusters clusters = buildOccluderClusters(occluder);
    closedSurface_ = occluder.closedSurface;
    const std::vector<AofRowPrefix> rowPrefix = makeRowPrefix(table);
    clusterCount_ = static_cast<cl_uint>(clusters.clusters.size());
    coverageFaceSize_ = table.faceSize;
    try {
      clusters_ = upload(runtime_.context, clusters.clusters);
      clusterVertices_ = upload(runtime_.context, clusters.vertices);
      clusterTriangles_ = upload(runtime_.context, clusters.triangles);
      rowPrefix_ = upload(runtime_.context, rowPrefix);
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime_.deviceName);
    }
  }

  void computeCoverage(const std::vector<double>& points, std::vector<double>& coverage, bool outsideHull,
                       const std::function<void(std::uint64_t)>& pointsDone) override {
    const std::size_t count = points.size() / 4;
    std::vector<AofSamplePoint> pointsF(count);
    for (std::size_t i = 0; i < count; ++i) {
      pointsF[i] = {static_cast<float>(points[4 * i]), static_cast<float>(points[4 * i + 1]),
                    static_cast<float>(points[4 * i + 2]), static_cast<float>(points[4 * i + 3])};
    }
    std::vector<AofCoverage> result(count);
    try {
      cl::Buffer pointBuffer = upload(runtime_.context, pointsF);
      cl::Buffer coverageBuffer(runtime_.context, CL_MEM_WRITE_ONLY,
                                std::max<std::size_t>(count, 1) * sizeof(AofCoverage));
      coverageKernel_.setArg(0, clusters_);
      coverageKernel_.setArg(1, clusterCount_);
      coverageKernel_.setArg(2, clusterVertices_);
      coverageKernel_.setArg(3, clusterTriangles_);
      coverageKernel_.setArg(4, static_cast<cl_int>(closedSurface_ && outsideHull ? -1 : 0));
      coverageKernel_.setArg(5, pointBuffer);
      coverageKernel_.setArg(6, static_cast<cl_uint>(count));
      coverageKernel_.setArg(7, rowPrefix_);
      coverageKernel_.setArg(8, coverageFaceSize_);
      coverageKernel_.setArg(9, coverageBuffer);
      for (std::size_t offset = 0; offset < count;) {
        const std::size_t launch = std::min(pointsPerLaunch_, count - offset);
        try {
          if (launch > faultInjectionLaunchLimit()) throw cl::Error(CL_OUT_OF_RESOURCES, "injected (tests)");
          // Work-item layout: one work-item per point; work-group layout: one group per point.
          if (runtime_.pointPerWorkItem)
            runtime_.queue.enqueueNDRangeKernel(coverageKernel_, cl::NDRange(offset),
                                                cl::NDRange(roundUp(launch, AOF_LOCAL_SIZE)),
                                                cl::NDRange(AOF_LOCAL_SIZE));
          else
            runtime_.queue.enqueueNDRangeKernel(coverageKernel_, cl::NDRange(offset * AOF_LOCAL_SIZE),
                                                cl::NDRange(launch * AOF_LOCAL_SIZE), cl::NDRange(AOF_LOCAL_SIZE));
          runtime_.queue.finish();
        } catch (const cl::Error& error) {
          // A launch too large for the device (resources, or a GPU watchdog reported as
          // out of resources): retry this part in smaller launches, down to one work-group.
          const bool resources = error.err() == CL_OUT_OF_RESOURCES || error.err() == CL_OUT_OF_HOST_MEMORY ||
                                 error.err() == CL_MEM_OBJECT_ALLOCATION_FAILURE;
          if (!resources || pointsPerLaunch_ <= AOF_LOCAL_SIZE) throw;
          pointsPerLaunch_ = std::max<std::size_t>(pointsPerLaunch_ / 4, AOF_LOCAL_SIZE);
          logWarning(runtime_.deviceName + ": " + openClErrorName(error.err()) + " on a launch of " +
                     std::to_string(launch) + " sample points; retrying in launches of " +
                     std::to_string(pointsPerLaunch_));
          continue;
        }
        offset += launch;
        if (pointsDone) pointsDone(launch);
      }
      runtime_.queue.enqueueReadBuffer(coverageBuffer, CL_TRUE, 0, count * sizeof(AofCoverage), result.data());
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime_.deviceName);
    }
    coverage.resize(4 * count);
    for (std::size_t i = 0; i < count; ++i) {
      coverage[4 * i] = result[i].Omega;
      coverage[4 * i + 1] = result[i].upsilonX;
      coverage[4 * i + 2] = result[i].upsilonY;
      coverage[4 * i + 3] = result[i].upsilonZ;
    }
  }

  void fitTexels(const FitProblem& problem, std::vector<TexelModel>& models) override {
    const std::size_t taskCount = problem.tasks.size();
    std::vector<AofFitTask> tasks(taskCount);
    for (std::size_t i = 0; i < taskCount; ++i) {
      const auto& t = problem.tasks[i];
      tasks[i] = {t.neighbourBegin, t.neighbourEnd, static_cast<float>(t.rMin), static_cast<float>(t.rMax)};
    }
    const std::vector<float> weights(problem.fineWeight.begin(), problem.fineWeight.end());
    const std::vector<float> points(problem.points->begin(), problem.points->end());
    const std::vector<float> coverage(problem.coverage->begin(), problem.coverage->end());
    std::vector<AofTexelFit> fits(taskCount);
    try {
      cl::Buffer taskBuffer = upload(runtime_.context, tasks);
      cl::Buffer indexBuffer = upload(runtime_.context, problem.fineIndex);
      cl::Buffer weightBuffer = upload(runtime_.context, weights);
      cl::Buffer pointBuffer = upload(runtime_.context, points);
      cl::Buffer coverageBuffer = upload(runtime_.context, coverage);
      cl::Buffer fitBuffer(runtime_.context, CL_MEM_WRITE_ONLY,
                           std::max<std::size_t>(taskCount, 1) * sizeof(AofTexelFit));
      fitKernel_.setArg(0, taskBuffer);
      fitKernel_.setArg(1, static_cast<cl_uint>(taskCount));
      fitKernel_.setArg(2, indexBuffer);
      fitKernel_.setArg(3, weightBuffer);
      fitKernel_.setArg(4, static_cast<cl_uint>(problem.radialCount));
      fitKernel_.setArg(5, pointBuffer);
      fitKernel_.setArg(6, coverageBuffer);
      fitKernel_.setArg(7, fitBuffer);
      runtime_.queue.enqueueNDRangeKernel(fitKernel_, cl::NullRange, cl::NDRange(roundUp(taskCount, AOF_LOCAL_SIZE)),
                                          cl::NDRange(AOF_LOCAL_SIZE));
      runtime_.queue.enqueueReadBuffer(fitBuffer, CL_TRUE, 0, taskCount * sizeof(AofTexelFit), fits.data());
    } catch (const cl::Error& error) {
      rethrowOpenCl(error, runtime_.deviceName);
    }
    models.resize(taskCount);
    for (std::size_t i = 0; i < taskCount; ++i) {
      const auto& f = fits[i];
      models[i].a = f.a;
      models[i].b = f.b;
      models[i].c = f.c;
      models[i].C0[0] = f.C0x;
      models[i].C0[1] = f.C0y;
      models[i].C0[2] = f.C0z;
      models[i].omegaRms = f.omegaRms;
      models[i].flags = f.flags;
    }
  }

 private:
  OpenClRuntime& runtime_;
  cl::Kernel coverageKernel_, fitKernel_;
  cl::Buffer clusters_, clusterVertices_, clusterTriangles_, rowPrefix_;
  cl_uint clusterCount_ = 0, coverageFaceSize_ = 0;
  std::size_t pointsPerLaunch_ = kPointsPerLaunch;
  bool closedSurface_ = false;
};

}  // namespace

std::unique_ptr<BakeBackend> makeOpenClBackend(const std::string& deviceSpec) {
  return std::make_unique<OpenClBackend>(deviceSpec);
}

}  // namespace aof
