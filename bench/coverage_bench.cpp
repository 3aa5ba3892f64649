// Coverage of a bake's sample points: the OpenCL kernel on the occluder the bake bakes (its
// levels of detail by distance) against the Embree packet peer on the full mesh (and on the
// same levels), all in this process,
// one after the other, with medians of repeated runs (issue 12). The sample points are the
// bake's own (bakeSamplePoints), at the settings given; the default is the `default` preset.
//   build/bench/coverage_bench [--reps N] [--depth-cube N] [--face-size N] [--radial-samples N]
//                              [--simplify N] [--reference] [--kernel-only] MESH...
// Prints one line per mesh and sampler, and the ratios, and checks that the kernel and the
// peer agree on the same occluder (points whose Omega differs by more than 1e-4 sr).
#include <aof/bake.h>
#include <aof/cube_map.h>
#include <aof/error.h>
#include <aof/field_frame.h>
#include <aof/mesh.h>
#include "bake/radial_samples.h"
#include "mesh/simplify.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double median = 0, low = 0, high = 0;
};

Timing timeRuns(int reps, const std::function<void()>& run) {
  run();  // warm-up: kernel variants, caches, thread start-up
  std::vector<double> seconds;
  for (int i = 0; i < reps; ++i) {
    const auto start = Clock::now();
    run();
    seconds.push_back(std::chrono::duration<double>(Clock::now() - start).count());
  }
  std::sort(seconds.begin(), seconds.end());
  return {seconds[seconds.size() / 2], seconds.front(), seconds.back()};
}

struct Row {
  std::string sampler;
  std::size_t triangles;
  Timing coverage;
  double setupSeconds;
};

// Coverage of `points` on `levels` (each point on the level pointLevels says; all on level 0
// when empty), after a warm-up.
Row measure(const std::string& name, aof::BakeBackend& backend, const std::vector<aof::OccluderGeometry>& levels,
            const std::vector<std::uint8_t>& pointLevels, const aof::CubeTexelTable& table,
            const std::vector<double>& points, int reps, std::vector<double>& coverage) {
  const auto start = Clock::now();
  backend.setOccluderLevels(levels, table);
  const double setup = std::chrono::duration<double>(Clock::now() - start).count();
  const Timing timing = timeRuns(reps, [&] { backend.computeCoverage(points, pointLevels, coverage, true, {}); });
  return {name, levels[0].triangles.size(), timing, setup};
}

std::size_t disagreements(const std::vector<double>& a, const std::vector<double>& b) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < a.size(); i += 4) count += std::fabs(a[i] - b[i]) > 1e-4;
  return count;
}

}  // namespace

