// Structured error on the ground around an occluder (issue 13 item 2): the streaks and bands a
// render shows, which a mean over scattered receivers averages away. On circles around the
// field centre in the contact set's ground plane (0.01 bounding radii below the lowest
// vertex, facing up), 256 receivers each, the field's error against ray-traced truth is
// smoothed along the circle (a moving mean over 9 receivers, 12.7 degrees), which keeps what
// varies with angle over several receivers and removes most of the truth's Monte Carlo noise.
// Per circle: mean true A, MAE, bias, and "streaks", the RMS of the smoothed error minus its
// mean (0 for an error that is the same all around); beside it the same figure for the
// difference of two independent ray sets divided by sqrt 2, the floor the truth's noise
// leaves. Usage: ground_streaks MESH FIELD [RAYS=4096]
#include <aof/error.h>
#include <aof/accuracy.h>
#include <aof/field_evaluator.h>
#include <aof/field_frame.h>
#include <aof/field_io.h>
#include <aof/ground_truth.h>
#include <aof/mesh.h>
#include "bench_main.h"
#include "util/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

constexpr int kPerCircle = 256;
constexpr int kWindow = 9;  // receivers in the moving mean
constexpr std::array<double, 6> kCircleRadii = {0.4, 0.6, 0.8, 1.0, 1.2, 1.5};  // bounding radii

// RMS of the circular moving mean of `values` about its mean.
double streaks(const std::vector<double>& values) {
  const int n = static_cast<int>(values.size());
  double mean = 0.0;
  for (const double v : values) mean += v / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double smoothed = 0.0;
    for (int k = -kWindow / 2; k <= kWindow / 2; ++k) smoothed += values[(i + k + n) % n] / kWindow;
    sum += (smoothed - mean) * (smoothed - mean);
  }
  return std::sqrt(sum / n);
}

int run(int argc, char** argv) {
  using namespace aof;
  if (argc < 3) {
    std::fprintf(stderr, "usage: ground_streaks MESH FIELD [RAYS=4096]\n");
    return 1;
  }
  const Mesh mesh = loadMesh(argv[1]);
  const Field field = readField(argv[2]);
  if (field.meshHash != meshHash(mesh)) fail(ErrorKind::Input, argv[2], ": baked from another mesh than ", argv[1]);
  const int rays = argc > 3 ? std::atoi(argv[3]) : 4096;
  if (rays < 16 || rays > 1 << 20) fail(ErrorKind::Usage, "rays ", rays, " outside [16, 2^20]");
  const FieldFrame frame = computeFieldFrame(mesh);
  const double R = frame.boundingRadius;
  double lowest = INFINITY;
  for (const auto& p : mesh.positions) lowest = std::min(lowest, p.y);
  const FieldEvaluator evaluator(field);
  const RayTracedOccluder occluder(mesh);
  std::printf("%s with %s: circles on the ground 0.01 bounding radii below it, %d receivers each, %d rays\n", argv[1],
              argv[2], kPerCircle, rays);
  std::printf("%-8s %8s %8s %9s %9s %9s\n", "radius", "mean A", "MAE", "bias", "streaks", "noise");
  const glm::dvec3 up(0.0, 1.0, 0.0);
  for (std::size_t c = 0; c < kCircleRadii.size(); ++c) {
    std::vector<double> error(kPerCircle), noise(kPerCircle), truth(kPerCircle);
    parallelFor(kPerCircle, [&](std::size_t i) {
      const double angle = 6.283185307179586 * static_cast<double>(i) / kPerCircle;
      const glm::dvec3 x(frame.centre.x + kCircleRadii[c] * R * std::cos(angle), lowest - 0.01 * R,
                         frame.centre.z + kCircleRadii[c] * R * std::sin(angle));
      const std::size_t index = c * kPerCircle + i;
      const double first = occluder.ambientOcclusion(x, up, rays, receiverSeed(1, index));
      const double second = occluder.ambientOcclusion(x, up, rays, receiverSeed(2, index));
      truth[i] = first;
      error[i] = evaluator.occlusion(x, up) - first;
      noise[i] = (first - second) / std::sqrt(2.0);
    });
    double meanA = 0.0, mae = 0.0, bias = 0.0;
    for (int i = 0; i < kPerCircle; ++i) {
      meanA += truth[i] / kPerCircle;
      mae += std::fabs(error[i]) / kPerCircle;
      bias += error[i] / kPerCircle;
    }
    std::printf("%-8.2f %8.4f %8.4f %+9.4f %9.4f %9.4f\n", kCircleRadii[c], meanA, mae, bias, streaks(error),
                streaks(noise));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return benchMain("ground_streaks", run, argc, argv); }
