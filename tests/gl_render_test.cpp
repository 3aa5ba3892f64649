// The OpenGL runtime against the CPU evaluator: for every pixel of a test render, the
// occlusion the shader wrote equals sceneOcclusion() at the G-buffer's world position and
// normal, for fp32 and fp16 field textures, closed-form and look-up-table cap integrals.
#include <aof/field_io.h>
#include <aof/scene.h>
#include <aof_gl/renderer.h>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <cstdlib>
#include <random>

#include <aof/bake.h>
#include <aof/prepared_scene.h>

#include "test_scenes.h"
#include "test_support.h"

namespace aof {
namespace {

struct Agreement {
  double maxError = 0, meanError = 0, meanAo = 0;
  std::size_t pixels = 0;
};

Agreement compare(const PreparedScene& prepared, const gl::RenderOutput& out) {
  Agreement a;
  for (std::size_t i = 0; i < out.occlusion.size(); ++i) {
    if (!out.receives(i)) continue;
    const double expected =
        sceneOcclusion(prepared, out.worldPosition(i), glm::normalize(out.worldNormal(i)), out.receiverObject(i));
    const double error = std::fabs(expected - out.occlusion[i]);
    a.maxError = std::max(a.maxError, error);
    a.meanError += error;
    a.meanAo += expected;
    ++a.pixels;
  }
  a.meanError /= a.pixels;
  a.meanAo /= a.pixels;
  return a;
}

class GlRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    prepared_ = new PreparedScene(prepareScene(parseScene(test::kTestScene, "test.json"), ""));
  }
  static void TearDownTestSuite() { delete prepared_; }
  static PreparedScene* prepared_;
};
PreparedScene* GlRender::prepared_ = nullptr;

TEST_F(GlRender, AgreesWithTheCpuEvaluator) {
  struct Case {
    const char* name;
    gl::CapIntegral cap;
    bool half;
    double maxError;
  } cases[] = {// Measured on llvmpipe: max 3e-5 (closed form), 1e-5 (table), mean 2e-6. The bound
               // leaves room for float evaluation order (FMA, normalize) on other drivers; a
               // wrong texel, face or filter shows as errors of 0.01 and more.
               {"fp32, closed form", gl::CapIntegral::ClosedForm, false, 3e-4},
               {"fp32, look-up table", gl::CapIntegral::LookupTable, false, 3e-4},
               {"fp16, closed form", gl::CapIntegral::ClosedForm, true, 3e-4},
               {"fp16, look-up table", gl::CapIntegral::LookupTable, true, 3e-4}};
  for (const auto& c : cases) {
    // fp16 textures: compare with the fields rounded to fp16, as the GPU stores them.
    PreparedScene reference = *prepared_;
    if (c.half)
      for (auto& field : reference.fields)
        if (field)
          field = std::make_shared<const FieldEvaluator>(
              decodeField(encodeField(field->field(), PayloadFormat::Float16), "fp16"));
    gl::SceneRenderer renderer(reference);
    gl::RenderOptions options;
    options.capIntegral = c.cap;
    options.halfFloatFields = c.half;
    const gl::RenderOutput out = renderer.render(options);
    const Agreement a = compare(reference, out);
    std::printf("%s: %zu receiver pixels, |GL - CPU| max %.5f, mean %.6f (mean AO %.4f) on %s\n", c.name, a.pixels,
                a.maxError, a.meanError, a.meanAo, out.renderer.c_str());
    EXPECT_GT(a.pixels, 10000u);
    EXPECT_GT(a.meanAo, 0.02) << "the test scene must show occlusion";
    EXPECT_LT(a.maxError, c.maxError) << c.name;
    EXPECT_LT(a.meanError, 2e-5) << c.name;
  }
}

