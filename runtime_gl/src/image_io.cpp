#include <aof/error.h>
#include <aof/field_io.h>
#include <aof_gl/renderer.h>

#include <png.h>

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
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<png_bytep>(&rgba[static_cast<std::size_t>(y) * width * 4]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  writeFileAtomically(path, bytes);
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
