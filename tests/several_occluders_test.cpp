// Several occluders (issue 19 item 4): two and three overlapping spheres on the ground, the
// fields' product `1 - prod (1 - A_k)` (METHOD.md, "Several occluders") against the
// ray-traced union of the occluders and against the product of each occluder's own
// ray-traced A. For two occluders the product rule's own error is exact algebra:
// product - union = A_both - A_1 A_2 (A_both: the directions both block), so it lies in
// [-A_1 A_2, min(A_1, A_2) - A_1 A_2] (docs/ACCURACY.md, "Several occluders").
#include <aof/ground_truth.h>
#include <aof/scene.h>
#include <aof/scene_ground_truth.h>
#include <aof/prepared_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <glm/geometric.hpp>

namespace aof {
namespace {

struct Agreement {
  double fieldVsUnion = 0, fieldVsProduct = 0, productMinusUnion = 0, meanUnion = 0, worstOutsideBound = 0;
  int points = 0;
};

Agreement compare(const std::string& json) {
  const PreparedScene prepared = prepareScene(parseScene(json, "several.json"), "");
  const SceneGroundTruth union_(prepared);
  std::vector<std::unique_ptr<RayTracedOccluder>> alone;  // each occluder by itself, world space
  for (std::size_t k = 0; k < prepared.meshes.size(); ++k) {
    Mesh world = prepared.meshes[k];
    for (auto& p : world.positions) p = prepared.scene.objects[k].toWorld(p);
    alone.push_back(std::make_unique<RayTracedOccluder>(world));
  }
  Agreement a;
  const glm::dvec3 up(0, 1, 0);
  for (int i = -12; i <= 12; ++i)
    for (int j = -12; j <= 12; ++j) {
      const glm::dvec3 x(0.1 * i, 0.0, 0.1 * j);
      bool insideAny = false;
      for (const auto& o : prepared.scene.objects) insideAny |= glm::length(x - o.translation) < o.scale * 1.02;
      if (insideAny) continue;
      const std::uint64_t seed = 1000 + 100 * (i + 12) + (j + 12);
      const double U = union_.occlusion(x, up, -1, 4096, seed);
      if (U < 0.02) continue;
      double visible = 1.0, product2 = 0.0, A1 = 0.0, A2 = 0.0;
      for (std::size_t k = 0; k < alone.size(); ++k) {
        const double Ak = alone[k]->ambientOcclusion(x, up, 4096, seed);
        visible *= 1.0 - Ak;
        if (k == 0) A1 = Ak;
        if (k == 1) A2 = Ak;
      }
      product2 = 1.0 - visible;
      const double field = sceneOcclusion(prepared, x, up, -1);
      a.fieldVsUnion += std::fabs(field - U);
      a.fieldVsProduct += std::fabs(field - product2);
      a.productMinusUnion += product2 - U;
      a.meanUnion += U;
      if (alone.size() == 2) {
        // Same rays for the union and each occluder: the identity holds up to nothing but the
        // rays' rounding, so the bound is checked tightly.
        const double low = -A1 * A2, high = std::min(A1, A2) - A1 * A2, d = product2 - U;
        a.worstOutsideBound = std::max(a.worstOutsideBound, std::max(low - d, d - high));
      }
      ++a.points;
    }
  if (a.points) {
    a.fieldVsUnion /= a.points, a.fieldVsProduct /= a.points, a.productMinusUnion /= a.points;
    a.meanUnion /= a.points;
  }
  return a;
}

TEST(SeveralOccluders, ProductOfFieldsAgainstTheRayTracedUnion) {
  const char* two = R"({"ground": {"height": 0, "size": 10}, "objects": [
      {"mesh": "builtin:sphere", "translation": [-0.45, 0.5, 0], "scale": 0.5},
      {"mesh": "builtin:sphere", "translation": [0.45, 0.6, 0.1], "scale": 0.6}]})";
  const char* three = R"({"ground": {"height": 0, "size": 10}, "objects": [
      {"mesh": "builtin:sphere", "translation": [-0.45, 0.5, 0], "scale": 0.5},
      {"mesh": "builtin:sphere", "translation": [0.45, 0.6, 0.1], "scale": 0.6},
      {"mesh": "builtin:box", "translation": [0.0, 0.35, -0.8], "scale": 0.7}]})";
  for (const char* json : {two, three}) {
    const Agreement a = compare(json);
    const bool isTwo = json == two;
    std::printf("%s occluders, %d ground receivers (mean union AO %.3f): |fields - union| %.4f, |fields - product "
                "of exact A| %.4f, mean product - union %+.4f, worst outside the product rule's bound %.2g\n",
                isTwo ? "two" : "three", a.points, a.meanUnion, a.fieldVsUnion, a.fieldVsProduct, a.productMinusUnion,
                a.worstOutsideBound);
    EXPECT_GT(a.points, 200);
    // Measured (fields against the union / against the product of exact A): two 0.0178 /
    // 0.0020, three 0.0275 / 0.0045 (0.0179 / 0.0020 and 0.0279 / 0.0044 with one fine texel
    // and filter 0.5, the default before issue 13's footprint finding). Spheres make the cap
    // model exact, so the second is the bake's error and most of the first is the product
    // rule's (mean +0.0059, +0.0088).
    EXPECT_LT(a.fieldVsUnion, isTwo ? 0.023 : 0.035);
    EXPECT_LT(a.fieldVsProduct, isTwo ? 0.0026 : 0.0059);
    EXPECT_GT(a.productMinusUnion, 0.0) << "overlapping occluders: the product over-darkens";
    if (isTwo) {
      EXPECT_LT(a.worstOutsideBound, 1e-9);
    }
  }
}

}  // namespace
}  // namespace aof
