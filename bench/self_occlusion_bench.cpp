// Self-occlusion (issue 18): per shading vertex, the OpenCL kernel against the Embree packet
// peer computing the same hemisphere coverage (every vertex on its own: Embree's rays gain
// little from a shared far field, docs/BAKE.md), both in this process (medians of repeated runs), against the kernel with every
// vertex on its own (--near-radius 0) and the field bake of the same mesh at the `default`
// preset, and the error against ray-traced ground truth (cosine-weighted rays from the same
// points, the full mesh) on a deterministic subset of the vertices.
//   build/bench/self_occlusion_bench [--reps N] [--depth-cube N] [--rays N] [--truth-vertices N]
//                                    [--near-radius R] [--cell-size S] [--no-peer] [--no-whole] MESH...
// One line per mesh: vertices, seconds (kernel, peer, field bake), ratios, and the kernel's
// error: MAE, 95th percentile, bias and mean true A over the subset (both sides of an open
// mesh), and MAE over vertices whose true A is at least 0.05; then the sides baked; then the
// kernel's whole passes' seconds (every vertex on its own), MAE and p95, the peer's MAE, the
// cells' vertices per cell, and the far passes' twins' triangles (0: the far field was not
// shared, too few vertices per cell).
#include <aof/bake.h>
#include <aof/error.h>
#include <aof/field_frame.h>
#include <aof/ground_truth.h>
#include <aof/mesh.h>
#include "util/parallel.h"
#include <aof/self_occlusion.h>
#include "bake/occluder_clusters.h"
#include "mesh/shading_vertices.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

double medianSeconds(int reps, const std::function<void()>& run) {
  run();  // warm-up
  std::vector<double> seconds;
  for (int i = 0; i < reps; ++i) {
    const auto start = Clock::now();
    run();
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  return median(seconds);
}

// The far passes' twins of the mesh's clusters (docs/BAKE.md), as bakeSelfOcclusion asks for
// them: their triangles.
std::size_t twinTriangles(const aof::Mesh& mesh, const aof::FieldFrame& frame, const aof::SelfOcclusionSettings& settings) {
  if (!(settings.nearRadius > 0.0)) return 0;
  aof::OccluderGeometry occluder = aof::fieldOccluder(mesh, frame);
  occluder.twinDeviation = aof::selfOcclusionTwinDeviation(settings);
  std::size_t triangles = 0;
  for (const AofCluster& twin : aof::buildOccluderClusters(occluder).twins) triangles += twin.triangleCount;
  return triangles;
}

}  // namespace

