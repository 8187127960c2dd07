// Radiance RGBE output (see aam/image/image.h).
#include <aam/image/image.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aam::image {

namespace {

float sane(float v) {
  if (!(v > 0)) return 0; // negative and NaN
  return std::min(v, 1e38f);
}

/// Greg Ward's conversion (the one every RGBE reader inverts): a shared
/// exponent from the largest channel, mantissas truncated to 8 bits.
void rgbe(float r, float g, float b, unsigned char* out) {
  const float v = std::max(r, std::max(g, b));
  int e = 0;
  const double m = std::frexp(static_cast<double>(v), &e); // v = m * 2^e, m in [0.5, 1)
  if (v < 1e-32f || e + 128 < 1) {
    out[0] = out[1] = out[2] = out[3] = 0;
    return;
  }
  const double scale = m * 256.0 / v;
  out[0] = static_cast<unsigned char>(r * scale);
  out[1] = static_cast<unsigned char>(g * scale);
  out[2] = static_cast<unsigned char>(b * scale);
  out[3] = static_cast<unsigned char>(e + 128);
}

} // namespace

std::string encode_hdr(const Image& image) {
  if (!image.valid()) throw std::invalid_argument("encode_hdr: the image's sizes do not agree");
  std::string out = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(image.height) + " +X " +
                    std::to_string(image.width) + "\n";
  const size_t header = out.size();
  const size_t n = static_cast<size_t>(image.width) * image.height;
  out.resize(header + 4 * n);
  auto* dst = reinterpret_cast<unsigned char*>(&out[header]);
  const int c = image.channels;
  for (size_t i = 0; i < n; ++i) {
    const float* p = image.pixels.data() + i * c;
    const float r = sane(p[0]);
    const float g = c >= 3 ? sane(p[1]) : r;
    const float b = c >= 3 ? sane(p[2]) : r;
    rgbe(r, g, b, dst + 4 * i);
  }
  return out;
}

} // namespace aam::image
