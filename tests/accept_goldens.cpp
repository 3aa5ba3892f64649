// aof_accept_goldens: makes the current encoder's output and the current render the golden
// files (tests/data/golden_*), for scripts/accept_goldens.sh; the tests only compare.
#include <aof/error.h>
#include <aof/field_io.h>

#include <cstdio>

#include "goldens.h"
#include "test_support.h"

int main() {
  try {
    using namespace aof;
    for (const auto& [format, name] : {std::pair{PayloadFormat::Float32, "golden_face1_fp32.aof"},
                                       std::pair{PayloadFormat::Float16, "golden_face1_fp16.aof"}})
      writeField(test::testData(name), test::goldenField(), format);
    const gl::RenderOutput out = test::renderGoldenScene();
    gl::writePng(test::testData("golden_render.png"), out.width, out.height, out.rgba);
    test::writeText(test::testData("golden_render.txt"), out.renderer + "\n" + out.version + "\n");
    std::printf("wrote the golden fields and render (%s)\n", out.renderer.c_str());
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "aof_accept_goldens: %s\n", error.what());
    return 1;
  }
}
