#include <aof/error.h>
#include "util/atomic_file.h"
#include <aof_gl/renderer.h>

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace aof::gl {
namespace {
void appendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}
void flushNothing(png_structp) {}
}  // namespace

void writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba) {
  AOF_CHECK(rgba.size() == static_cast<std::size_t>(width) * height * 4);
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fail(ErrorKind::Output, path, ": PNG encoding failed");
  }
  png_set_write_fn(png, &bytes, appendBytes, flushNothing);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(&rgba[static_cast<std::size_t>(y) * width * 4]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  writeFileAtomically(path, bytes);
}

std::vector<std::uint8_t> errorHeatMap(int width, int height, const std::vector<float>& error,
                                       const std::vector<bool>& mask, float scale) {
  // A few stops of a perceptual ramp (dark blue, teal, yellow-green, yellow), interpolated.
  static const float stops[5][3] = {
      {0.05f, 0.03f, 0.25f}, {0.15f, 0.35f, 0.55f}, {0.15f, 0.65f, 0.5f}, {0.65f, 0.85f, 0.2f}, {0.99f, 0.9f, 0.15f}};
  auto ramp = [&](float t, std::uint8_t* out) {
    t = std::min(std::max(t, 0.0f), 1.0f) * 4.0f;
    const int i = std::min(static_cast<int>(t), 3);
    const float f = t - i;
    for (int c = 0; c < 3; ++c)
      out[c] = static_cast<std::uint8_t>(255.0f * ((1 - f) * stops[i][c] + f * stops[i + 1][c]));
    out[3] = 255;
  };
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t p = 0; p < error.size(); ++p) {
    if (mask[p]) {
      ramp(std::fabs(error[p]) / scale, &rgba[4 * p]);
    } else {
      rgba[4 * p] = rgba[4 * p + 1] = rgba[4 * p + 2] = 96;
      rgba[4 * p + 3] = 255;
    }
  }
  // Colour bar: 0 at the bottom, `scale` at the top, white ticks every tenth.
  const int barWidth = std::max(6, width / 40), margin = std::max(4, height / 20), x0 = width - barWidth - margin;
  for (int y = margin; y < height - margin && x0 > 0; ++y) {
    const float t = 1.0f - static_cast<float>(y - margin) / (height - 2 * margin - 1);
    const bool tick =
        static_cast<int>(t * 10.0f + 0.5f) != static_cast<int>((t + 1.0f / (height - 2 * margin)) * 10.0f + 0.5f);
    for (int x = x0 - (tick ? barWidth / 2 : 0); x < x0 + barWidth; ++x) {
      std::uint8_t* out = &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
      if (x < x0)
        out[0] = out[1] = out[2] = 255;
      else
        ramp(t, out);
    }
  }
  return rgba;
}

std::vector<std::uint8_t> occlusionImage(int width, int height, const std::vector<float>& occlusion,
                                         const std::vector<float>& position) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4, 255);
  for (std::size_t p = 0; p < occlusion.size(); ++p) {
    std::uint8_t grey = 96;
    if (position[4 * p + 3] != float(AOF_GBUFFER_NOTHING)) {
      const float linear = std::min(std::max(1.0f - occlusion[p], 0.0f), 1.0f);
      const float srgb = linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
      grey = static_cast<std::uint8_t>(std::lround(255.0f * srgb));
    }
    rgba[4 * p] = rgba[4 * p + 1] = rgba[4 * p + 2] = grey;
  }
  return rgba;
}

// Portable float map, one channel; PFM stores rows bottom first, little-endian (scale -1).
void writePfm(const std::string& path, int width, int height, const std::vector<float>& values) {
  AOF_CHECK(values.size() == static_cast<std::size_t>(width) * height);
  std::string bytes = "Pf\n" + std::to_string(width) + " " + std::to_string(height) + "\n-1.0\n";
  for (int y = height - 1; y >= 0; --y)
    bytes.append(reinterpret_cast<const char*>(&values[static_cast<std::size_t>(y) * width]), sizeof(float) * width);
  writeFileAtomically(path, bytes);
}

}  // namespace aof::gl
