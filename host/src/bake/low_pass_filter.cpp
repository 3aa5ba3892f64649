// METHOD.md's low-pass filter (docs/BAKE.md step 5): which fine texels a stored texel's fit
// sees, and with what weight.
#include "bake/low_pass_filter.h"

#include <aof/error.h>
#include "util/kernel_math.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace aof {
namespace {

// A sheet's low-pass filter across its elevation rows: sigma divided by sqrt of this.
#ifndef AOF_SHEET_ROW_NARROWING
#define AOF_SHEET_ROW_NARROWING 4.0
#endif
constexpr double kSheetRowNarrowing = AOF_SHEET_ROW_NARROWING;

}  // namespace

LowPassFootprint lowPassFootprint(std::uint32_t texel, const BakeSettings& settings, const CubeTexelTable& fine,
                                  std::uint32_t fineSize, const glm::dvec3& sheetNormal) {
  const std::uint32_t size = settings.faceSize;
  const std::uint32_t face = texel / (size * size), inFace = texel % (size * size);
  const double uc = mathd::aofTexelCentreCoord(inFace % size, size);
  const double vc = mathd::aofTexelCentreCoord(inFace / size, size);
  const glm::dvec3 centre = texelDirection(texel, size);
  const double texelAngle = std::sqrt(texelSolidAngle(texel, size));
  const double sigma = settings.sampling.filterWidth * texelAngle;
  const double rho2 = 1.0 + uc * uc + vc * vc;  // plane distance per radian grows with rho^2
  const double reach = std::max(3.0 * sigma, 0.75 * texelAngle) * rho2;
  const double step = 1.0 / fineSize;  // half a fine texel in face coordinates
  const int steps = static_cast<int>(std::ceil(reach / step)) + 1;
  LowPassFootprint result;
  for (int b = -steps; b <= steps; ++b) {
    for (int a = -steps; a <= steps; ++a) {
      glm::dvec3 d;
      mathd::aofFaceDirection(face, uc + a * step, vc + b * step, &d.x, &d.y, &d.z);
      result.fine.push_back(directionToTexel(d, fineSize));
    }
  }
  std::sort(result.fine.begin(), result.fine.end());
  result.fine.erase(std::unique(result.fine.begin(), result.fine.end()), result.fine.end());
  std::vector<std::uint32_t> kept;
  if (sigma > 0.0) {
    // Squared (narrowed) angles first: a stored texel always sees its own fine texels, and the
    // weights are taken relative to the nearest, so that a Gaussian narrower than the own fine
    // texels' offsets (sigma below 0.12 texels at supersampling 2) neither leaves a texel
    // without samples nor underflows to zero weights.
    std::vector<double> narrowed(result.fine.size());
    std::vector<bool> inReach(result.fine.size());
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < result.fine.size(); ++k) {
      const std::uint32_t f = result.fine[k];
      const double angle = std::acos(std::clamp(glm::dot(centre, fine.centreDirection[f]), -1.0, 1.0));
      // A sheet's stored elevation rows are spread (FieldFrame::lookupDirection): one row apart
      // near the plane is a factor of 7 in height, so the filter narrows across the rows there
      // (within 30 degrees of the plane, as stored).
      double across = 0.0;
      if (sheetNormal != glm::dvec3(0.0) && std::fabs(glm::dot(centre, sheetNormal)) < 0.5)
        across = std::asin(std::clamp(glm::dot(fine.centreDirection[f], sheetNormal), -1.0, 1.0)) -
                 std::asin(std::clamp(glm::dot(centre, sheetNormal), -1.0, 1.0));
      narrowed[k] = angle * angle + (kSheetRowNarrowing - 1.0) * across * across;
      inReach[k] = angle <= 3.0 * sigma || directionToTexel(fine.centreDirection[f], size) == texel;
      if (inReach[k]) nearest = std::min(nearest, narrowed[k]);
    }
    for (std::size_t k = 0; k < result.fine.size(); ++k) {
      if (!inReach[k]) continue;
      const double weight = std::exp(-0.5 * (narrowed[k] - nearest) / (sigma * sigma));
      if (weight > 0.0) {
        kept.push_back(result.fine[k]);
        result.weight.push_back(weight * fine.solidAngle[result.fine[k]]);
      }
    }
  } else {  // box filter: the fine texels inside the stored one
    for (const std::uint32_t f : result.fine) {
      if (directionToTexel(fine.centreDirection[f], size) != texel) continue;
      kept.push_back(f);
      result.weight.push_back(fine.solidAngle[f]);
    }
  }
  result.fine.swap(kept);
  AOF_CHECK(!result.fine.empty());
  return result;
}


}  // namespace aof
