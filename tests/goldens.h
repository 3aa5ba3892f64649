// What the golden files pin (tests/data/golden_*): made here once, compared by the tests
// (field_io_test, golden_image_test) and written only by scripts/accept_goldens.sh through
// aof_accept_goldens, never inside a test run.
#pragma once

#include <aof/field.h>
#include <aof_gl/renderer.h>

namespace aof::test {

// A small field whose values are exact in fp16, so both encodings are pinned exactly.
Field goldenField();
// The GL test scene (test_scenes.h) baked and rendered on Mesa's llvmpipe.
gl::RenderOutput renderGoldenScene();

}  // namespace aof::test
