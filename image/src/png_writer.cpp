// PNG output with libpng, to memory (see aam/image/image.h).
#include <aam/image/image.h>

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <new>
#include <stdexcept>
#include <vector>

namespace aam::image {

namespace {

void append_bytes(png_structp png, png_bytep data, size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    out->append(reinterpret_cast<const char*>(data), size);
  } catch (const std::bad_alloc&) {
    failed = true;
  }
  // note: png_error longjmps; never from inside the catch block, whose
  // exception object would not be destroyed.
  if (failed) png_error(png, "out of memory");
}

void no_flush(png_structp) {}
[[noreturn]] void on_error(png_structp png, png_const_charp) {
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

/// Writes the rows into `*out`; false when libpng failed (out of memory:
/// nothing else can fail with a memory sink and valid parameters). Only
/// plain values live in this frame, which setjmp/longjmp require.
bool write_rows(std::string* out, png_bytep* rows, int width, int height, int color_type, bool srgb) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, append_bytes, no_flush);
  // Fixed settings, not libpng's defaults, so the bytes stay the same if a
  // later libpng changes those.
  png_set_compression_level(png, 6);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  if (srgb) png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

unsigned char linear8(float v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  return static_cast<unsigned char>(std::floor(255.0 * v + 0.5));
}

} // namespace

std::string encode_png(const Image& image, double exposure, bool srgb) {
  if (!image.valid()) throw std::invalid_argument("encode_png: the image's sizes do not agree");
  const int c = image.channels;
  const bool alpha = c == 2 || c == 4;
  const int colour = alpha ? c - 1 : c;
  const float scale = static_cast<float>(exposure);
  const size_t row_bytes = static_cast<size_t>(image.width) * c;
  std::vector<unsigned char> bytes(row_bytes * image.height);
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y) {
    unsigned char* row = bytes.data() + row_bytes * y;
    rows[y] = row;
    const float* p = image.at(0, y);
    for (size_t i = 0; i < row_bytes; i += c) {
      for (int k = 0; k < colour; ++k) {
        const float v = p[i + k] * scale;
        row[i + k] = srgb ? encode_srgb8(v) : linear8(v);
      }
      if (alpha) row[i + colour] = linear8(p[i + colour]);
    }
  }
  static constexpr int kTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                   PNG_COLOR_TYPE_RGB_ALPHA};
  std::string out;
  if (!write_rows(&out, rows.data(), image.width, image.height, kTypes[c - 1], srgb)) throw std::bad_alloc();
  return out;
}

} // namespace aam::image
