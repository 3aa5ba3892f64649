// The OpenGL runtime against the CPU evaluator: for every pixel of a test render, the
// occlusion the shader wrote equals sceneOcclusion() at the G-buffer's world position and
// normal, for fp32 and fp16 field textures, closed-form and look-up-table cap integrals.
#include <aof/field_io.h>
#include <aof/scene.h>
#include <aof_gl/renderer.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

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
    if (out.position[4 * i + 3] != 1.0f) continue;
    const glm::dvec3 p(out.position[4 * i], out.position[4 * i + 1], out.position[4 * i + 2]);
    const glm::dvec3 n(out.normal[4 * i], out.normal[4 * i + 1], out.normal[4 * i + 2]);
    const int receiver = static_cast<int>(out.normal[4 * i + 3]) - 2;
    const double expected = sceneOcclusion(prepared, p, glm::normalize(n), receiver);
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
        if (field) field.emplace(decodeField(encodeField(field->field(), PayloadFormat::Float16), "fp16"));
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

}  // namespace
}  // namespace aof
