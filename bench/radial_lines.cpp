// The exact field along each receiver's radial line, for judging the radial model's form
// apart from everything else the bake does (angular resolution, filtering, depth-cube
// coverage): bench/radial_forms.py fits candidate forms of Omega~(r) and Upsilon~(r) to one
// line's samples and reports what each does to A at the receiver.
//
// For each receiver of a generated set whose ray-traced A is at least 0.02 and which lies
// outside the hull, one line: r0 r  nx ny nz  wx wy wz  A, then (r Omega Ux Uy Uz) at the
// bake's radial sample distances (the default preset's, or RADIAL of them) and last at the
// receiver itself; field frame (bounding radii), exact Omega and Upsilon from stratified rays.
// DISTANCES (comma-separated, bounding radii beyond the hull) replaces the bake's placement.
//   radial_lines MESH [SET=contact] [COUNT=300] [RADIAL=6] [RAYS=65536] [DISTANCES]
#include <aof/accuracy.h>
#include <aof/error.h>
#include <aof/field_frame.h>
#include <aof/ground_truth.h>
#include <aof/mesh.h>
#include <aof/receiver_sets.h>

#include "bench_main.h"
#include "bake/radial_samples.h"
#include "util/parallel.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

namespace {

int run(int argc, char** argv) {
  using namespace aof;
  if (argc < 2) {
    std::fprintf(stderr, "usage: radial_lines MESH [SET=contact] [COUNT=300] [RADIAL=6] [RAYS=65536] [DISTANCES]\n");
    return 1;
  }
  const Mesh mesh = loadMesh(argv[1]);
  const ReceiverSet set = parseReceiverSet(argc > 2 ? argv[2] : "contact");
  const std::size_t count = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 300;
  BakeSettings settings;
  if (argc > 4) settings.sampling.radialSamples = static_cast<std::uint32_t>(std::strtoul(argv[4], nullptr, 10));
  const int rays = argc > 5 ? std::atoi(argv[5]) : 65536;
  settings.validate();
  std::vector<double> distances;  // beyond the hull, in place of the bake's
  if (argc > 6) {
    const std::string list = argv[6];
    for (std::size_t at = 0; at < list.size();) {
      const std::size_t comma = std::min(list.find(',', at), list.size());
      char* end = nullptr;
      const std::string item = list.substr(at, comma - at);
      const double distance = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(distance > 0.0))
        fail(ErrorKind::Usage, "radial_lines: distance '", item, "' is not a positive number");
      distances.push_back(distance);
      at = comma + 1;
    }
  }
  const FieldFrame frame = computeFieldFrame(mesh);
  const RayTracedOccluder occluder(mesh);
  const auto receivers = makeReceiverSet(mesh, set, count, 1);
  std::vector<std::string> lines(receivers.size());
  parallelFor(receivers.size(), [&](std::size_t i) {
    const glm::dvec3 x = frame.toField(receivers[i].position);
    const double r = glm::length(x);
    const glm::dvec3 w = x / r;
    const double r0 = frame.r0(w);
    const double A = occluder.ambientOcclusion(receivers[i].position, receivers[i].normal, 4096, receiverSeed(1, i));
    if (A < 0.02 || r <= r0) return;
    const glm::dvec3 n = receivers[i].normal;
    char text[160];
    std::snprintf(text, sizeof text, "%.7g %.7g %.7g %.7g %.7g %.7g %.7g %.7g %.7g", r0, r, n.x, n.y, n.z, w.x, w.y,
                  w.z, A);
    std::string line = text;
    std::vector<double> radii(settings.sampling.radialSamples);
    radialSampleRadii(r0, settings, radii.data());
    if (!distances.empty()) {
      radii.clear();
      for (const double distance : distances) radii.push_back(r0 + distance);
    }
    radii.push_back(r);
    for (std::size_t k = 0; k < radii.size(); ++k) {
      const glm::dvec3 point = frame.centre + frame.boundingRadius * radii[k] * w;
      const SolidAngle exact = occluder.solidAngle(point, rays, receiverSeed(2, i) + 977 * k);
      std::snprintf(text, sizeof text, "  %.7g %.7g %.7g %.7g %.7g", radii[k], exact.Omega, exact.Upsilon.x,
                    exact.Upsilon.y, exact.Upsilon.z);
      line += text;
    }
    lines[i] = line;
  });
  for (const std::string& line : lines)
    if (!line.empty()) std::printf("%s\n", line.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return benchMain("radial_lines", run, argc, argv); }
