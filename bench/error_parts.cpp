// Where a field's error comes from, by distance beyond the convex hull: at each receiver of a
// generated set whose ray-traced A is at least 0.02, the field's error and what each half of
// the radial model alone does to the cap model with exact inputs:
//   Omega part: Acap(field Omega, n . exact Upsilon) - Acap(exact Omega, n . exact Upsilon)
//   direction part: Acap(exact Omega, n . field Upsilon) - Acap(exact Omega, n . exact Upsilon)
//   (field Upsilon = normalize(C0 + C1 g(r) - r w), aofCentreDrift in aof_runtime.h)
// Means per bin of r - r0 (bounding radii), and each part's mean absolute value (signed parts
// of opposite sign cancel in the field's error: the bake's four-term Omega errs high on contact
// sets where the direction model errs low). Usage:
//   error_parts MESH FIELD [SET=contact] [COUNT=1000] [RAYS=4096] [SEED=1]
#include <aof/error.h>
#include <aof/accuracy.h>
#include <aof/field_evaluator.h>
#include <aof/field_io.h>
#include <aof/ground_truth.h>
#include "bench_main.h"
#include "util/kernel_math.h"
#include <aof/mesh.h>
#include "util/parallel.h"
#include <aof/receiver_sets.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <glm/geometric.hpp>

namespace {

constexpr std::array<double, 7> kBinEdges = {-1e9, 0.005, 0.02, 0.05, 0.1, 0.3, 1e9};
constexpr std::size_t kBins = kBinEdges.size() - 1;

struct Parts {
  double distance = 0, reference = 0, field = 0, omegaPart = 0, directionPart = 0, capModel = 0;
  bool near = false;
};

int run(int argc, char** argv) {
  using namespace aof;
  if (argc < 3) {
    std::fprintf(stderr, "usage: error_parts MESH FIELD [SET=contact] [COUNT=1000] [RAYS=4096] [SEED=1]\n");
    return 1;
  }
  const Mesh mesh = loadMesh(argv[1]);
  const Field field = readField(argv[2]);
  if (field.meshHash != meshHash(mesh)) fail(ErrorKind::Input, argv[2], ": baked from another mesh than ", argv[1]);
  const ReceiverSet set = parseReceiverSet(argc > 3 ? argv[3] : "contact");
  const std::size_t count = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 1000;
  const int rays = argc > 5 ? std::atoi(argv[5]) : 4096;
  const std::uint64_t seed = argc > 6 ? std::strtoull(argv[6], nullptr, 10) : 1;
  const FieldEvaluator evaluator(field);
  const RayTracedOccluder occluder(mesh);
  const auto receivers = makeReceiverSet(mesh, set, count, seed);
  std::vector<Parts> parts(receivers.size());
  parallelFor(receivers.size(), [&](std::size_t i) {
    const glm::dvec3 position = receivers[i].position, normal = receivers[i].normal;
    const glm::dvec3 x = (position - field.centre) / field.boundingRadius;
    const double r = glm::length(x);
    const auto values = evaluator.sample(glm::vec3(x / r));
    const double r0 = values[3], rc = std::max(r, r0);
    const double Omega = mathd::aofModelOmega(values[0], values[1], values[2], values[10], values[11], rc, r0,
                                              field.omegaNearScale);
    const glm::dvec3 towardsCentre = glm::dvec3(values[4], values[5], values[6]) +
                                     mathd::aofCentreDrift(rc, r0, field.centreDriftScale) * glm::dvec3(values[7], values[8], values[9]) +
                                     mathd::aofCentreDrift(rc, r0, AOF_CENTRE_DRIFT_FAR_SCALE) * glm::dvec3(values[12], values[13], values[14]) -
                                     rc * (x / r);
    const double modelCosine = glm::dot(normal, glm::normalize(towardsCentre));
    const SolidAngle exact = occluder.solidAngle(position, 4 * rays, receiverSeed(1, i) ^ 0x5851F42D4C957F2Dull);
    const double exactCosine = glm::dot(normal, exact.Upsilon);
    Parts& p = parts[i];
    p.distance = r - r0;
    p.reference = occluder.ambientOcclusion(position, normal, rays, receiverSeed(1, i));
    p.near = p.reference >= 0.02;
    p.capModel = mathd::aofAcap(exact.Omega, exactCosine);
    p.field = evaluator.occlusion(position, normal);
    p.omegaPart = mathd::aofAcap(Omega, exactCosine) - p.capModel;
    p.directionPart = mathd::aofAcap(exact.Omega, modelCosine) - p.capModel;
  });
  std::printf("%s with %s, %zu %s receivers, %d rays; receivers with ray-traced A >= 0.02, by r - r0:\n", argv[1],
              argv[2], receivers.size(), argc > 3 ? argv[3] : "contact", rays);
  std::printf("%-16s %6s %8s %9s %9s %9s %11s %11s %9s %9s\n", "r - r0", "points", "mean A", "cap MAE", "field MAE",
              "field bias", "Omega part", "dir. part", "|Omega|", "|dir.|");
  auto row = [&](const char* label, double low, double high) {
    double n = 0, reference = 0, capError = 0, fieldError = 0, bias = 0, omegaPart = 0, directionPart = 0;
    double omegaSize = 0, directionSize = 0;
    for (const Parts& p : parts) {
      if (!p.near || p.distance <= low || p.distance > high) continue;
      ++n;
      reference += p.reference;
      capError += std::fabs(p.capModel - p.reference);
      fieldError += std::fabs(p.field - p.reference);
      bias += p.field - p.reference;
      omegaPart += p.omegaPart;
      directionPart += p.directionPart;
      omegaSize += std::fabs(p.omegaPart);
      directionSize += std::fabs(p.directionPart);
    }
    if (n == 0) return;
    std::printf("%-16s %6.0f %8.3f %9.4f %9.4f %+9.4f %+11.4f %+11.4f %9.4f %9.4f\n", label, n, reference / n,
                capError / n, fieldError / n, bias / n, omegaPart / n, directionPart / n, omegaSize / n,
                directionSize / n);
  };
  for (std::size_t b = 0; b < kBins; ++b) {
    char label[32];
    std::snprintf(label, sizeof label, "%s..%s", b == 0 ? "" : std::to_string(kBinEdges[b]).substr(0, 5).c_str(),
                  b + 1 == kBins ? "" : std::to_string(kBinEdges[b + 1]).substr(0, 5).c_str());
    row(label, kBinEdges[b], kBinEdges[b + 1]);
  }
  row("all", -1e9, 1e9);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return benchMain("error_parts", run, argc, argv); }
