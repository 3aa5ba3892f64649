// Microbenchmarks of the bake's kernels on their own (Google Benchmark), on the OpenCL device
// that AOF_DEVICE selects (printed in the context):
//  - Coverage: depth-cube rendering and reduction per sample point, against the occluder's
//    triangle count (tori of 256 .. 69696 triangles) and the depth-cube resolution.
//  - CoverageNearLargeFace: a point almost touching a box face: a few huge clipped triangles
//    and about half the cube's rows to reduce, the reduction-bound end.
//  - Fit: the per-texel fit (fit.cl) inside a bake, timed by the bake's own fit clock.
// Coverage reports cycles per (sample point, triangle) pair: the wall time per pair times the
// device's compute units and the CPU's nominal clock (/proc/cpuinfo), and the fraction of the
// machine's single-precision peak that the filter's arithmetic would be at that rate
// (kFilterFlopsPerPair, counted from coverage.cl: a pair that the vector filter rejects).
//   build/bench/kernel_bench [--benchmark_filter=...]
#include <aof/bake.h>
#include <aof/cube_map.h>
#include <aof/field_frame.h>
#include <aof/mesh.h>
#include <aof/presets.h>

#include "bake/radial_samples.h"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

namespace {

// The vector filter's floating-point operations for one triangle (coverage.cl, the
// work-item layout): three corners less p (9), their faces and projections (3 x 12: abs,
// compares, selects, a division, two multiply-adds), det (14), the texel box (4 x 6: min/max,
// slack, clamp, truncation).
constexpr double kFilterFlopsPerPair = 83;

// Nominal clock of the first CPU (GHz), 0 when unknown.
double nominalGhz() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("cpu MHz", 0) == 0) return std::atof(line.substr(line.find(':') + 1).c_str()) / 1000.0;
  return 0.0;
}

// Single-precision flops per cycle per core: two FMA pipes at the widest vector width.
double peakFlopsPerCycle() {
  if (__builtin_cpu_supports("avx512f")) return 2 * 2 * 16;
  if (__builtin_cpu_supports("avx2")) return 2 * 2 * 8;
  return 2 * 4;
}

unsigned computeUnits() { return std::max(1u, std::thread::hardware_concurrency()); }

aof::BakeBackend& backend() {
  static std::unique_ptr<aof::BakeBackend> instance = aof::makeOpenClBackend("");
  return *instance;
}

// 4096 sample points as the default bake places them (radialSampleRadii): random directions,
// each at one of the default preset's radial samples in turn.
std::vector<double> samplePoints(const aof::FieldFrame& frame) {
  const aof::BakeSettings settings = aof::bakePreset("default");
  std::mt19937 random(7);
  std::normal_distribution<double> gaussian;
  std::vector<double> points, radii(settings.sampling.radialSamples);
  for (std::size_t i = 0; i < 4096; ++i) {
    const glm::dvec3 w = glm::normalize(glm::dvec3(gaussian(random), gaussian(random), gaussian(random)));
    aof::radialSampleRadii(frame.r0(w), settings, radii.data());
    const double r = radii[i % radii.size()];
    const glm::dvec3 x = r * w;
    points.insert(points.end(), {x.x, x.y, x.z, r});
  }
  return points;
}

void coverageBenchmark(benchmark::State& state, const std::string& meshSource) {
  const auto cubeSize = static_cast<std::uint32_t>(state.range(1));
  const aof::Mesh mesh = aof::loadMesh(meshSource);
  const aof::FieldFrame frame = aof::computeFieldFrame(mesh);
  const std::vector<double> points = samplePoints(frame);
  backend().setOccluder(aof::fieldOccluder(mesh, frame), aof::makeCubeTexelTable(cubeSize));
  std::vector<double> coverage;
  backend().computeCoverage(points, coverage, true, {});  // warm-up: the work-group function
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    backend().computeCoverage(points, coverage, true, {});
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(coverage.data());
  }
  const double pairs = static_cast<double>(points.size() / 4) * mesh.triangles.size();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points.size() / 4));
  // Per pair: seconds x units x Hz = cycles; the filter's flops over cycles x peak = fraction.
  const double cyclesPerPair = seconds / state.iterations() / pairs * computeUnits() * nominalGhz() * 1e9;
  state.counters["cycles_per_pair"] = cyclesPerPair;
  state.counters["filter_peak_fraction"] = kFilterFlopsPerPair / (cyclesPerPair * peakFlopsPerCycle());
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["s_per_point"] = benchmark::Counter(static_cast<double>(points.size() / 4),
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
  state.counters["s_per_point_triangle"] =
      benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// range(0): torus segments (segments^2 triangles); range(1): depth-cube face size.
void Coverage(benchmark::State& state) {
  coverageBenchmark(state, "builtin:torus:segments=" + std::to_string(state.range(0)));
}
BENCHMARK(Coverage)
    ->ArgsProduct({{16, 32, 64, 128, 264}, {24}})
    ->ArgsProduct({{32}, {16, 24, 32, 48, 64}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void CoverageNearLargeFace(benchmark::State& state) {
  const auto cubeSize = static_cast<std::uint32_t>(state.range(0));
  const aof::Mesh mesh = aof::loadMesh("builtin:box");
  const aof::FieldFrame frame = aof::computeFieldFrame(mesh);
  backend().setOccluder(aof::fieldOccluder(mesh, frame), aof::makeCubeTexelTable(cubeSize));
  std::vector<double> points;
  for (int i = 0; i < 4096; ++i) {
    const glm::dvec3 w = glm::normalize(glm::dvec3(1.0, 0.3 * std::sin(i * 0.37), 0.3 * std::cos(i * 0.53)));
    const double r = frame.r0(w) + 0.001;
    points.insert(points.end(), {r * w.x, r * w.y, r * w.z, r});
  }
  std::vector<double> coverage;
  for (auto _ : state) {
    backend().computeCoverage(points, coverage, true, {});
    benchmark::DoNotOptimize(coverage.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points.size() / 4));
}
BENCHMARK(CoverageNearLargeFace)->Arg(16)->Arg(24)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->UseRealTime();

// range(0): stored face size; supersampling 1, 6 radial samples (the default preset).
void Fit(benchmark::State& state) {
  const aof::Mesh mesh = aof::loadMesh("builtin:box");
  aof::BakeSettings settings;
  settings.faceSize = static_cast<std::uint32_t>(state.range(0));
  settings.sampling.coverageFaceSize = 8;  // cheap coverage: the fit is what is timed
  for (auto _ : state) {
    aof::BakeStats stats;
    aof::bakeField(mesh, settings, backend(), &stats);
    state.SetIterationTime(stats.fitSeconds);
  }
  const double texels = 6.0 * settings.faceSize * settings.faceSize;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * texels));
  state.counters["s_per_texel"] =
      benchmark::Counter(texels, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(Fit)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond)->UseManualTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("opencl_device", backend().deviceName());
  benchmark::AddCustomContext("nominal_ghz", std::to_string(nominalGhz()));
  benchmark::AddCustomContext("compute_units", std::to_string(computeUnits()));
  benchmark::AddCustomContext("peak_sp_flops_per_cycle_per_core", std::to_string(peakFlopsPerCycle()));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