int main(int argc, char** argv) try {
  int reps = 5, rays = 4096, truthVertices = 2000;
  bool peer = true, whole = true;
  aof::SelfOcclusionSettings settings;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&] {
      if (i + 1 >= argc) aof::fail(aof::ErrorKind::Usage, arg, " needs a value");
      return std::atoi(argv[++i]);
    };
    if (arg == "--reps") reps = std::max(1, value());
    else if (arg == "--depth-cube") settings.coverageFaceSize = static_cast<std::uint32_t>(value());
    else if (arg == "--rays") rays = std::max(16, value());
    else if (arg == "--truth-vertices") truthVertices = std::max(0, value());
    else if (arg == "--no-peer") peer = false;
    else if (arg == "--no-whole") whole = false;
    else if (arg == "--near-radius" || arg == "--cell-size") {
      if (i + 1 >= argc) aof::fail(aof::ErrorKind::Usage, arg, " needs a value");
      (arg == "--near-radius" ? settings.nearRadius : settings.cellSize) = std::atof(argv[++i]);
    }
    else meshes.push_back(arg);
  }
  if (meshes.empty()) aof::fail(aof::ErrorKind::Usage, "usage: self_occlusion_bench [options] MESH...");
  auto opencl = aof::makeOpenClBackend("");
  auto embree = aof::makeEmbreeBackend(16);
  std::printf("# %s; peer %s; depth cube %u, offset %g bounding radii, near radius %g, cells %g (0: every vertex on "
              "its own); truth %d cosine rays\n",
              opencl->deviceName().c_str(), embree->deviceName().c_str(), settings.coverageFaceSize, settings.offset,
              settings.nearRadius, settings.cellSize, rays);
  std::printf("mesh\ttriangles\tshading vertices\tkernel s\tpeer s\tfield bake s\tpeer/kernel\tkernel/field\t"
              "MAE\tp95\tbias\tmean A\tMAE (A >= 0.05)\tvertices (A >= 0.05)\tsides\twhole s\twhole MAE\twhole p95\t"
              "peer MAE\tvertices per cell\ttwin triangles\n");
  for (const std::string& path : meshes) {
    const aof::Mesh mesh = aof::loadMesh(path);
    const aof::FieldFrame frame = aof::computeFieldFrame(mesh);
    aof::SelfOcclusion self;
    const double kernelSeconds =
        medianSeconds(reps, [&] { self = aof::bakeSelfOcclusion(mesh, frame, settings, *opencl); });
    double peerSeconds = 0.0;
    aof::SelfOcclusion peerSelf;
    if (peer) peerSeconds = medianSeconds(reps, [&] { peerSelf = aof::bakeSelfOcclusion(mesh, frame, settings, *embree); });
    aof::SelfOcclusionSettings wholeSettings = settings;
    wholeSettings.nearRadius = 0.0;
    aof::SelfOcclusion wholeSelf;
    const double wholeSeconds =
        whole ? medianSeconds(reps, [&] { wholeSelf = aof::bakeSelfOcclusion(mesh, frame, wholeSettings, *opencl); })
              : 0.0;
    const double fieldSeconds = medianSeconds(reps, [&] { aof::bakeField(mesh, aof::BakeSettings{}, *opencl); });
    // Ground truth on every k-th shading vertex.
    const aof::ShadingVertices vertices = aof::shadingVertices(mesh);
    const std::size_t count = vertices.positions.size();
    const std::size_t step = truthVertices > 0 ? std::max<std::size_t>(1, count / truthVertices) : count + 1;
    // Both sides where the bake made both (an open mesh): side 1 is the back, around -n.
    const std::size_t sides = self.backOcclusion.empty() ? 1 : 2;
    std::vector<std::size_t> chosen;
    for (std::size_t side = 0; side < sides; ++side)
      for (std::size_t v = 0; v < count; v += step) chosen.push_back(side * count + v);
    const aof::RayTracedOccluder truth(mesh);
    std::vector<double> trueA(chosen.size());
    aof::parallelFor(chosen.size(), [&](std::size_t k) {
      const std::size_t v = chosen[k] % count;
      const glm::dvec3 normal = chosen[k] < count ? vertices.normals[v] : -vertices.normals[v];
      const glm::dvec3 point = vertices.positions[v] + settings.offset * frame.boundingRadius * normal;
      trueA[k] = truth.ambientOcclusion(point, normal, rays, 1000003ull * chosen[k] + 17);
    });
    // MAE and p95 of another bake's values on the same vertices
    const auto maeAndP95 = [&](const aof::SelfOcclusion& other) {
      std::vector<double> e;
      double sum = 0.0;
      for (std::size_t k = 0; k < chosen.size(); ++k) {
        const std::size_t v = chosen[k] % count;
        e.push_back(std::fabs((chosen[k] < count ? other.occlusion[v] : other.backOcclusion[v]) - trueA[k]));
        sum += e.back();
      }
      std::sort(e.begin(), e.end());
      return std::pair<double, double>(e.empty() ? 0.0 : sum / e.size(),
                                       e.empty() ? 0.0 : e[std::min(e.size() - 1, e.size() * 95 / 100)]);
    };
    const auto wholeError = whole ? maeAndP95(wholeSelf) : std::pair<double, double>(0.0, 0.0);
    const double peerMae = peer ? maeAndP95(peerSelf).first : 0.0;
    std::vector<double> errors;
    double bias = 0, meanA = 0, nearSum = 0;
    std::size_t nearCount = 0;
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const std::size_t v = chosen[k] % count;
      const double error = (chosen[k] < count ? self.occlusion[v] : self.backOcclusion[v]) - trueA[k];
      errors.push_back(std::fabs(error));
      bias += error;
      meanA += trueA[k];
      if (trueA[k] >= 0.05) {
        nearSum += std::fabs(error);
        ++nearCount;
      }
    }
    double mae = 0;
    for (double e : errors) mae += e;
    const std::size_t n = std::max<std::size_t>(errors.size(), 1);
    std::sort(errors.begin(), errors.end());
    const double p95 = errors.empty() ? 0.0 : errors[std::min(errors.size() - 1, errors.size() * 95 / 100)];
    std::printf("%s\t%zu\t%zu\t%.3f\t%.3f\t%.3f\t%.2fx\t%.2fx\t%.4f\t%.4f\t%+.4f\t%.3f\t%.4f\t%zu\t%zu\t%.3f\t%.4f\t%.4f\t"
                "%.4f\t%.2f\t%zu\n",
                path.substr(path.find_last_of('/') + 1).c_str(), mesh.triangles.size(), count, kernelSeconds,
                peerSeconds, fieldSeconds, peer ? peerSeconds / kernelSeconds : 0.0, kernelSeconds / fieldSeconds,
                mae / n, p95, bias / n, meanA / n, nearCount ? nearSum / nearCount : 0.0, nearCount, sides,
                wholeSeconds, wholeError.first, wholeError.second, peerMae, self.verticesPerCell,
                self.sharedFarField ? twinTriangles(mesh, frame, settings) : std::size_t{0});
    std::fflush(stdout);
  }
  return 0;
} catch (const aof::Error& error) {
  std::fprintf(stderr, "self_occlusion_bench: %s\n", error.what());
  return 1;
}
