// Golden image of a small test scene on Mesa's llvmpipe. Tolerance: every channel within 3
// levels of the golden, except at most 0.2% of pixels (silhouette pixels may rasterise
// differently across Mesa versions, and a bake on another CPU may round differently). On
// failure the actual and diff images are written beside the build; scripts/accept_goldens.sh
// makes the actual image the golden.
#include <aof/scene.h>
#include <aof_gl/renderer.h>

#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "goldens.h"
#include "test_support.h"

namespace aof {
namespace {

bool readPng(const std::string& path, int& width, int& height, std::vector<std::uint8_t>& rgba) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return false;
  image.format = PNG_FORMAT_RGBA;
  rgba.resize(PNG_IMAGE_SIZE(image));
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return png_image_finish_read(&image, nullptr, rgba.data(), 0, nullptr) != 0;
}

TEST(GoldenImage, TestSceneOnLlvmpipe) {
  const gl::RenderOutput out = test::renderGoldenScene();
  const std::string golden = test::testData("golden_render.png");
  int width = 0, height = 0;
  std::vector<std::uint8_t> expected;
  ASSERT_TRUE(readPng(golden, width, height, expected)) << "cannot read " << golden;
  ASSERT_EQ(width, out.width);
  ASSERT_EQ(height, out.height);
  std::vector<std::uint8_t> diff(out.rgba.size(), 255);
  std::size_t outside = 0;
  int largest = 0;
  for (std::size_t p = 0; p < out.rgba.size() / 4; ++p) {
    int pixelLargest = 0;
    for (int c = 0; c < 3; ++c)
      pixelLargest = std::max(pixelLargest, std::abs(int(out.rgba[4 * p + c]) - int(expected[4 * p + c])));
    for (int c = 0; c < 3; ++c) diff[4 * p + c] = static_cast<std::uint8_t>(std::min(255, 255 - 16 * pixelLargest));
    largest = std::max(largest, pixelLargest);
    outside += pixelLargest > 3;
  }
  const std::size_t allowed = out.rgba.size() / 4 / 500;
  if (outside > allowed) {
    const std::string folder = std::string(AOF_TEST_OUTPUT);
    std::filesystem::create_directories(folder);
    gl::writePng(folder + "/golden_render.actual.png", out.width, out.height, out.rgba);
    gl::writePng(folder + "/golden_render.diff.png", out.width, out.height, diff);
    ADD_FAILURE() << outside << " pixels differ by more than 3 levels (allowed " << allowed << ", largest " << largest
                  << ") from " << golden << " (recorded on " << test::readText(test::testData("golden_render.txt"))
                  << "; rendered on " << out.renderer << "); actual and diff images in " << folder;
  }
}

}  // namespace
}  // namespace aof
