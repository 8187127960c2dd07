// Pixel values and the sRGB transfer function (see aam/image/image.h).
#include <aam/image/image.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace aam::image {

bool Image::valid() const {
  return channels >= 1 && channels <= 4 && width > 0 && height > 0 &&
         pixels.size() == static_cast<size_t>(width) * static_cast<size_t>(height) * channels;
}

double linear_to_srgb(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 1;
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

double srgb_to_linear(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 1;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

namespace {

/// The byte the formula gives: round(255 * linear_to_srgb(v)), halves up.
int srgb8_formula(float v) {
  return static_cast<int>(std::floor(255.0 * linear_to_srgb(v) + 0.5));
}

/// A positive float's bits as an integer keep the float's order, so the
/// thresholds can be found by bisecting the integers.
float float_of_bits(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

/// thresholds[b - 1] = the smallest float whose formula byte is >= b, so
/// that encode_srgb8 (a binary search) gives exactly the formula's byte for
/// every float without a pow per pixel.
const std::array<float, 255>& srgb8_thresholds() {
  static const std::array<float, 255> table = [] {
    std::array<float, 255> t{};
    const uint32_t one = 0x3F800000u; // 1.0f
    for (int b = 1; b <= 255; ++b) {
      uint32_t lo = 0, hi = one; // formula(lo) < b, formula(hi) >= b
      while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (srgb8_formula(float_of_bits(mid)) >= b)
          hi = mid;
        else
          lo = mid;
      }
      t[b - 1] = float_of_bits(hi);
    }
    return t;
  }();
  return table;
}

/// A first guess of the byte by the float's top bits (exponent and 7
/// mantissa bits: buckets 1/128 of an octave wide, about one byte's step
/// at the top of the curve and less below), so that encode_srgb8 needs a
/// comparison or two with the thresholds instead of a binary search.
constexpr int kBucketShift = 16;
const std::array<unsigned char, (0x3F800000u >> kBucketShift)>& srgb8_buckets() {
  static const auto table = [] {
    std::array<unsigned char, (0x3F800000u >> kBucketShift)> b{};
    const std::array<float, 255>& t = srgb8_thresholds();
    for (uint32_t i = 0; i < b.size(); ++i) {
      const float lowest = float_of_bits(i << kBucketShift);
      b[i] = static_cast<unsigned char>(std::upper_bound(t.begin(), t.end(), lowest) - t.begin());
    }
    return b;
  }();
  return table;
}

const std::array<float, 256>& srgb8_to_linear_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int b = 0; b < 256; ++b)
      t[b] = static_cast<float>(srgb_to_linear(b / 255.0));
    return t;
  }();
  return table;
}

} // namespace

unsigned char encode_srgb8(float v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  // The bucket's byte is that of its lowest float; v may be past the next
  // thresholds (a few at most, in the toe).
  int b = srgb8_buckets()[bits >> kBucketShift];
  const std::array<float, 255>& t = srgb8_thresholds();
  while (b < 255 && v >= t[b])
    ++b;
  return static_cast<unsigned char>(b);
}

float decode_srgb8(unsigned char b) {
  return srgb8_to_linear_table()[b];
}

} // namespace aam::image
