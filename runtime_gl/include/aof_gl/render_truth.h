// Ray-traced ground truth at a render's receiver pixels: what `aof render --mode
// reference,error` and `aof eval --scene` compare the image with, in one place. Every path
// seeds pixel i's rays with receiverSeed(seed, i) (aof/accuracy.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <aof/bake.h>
#include <aof/accuracy.h>
#include <aof/scene.h>
#include <aof/prepared_scene.h>
#include <aof_gl/renderer.h>

namespace aof::gl {

// The pixels of a render that receive occlusion, in order.
std::vector<std::size_t> receiverPixels(const RenderOutput& out);

// Ray-traced A at each receiver pixel (0 elsewhere), `rays` cosine rays each: with the scene's
// self-occlusion on, by everything there, the pixel's own object included; else by the other
// objects only (the fields' share).
std::vector<float> referenceOcclusion(const PreparedScene& prepared, const RenderOutput& out, int rays,
                                      std::uint64_t seed, const BakeProgress& progress = {});

// `aof eval --scene`: at each receiver pixel the fields' A against the other objects'
// ray-traced occlusion (twice, the second for the truth's noise) and the method with exact
// inputs (4 x `rays` over the sphere per occluder); summarised.
EvalReport evaluateRender(const PreparedScene& prepared, const RenderOutput& out, int rays, std::uint64_t seed,
                          const BakeProgress& progress = {});

// shown - reference over a render's receiver pixels.
struct RenderError {
  std::vector<float> error;  // per pixel (0 off the receivers)
  std::vector<bool> mask;    // the receiver pixels
  std::size_t pixels = 0;
  double meanAbs = 0, maxAbs = 0, meanReference = 0;
};
RenderError renderError(const RenderOutput& out, const std::vector<float>& shown, const std::vector<float>& reference);

}  // namespace aof::gl
