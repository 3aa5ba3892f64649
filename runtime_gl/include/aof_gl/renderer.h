// Renders a prepared scene with the fields: a G-buffer pass, one proxy volume per occluder
// evaluating the run-time formula in a fragment shader, multiplicative blending of 1 - A,
// and a shading pass (METHOD.md, "Run time" and "Several occluders").
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include <aof/scene.h>
#include <aof/prepared_scene.h>
#include <aof_gl/gbuffer_encoding.h>

namespace aof::gl {

enum class CapIntegral { ClosedForm, LookupTable };

struct RenderOptions {
  CapIntegral capIntegral = CapIntegral::ClosedForm;
  bool halfFloatFields = false;  // fp16 field textures (RGBA16F / RGB16F) instead of fp32
  int frames = 1;                // render this many times (for timings)
};

struct RenderOutput {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;          // sRGB, top row first
  std::vector<float> occlusion;            // the fields' combined A per pixel, top row first (0 where nothing)
  std::vector<float> selfOcclusion;        // the seen object's own A per pixel (0: none, or the ground)
  // Everything: 1 - (1 - fields' A)(1 - own A) per pixel.
  std::vector<float> completeOcclusion() const {
    std::vector<float> all(occlusion.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = 1.0f - (1.0f - occlusion[i]) * (1.0f - selfOcclusion[i]);
    return all;
  }
  // 4 per pixel: xyz relative to `origin` (render space); w what it shows (gbuffer_encoding.h).
  std::vector<float> position;
  std::vector<float> normal;               // 4 per pixel: world normal; w whose surface (gbuffer_encoding.h)
  std::vector<double> gbufferMs, fieldMs;  // per frame, GPU time from timer queries
  std::string renderer, version, platform;
  // Render space is world space minus `origin` (the camera's target), kept in double on the
  // CPU: a scene 1e6 units from the world origin keeps float precision on the GPU.
  glm::dvec3 origin{0.0};
  glm::dvec3 worldPosition(std::size_t pixel) const {
    return origin + glm::dvec3(position[4 * pixel], position[4 * pixel + 1], position[4 * pixel + 2]);
  }
  glm::dvec3 worldNormal(std::size_t pixel) const {
    return glm::dvec3(normal[4 * pixel], normal[4 * pixel + 1], normal[4 * pixel + 2]);
  }
  // The G-buffer decoded (gbuffer_encoding.h): a surface at all, one that receives occlusion,
  // and whose: the scene object's index, or -1 for the ground.
  bool shows(std::size_t pixel) const { return position[4 * pixel + 3] != float(AOF_GBUFFER_NOTHING); }
  bool receives(std::size_t pixel) const { return position[4 * pixel + 3] == float(AOF_GBUFFER_RECEIVER); }
  int receiverObject(std::size_t pixel) const {
    return static_cast<int>(normal[4 * pixel + 3] - float(AOF_GBUFFER_FIRST_OBJECT));
  }
};

// What the G-buffer stores for scene object `index` (gbuffer_encoding.h).
inline float gbufferObjectId(std::size_t index) { return float(index) + float(AOF_GBUFFER_FIRST_OBJECT); }

class SceneRenderer {
 public:
  // Creates a headless context and uploads the scene; throws aof::Error (Device) when no
  // context can be made or a shader fails to build.
  explicit SceneRenderer(const PreparedScene& scene);
  ~SceneRenderer();
  RenderOutput render(const RenderOptions& options);
  // Shades the last render's G-buffer with another occlusion buffer (top row first), e.g.
  // ray-traced ground truth; returns the sRGB image, top row first.
  std::vector<std::uint8_t> shadeWithOcclusion(const std::vector<float>& occlusion);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An error heat map: |error| / scale through a perceptual colour ramp where mask is set
// (grey elsewhere), with a colour bar on the right edge (ticks every tenth of the scale).
std::vector<std::uint8_t> errorHeatMap(int width, int height, const std::vector<float>& error,
                                       const std::vector<bool>& mask, float scale);

// The occlusion alone, for judging fields: white surfaces under ambient light only, 1 - A
// as sRGB grey where something is seen (position w > 0), mid grey elsewhere.
std::vector<std::uint8_t> occlusionImage(int width, int height, const std::vector<float>& occlusion,
                                         const std::vector<float>& position);

// Image outputs, written atomically.
void writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba);
void writePfm(const std::string& path, int width, int height, const std::vector<float>& values);  // one channel

}  // namespace aof::gl
