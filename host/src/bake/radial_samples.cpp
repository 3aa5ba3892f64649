#include "bake/radial_samples.h"

#include <algorithm>
#include <cmath>

namespace aof {

void radialSampleRadii(double r0, const BakeSettings& settings, double* radii) {
  const std::uint32_t count = settings.sampling.radialSamples;
  const double nearest = settings.sampling.nearestDistance;
  const double farthest = std::max(static_cast<double>(settings.rFar) - r0, nearest);
  for (std::uint32_t k = 0; k < count; ++k) {
    const double fraction = count > 1 ? static_cast<double>(k) / (count - 1) : 0.0;
    radii[k] = r0 + nearest * std::pow(farthest / nearest, fraction);
  }
}

std::vector<double> bakeSamplePoints(const FieldFrame& frame, const BakeSettings& settings) {
  const std::uint32_t fineSize = settings.faceSize * settings.sampling.supersampling;
  const std::uint32_t count = cubeTexelCount(fineSize), radialCount = settings.sampling.radialSamples;
  std::vector<double> points;
  points.reserve(4ull * count * radialCount);
  std::vector<double> radii(radialCount);
  for (std::uint32_t f = 0; f < count; ++f) {
    const glm::dvec3 w = frame.sampleDirection(texelDirection(f, fineSize));
    radialSampleRadii(frame.r0(w), settings, radii.data());
    for (const double r : radii) points.insert(points.end(), {r * w.x, r * w.y, r * w.z, r});
  }
  return points;
}

}  // namespace aof
