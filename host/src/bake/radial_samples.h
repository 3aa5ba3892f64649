// Where the bake samples the field (METHOD.md, Precomputation step 2): per fine texel
// direction, radial sample points outside the convex hull, spaced logarithmically in the
// distance from the hull (dense near the surface, sparse far away), none beyond r_far.
#pragma once

#include <cstdint>
#include <vector>

#include <aof/bake.h>
#include <aof/cube_map.h>
#include <aof/field_frame.h>

namespace aof {

// The radii (bounding radii from o) of the samples along a direction whose hull distance is
// r0: from r0 + nearestDistance to r_far, settings.sampling.radialSamples of them.
void radialSampleRadii(double r0, const BakeSettings& settings, double* radii);

// Every sample point of a bake, fine texel by fine texel (the fine cube map of face
// faceSize x supersampling), radial samples in order: x, y, z, r (field frame) per point.
std::vector<double> bakeSamplePoints(const FieldFrame& frame, const BakeSettings& settings);

}  // namespace aof