int main(int argc, char** argv) {
  aof::BakeSettings settings;
  int reps = 7;
  bool reference = false, kernelOnly = false;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> unsigned {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "coverage_bench: %s needs a value\n", arg.c_str());
        std::exit(1);
      }
      return static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    };
    if (arg == "--reps")
      reps = std::max(1u, value());
    else if (arg == "--depth-cube")
      settings.sampling.coverageFaceSize = value();
    else if (arg == "--face-size")
      settings.faceSize = value();
    else if (arg == "--radial-samples")
      settings.sampling.radialSamples = value();
    else if (arg == "--simplify")
      settings.sampling.simplifyTriangles = value();
    else if (arg == "--reference")
      reference = true;
    else if (arg == "--kernel-only")
      kernelOnly = true;
    else
      meshes.push_back(arg);
  }
  if (meshes.empty()) {
    std::fprintf(stderr,
                 "usage: coverage_bench [--reps N] [--depth-cube N] [--face-size N] [--radial-samples N] "
                 "[--simplify N] [--reference] [--kernel-only] MESH...\n");
    return 1;
  }
  try {
    settings.validate();
    auto opencl = aof::makeOpenClBackend("");
    auto embree16 = aof::makeEmbreeBackend(16), embree8 = aof::makeEmbreeBackend(8);
    std::printf("OpenCL device: %s\n", opencl->deviceName().c_str());
    std::printf("settings: face %u, radial samples %u, depth cube %u, simplify %u; %d timed runs after a warm-up\n",
                settings.faceSize, settings.sampling.radialSamples, settings.sampling.coverageFaceSize,
                settings.sampling.simplifyTriangles, reps);
    std::printf("%-22s %-34s %9s %10s %10s %10s %9s %10s\n", "mesh", "sampler", "triangles", "median s", "min s",
                "max s", "setup s", "Mtexels/s");
    for (const std::string& path : meshes) {
      const aof::Mesh mesh = aof::loadMesh(path);
      const aof::FieldFrame frame = aof::computeFieldFrame(mesh);
      const std::vector<double> points = aof::bakeSamplePoints(frame, settings);
      const aof::CubeTexelTable table = aof::makeCubeTexelTable(settings.sampling.coverageFaceSize);
      // The bake's occluder levels and the level each sample point sees, as bakeField does it.
      const std::vector<aof::OccluderGeometry> levels = aof::bakeOccluderLevels(mesh, frame, settings);
      std::vector<std::uint8_t> pointLevels;
      for (std::size_t i = 0; i < points.size(); i += 4) {
        const glm::dvec3 x(points[i], points[i + 1], points[i + 2]);
        pointLevels.push_back(aof::levelForDistance(levels, points[i + 3] - frame.r0(glm::normalize(x))));
      }
      const std::vector<aof::OccluderGeometry> full = {aof::fieldOccluder(mesh, frame)};
      std::vector<double> kernelCoverage, peerCoverage, fullCoverage, scratch;
      std::vector<Row> rows;
      rows.push_back(
          measure("opencl, the bake's levels", *opencl, levels, pointLevels, table, points, reps, kernelCoverage));
      const std::string name = path.substr(path.find_last_of('/') + 1);
      if (kernelOnly) {  // for profiling the kernel alone
        std::printf("%-22s opencl %.4f s median, %.4f min\n", name.c_str(), rows[0].coverage.median,
                    rows[0].coverage.low);
        continue;
      }
      rows.push_back(
          measure("embree 16-ray packets, full mesh", *embree16, full, {}, table, points, reps, fullCoverage));
      rows.push_back(measure("embree 8-ray packets, full mesh", *embree8, full, {}, table, points, reps, scratch));
      rows.push_back(measure("embree 16-ray, the bake's levels", *embree16, levels, pointLevels, table, points, reps,
                             peerCoverage));
      if (reference) {
        auto referenceBackend = aof::makeReferenceBackend();
        rows.push_back(measure("reference (double), the levels", *referenceBackend, levels, pointLevels, table, points,
                               1, scratch));
      }
      const double texels = static_cast<double>(points.size() / 4) * aof::cubeTexelCount(table.faceSize);
      for (const Row& row : rows)
        std::printf("%-22s %-34s %9zu %10.4f %10.4f %10.4f %9.4f %10.1f\n", name.c_str(), row.sampler.c_str(),
                    row.triangles, row.coverage.median, row.coverage.low, row.coverage.high, row.setupSeconds,
                    texels / row.coverage.median / 1e6);
      const double strongest = std::min(rows[1].coverage.median, rows[2].coverage.median);
      std::printf(
          "%-22s %zu sample points, %zu levels; strongest peer on the full mesh / OpenCL: %.2fx (16-ray "
          "%.2fx, 8-ray %.2fx); peer on the same levels / OpenCL: %.2fx; points where OpenCL and the peer "
          "on the same levels differ by > 1e-4 sr: %zu\n",
          name.c_str(), points.size() / 4, levels.size(), strongest / rows[0].coverage.median,
          rows[1].coverage.median / rows[0].coverage.median, rows[2].coverage.median / rows[0].coverage.median,
          rows[3].coverage.median / rows[0].coverage.median, disagreements(kernelCoverage, peerCoverage));
    }
  } catch (const aof::Error& error) {
    std::fprintf(stderr, "coverage_bench: %s\n", error.what());
    return 2;
  }
  return 0;
}