// --mode ao's image: 1 - A as sRGB grey where something is seen, mid grey where nothing is.
TEST(OcclusionImage, WhiteMinusOcclusionInSrgb) {
  const std::vector<float> occlusion = {0.0f, 0.5f, 1.0f, 0.3f};
  const std::vector<float> position = {0, 0, 0, 1, 0, 0, 0, 0.5f, 0, 0, 0, 1, 0, 0, 0, 0};
  const auto rgba = gl::occlusionImage(2, 2, occlusion, position);
  ASSERT_EQ(rgba.size(), 16u);
  EXPECT_EQ(rgba[0], 255);       // unoccluded: white
  EXPECT_EQ(rgba[4], 188);       // 1 - 0.5 in sRGB; a non-receiver is shown too (w 0.5)
  EXPECT_EQ(rgba[8], 0);         // fully occluded
  EXPECT_EQ(rgba[12], 96);       // nothing there
  EXPECT_EQ(rgba[5], rgba[4]);   // grey
  EXPECT_EQ(rgba[15], 255);      // opaque
}

// A sheet's field (remapped look-up, lens, outline polygon inside: aof_runtime.h and field.frag)
// renders in GL as the CPU evaluates it: scenes/coplanar.json's rug, tile and label, with
// receivers beside, above and under the lens.
TEST_F(GlRender, SheetsAgreeWithTheCpuEvaluator) {
  PreparedScene sheets = prepareScene(loadScene(std::string(AOF_SOURCE_DIR) + "/scenes/coplanar.json"), "");
  sheets.scene.width = 240;
  sheets.scene.height = 180;
  std::size_t sheetFields = 0;
  for (const auto& field : sheets.fields) sheetFields += field && field->field().sheetNormal != glm::vec3(0.0f);
  ASSERT_EQ(sheetFields, 3u) << "rug, tile and label are sheets";
  gl::SceneRenderer renderer(sheets);
  const Agreement a = compare(sheets, renderer.render({}));
  std::printf("sheets: %zu receiver pixels, |GL - CPU| max %.5f, mean %.6f (mean AO %.4f)\n", a.pixels, a.maxError,
              a.meanError, a.meanAo);
  EXPECT_GT(a.pixels, 10000u);
  EXPECT_LT(a.maxError, 3e-4);
  EXPECT_LT(a.meanError, 2e-5);
}

// A layered sheet (two parallel plates: aof_runtime.h and field.frag's layeredOcclusion, the
// union of the plates' regions) renders in GL as the CPU evaluates it, over the ground and
// tilted so that the ground sees both plates, one partly behind the other.
TEST_F(GlRender, LayeredSheetsAgreeWithTheCpuEvaluator) {
  Mesh plates = test::parallelPlates();
  PreparedScene prepared;
  prepared.scene = parseScene(test::kTestScene, "test.json");
  prepared.scene.objects.clear();
  SceneObject object;
  object.name = "plates";
  object.mesh = "plates";
  object.translation = {0.2, 0.9, 0.1};
  object.rotation = glm::angleAxis(1.2, glm::normalize(glm::dvec3(1.0, 0.2, 0.3)));
  object.scale = 0.6;
  prepared.scene.objects.push_back(object);
  BakeSettings settings;
  settings.faceSize = 4;
  settings.sampling.radialSamples = 4;
  settings.sampling.coverageFaceSize = 8;
  prepared.fields.push_back(std::make_shared<const FieldEvaluator>(bakeField(plates, settings, test::openCl())));
  ASSERT_EQ(prepared.fields.back()->field().layers.size(), 2u);
  prepared.meshes.add(std::move(plates));
  const Agreement a = compare(prepared, gl::SceneRenderer(prepared).render({}));
  std::printf("layered sheet: %zu receiver pixels, |GL - CPU| max %.5f, mean %.6f (mean AO %.4f)\n", a.pixels,
              a.maxError, a.meanError, a.meanAo);
  EXPECT_GT(a.pixels, 5000u);
  EXPECT_GT(a.meanAo, 0.01);
  EXPECT_LT(a.maxError, 3e-4);
}

