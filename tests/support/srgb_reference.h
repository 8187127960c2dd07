// The sRGB transfer functions as the standard writes them (IEC 61966-2-1),
// in double, and an 8-bit RGB triple that prints itself: the independent
// reference the image and render tests compare encoded pixels against.
#pragma once

#include <cmath>
#include <ostream>

namespace aam::testing {

/// Linear [0, 1] to sRGB [0, 1] (clamped).
inline double to_srgb(double v) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 1;
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
}

/// sRGB [0, 1] to linear.
inline double to_linear(double s) {
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

struct Rgb {
  int r, g, b;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};
inline std::ostream& operator<<(std::ostream& os, const Rgb& c) {
  return os << "(" << c.r << ", " << c.g << ", " << c.b << ")";
}

} // namespace aam::testing
