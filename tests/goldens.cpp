#include "goldens.h"

#include <aof/scene.h>
#include <aof/prepared_scene.h>

#include <cstdlib>

#include "test_scenes.h"

namespace aof::test {

Field goldenField() {
  Field field;
  field.faceSize = 1;
  field.centre = {1.5, -2.25, 1e6};
  field.boundingRadius = 0.75;
  field.rNear = 6.0f;
  field.rFar = 8.0f;
  field.A0 = 0.5f;
  field.p = 2.0f;
  field.meshHash = 0x0123456789abcdefull;
  field.meshTriangles = 12;
  // Explicit, so that the golden files pin the format and not the bake's defaults.
  field.bake.supersampling = 1;
  field.bake.radialSamples = 8;
  field.bake.coverageFaceSize = 32;
  field.bake.nearestDistance = 0.02f;
  field.bake.filterWidth = 0.5f;
  field.bake.simplifyTriangles = 2000;
  field.bake.simplifier = Simplifier::MeshOptimizer;
  // The golden files predate levels of detail: their zero at offset 120 reads as off.
  field.bake.distanceLevels = false;
  for (int i = 0; i < 24; ++i) field.abcr0.push_back((i + 1) * 0.125f - 1.0f);
  for (int i = 0; i < 18; ++i) field.C0.push_back(i * 0.0625f - 0.5f);
  for (int i = 0; i < 18; ++i) field.C1.push_back(0.75f - i * 0.125f);
  for (int i = 0; i < 6; ++i) field.d.push_back(0.25f * i - 0.5f);
  for (int i = 0; i < 6; ++i) field.e.push_back(0.125f * i - 0.25f);
  for (int i = 0; i < 18; ++i) field.C2.push_back(0.5f - i * 0.0625f);
  for (int t = 0; t < 6; ++t) field.abcr0[4 * t + 3] = 0.25f * t;  // r0 >= 0
  return field;
}

gl::RenderOutput renderGoldenScene() {
  setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  const PreparedScene prepared = prepareScene(parseScene(kTestScene, "test.json"), "");
  gl::SceneRenderer renderer(prepared);
  return renderer.render({});
}

}  // namespace aof::test