// Fields of random triangle soups (flat ones, tiny ones, the camera inside their r_far)
// rendered over the ground: every pixel's occlusion is finite, in [0, 1], and agrees with the
// CPU evaluator; no NaN or Inf reaches an image.
TEST_F(GlRender, RandomFieldsNeverGiveNanPixels) {
  std::mt19937 random(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  PreparedScene prepared;
  prepared.scene = parseScene(test::kTestScene, "test.json");
  prepared.scene.objects.clear();
  auto backend = makeOpenClBackend("");
  BakeSettings settings;
  settings.faceSize = 4;
  settings.sampling.radialSamples = 4;
  settings.sampling.coverageFaceSize = 8;
  for (int k = 0; k < 5; ++k) {
    Mesh soup;
    soup.source = "soup";
    for (int t = 0; t < 6 + 5 * k; ++t) {
      const glm::dvec3 centre(unit(random), unit(random), unit(random));
      for (int corner = 0; corner < 3; ++corner) {
        glm::dvec3 p = centre + 0.4 * glm::dvec3(unit(random), unit(random), unit(random));
        if (k == 1) p.y = 0.0;  // flat
        soup.positions.push_back(p);
      }
      const auto base = static_cast<std::uint32_t>(3 * t);
      soup.triangles.push_back({base, base + 1, base + 2});
    }
    SceneObject object;
    object.name = "soup" + std::to_string(k);
    object.mesh = "soup";
    object.translation = {unit(random), 0.6 + 0.3 * k, unit(random)};
    object.scale = k == 3 ? 1e-3 : 0.4;
    prepared.scene.objects.push_back(object);
    prepared.fields.push_back(std::make_shared<const FieldEvaluator>(bakeField(soup, settings, *backend)));
    prepared.meshes.add(std::move(soup));
  }
  const gl::RenderOutput out = gl::SceneRenderer(prepared).render({});
  for (std::size_t i = 0; i < out.occlusion.size(); ++i) {
    ASSERT_TRUE(std::isfinite(out.occlusion[i])) << "pixel " << i;
    ASSERT_GE(out.occlusion[i], 0.0f);
    ASSERT_LE(out.occlusion[i], 1.0f);
  }
  const Agreement a = compare(prepared, out);
  std::printf("random soups: %zu receiver pixels, |GL - CPU| max %.5f (mean AO %.4f)\n", a.pixels, a.maxError, a.meanAo);
  EXPECT_GT(a.pixels, 5000u);
  EXPECT_LT(a.maxError, 3e-4);
}

// The look-up table at its edges: synthetic fields whose Omega is exactly 2 pi (h = 1, the
// table's last column) and 1e-4 sr (next to its first) at every distance, seen by ground and
// sphere receivers whose normals sweep cos(beta) over [-1, 1] (both rows' edges). GL's
// table against the CPU's closed form, every receiver pixel.
TEST_F(GlRender, LookUpTableEdgesAgreeWithTheClosedForm) {
  for (const double Omega : {2.0 * 3.141592653589793, 1e-4}) {
    PreparedScene prepared;
    prepared.scene = parseScene(test::kTestScene, "test.json");
    prepared.scene.objects.resize(2);
    prepared.scene.objects[0].translation = {-0.4, 0.6, 0.0};
    prepared.scene.objects[0].scale = 0.3;
    prepared.scene.objects[1].translation = {0.5, 0.5, 0.0};  // a receiving sphere beside it
    prepared.scene.objects[1].scale = 0.4;
    prepared.scene.objects[1].casts = false;
    prepared.meshes.add(loadMesh("builtin:sphere:subdivisions=2"));
    prepared.meshes.addShared(0);
    Field field;
    field.faceSize = 2;
    field.boundingRadius = 1.0;
    field.A0 = 1.0f;
    for (std::uint32_t t = 0; t < field.texelCount(); ++t) {
      field.abcr0.insert(field.abcr0.end(), {0.0f, 0.0f, static_cast<float>(1.0 / Omega), 0.5f});
      field.C0.insert(field.C0.end(), {0.0f, 0.0f, 0.0f});
      field.C1.insert(field.C1.end(), {0.0f, 0.0f, 0.0f});
      field.d.push_back(0.0f);
      field.e.push_back(0.0f);
      field.C2.insert(field.C2.end(), {0.0f, 0.0f, 0.0f});
    }
    prepared.fields.push_back(std::make_shared<const FieldEvaluator>(field));
    prepared.fields.push_back(nullptr);
    gl::SceneRenderer renderer(prepared);
    gl::RenderOptions options;
    options.capIntegral = gl::CapIntegral::LookupTable;
    const Agreement a = compare(prepared, renderer.render(options));
    std::printf("Omega %g: %zu receiver pixels, |GL table - CPU closed form| max %.6f (mean AO %.4f)\n", Omega,
                a.pixels, a.maxError, a.meanAo);
    EXPECT_GT(a.pixels, 5000u);
    // Measured 1e-6 at both edges (docs/ROBUSTNESS.md says so); at 1e-4 sr A itself is below
    // 4e-5, so only a bound this tight checks anything there.
    EXPECT_LT(a.maxError, 5e-6) << Omega;
  }
}

// The same scene scaled by 1e-4 and 1e4 and moved 1e6 from the origin renders the same
// occlusion: render space is relative to the camera's target (in double on the CPU), and
// vertex buffers relative to each mesh's centre, so nothing large reaches a float. The GL
// output agrees with the CPU evaluator at the transformed points as it does at scale 1, and
// the occlusion buffer is the unscaled one. Measured on llvmpipe: GL vs CPU max 3e-5 at every
// scale; against the unscaled render, mean 1e-6 over pixels that are receivers in both.
TEST_F(GlRender, SameOcclusionAtEveryScaleAndFarFromTheOrigin) {
  Scene base = parseScene(test::kTestScene, "test.json");
  base.hasGround = false;  // the ground is centred on the world origin: not under a moved scene
  const PreparedScene unscaled = prepareScene(base, "");
  const gl::RenderOutput reference = gl::SceneRenderer(unscaled).render({});
  for (const double scale : {1e-4, 1e4}) {
    const glm::dvec3 offset(1e6, -2e6, 5e5);
    Scene moved = base;
    moved.eye = offset + scale * base.eye;
    moved.target = offset + scale * base.target;
    for (auto& o : moved.objects) {
      o.translation = offset + scale * o.translation;
      o.scale *= scale;
    }
    const PreparedScene prepared = prepareScene(moved, "");
    const gl::RenderOutput out = gl::SceneRenderer(prepared).render({});
    const Agreement a = compare(prepared, out);
    double sameDifference = 0;
    std::size_t samePixels = 0;
    for (std::size_t i = 0; i < out.occlusion.size(); ++i) {
      if (!out.receives(i) || !reference.receives(i)) continue;
      sameDifference += std::fabs(out.occlusion[i] - reference.occlusion[i]);
      ++samePixels;
    }
    std::printf("scale %g, 1e6 away: %zu receiver pixels, |GL - CPU| max %.5f, mean %.6f (mean AO %.4f); "
                "vs the unscaled render: mean %.6f over %zu pixels\n",
                scale, a.pixels, a.maxError, a.meanError, a.meanAo, sameDifference / samePixels, samePixels);
    EXPECT_GT(a.pixels, 2000u);
    EXPECT_GT(a.meanAo, 0.02);
    EXPECT_LT(a.maxError, 3e-4) << "scale " << scale;
    EXPECT_LT(a.meanError, 2e-5) << "scale " << scale;
    EXPECT_GT(samePixels, a.pixels * 9 / 10);
    EXPECT_LT(sameDifference / samePixels, 1e-4) << "scale " << scale;
  }
}

}  // namespace
}  // namespace aof
