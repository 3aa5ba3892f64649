// METHOD.md's low-pass filter (docs/BAKE.md step 5): each stored texel's fit sees the fine
// texels around it, weighted by a Gaussian of their angle from its centre.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/bake.h>
#include <aof/cube_map.h>

namespace aof {

struct LowPassFootprint {
  std::vector<std::uint32_t> fine;  // global fine texel indices
  std::vector<double> weight;       // Gaussian weight times the fine texel's solid angle
};

// Fine texels within the Gaussian footprint of a stored texel, with weights
// exp(-angle^2 / 2 sigma^2) * fine solid angle (sigma = filterWidth stored texel widths).
// Candidates come from a grid on the stored face's plane extended past its edges, so
// footprints continue across cube edges and corners.
LowPassFootprint lowPassFootprint(std::uint32_t texel, const BakeSettings& settings, const CubeTexelTable& fine,
                                  std::uint32_t fineSize, const glm::dvec3& sheetNormal);

}  // namespace aof
