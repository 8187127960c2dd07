// Random numbers and directions for the bake, counter-based: the n-th
// number of a texel is a hash of (page, texel, purpose, n), so a texel's
// sequence never depends on which thread computes it or in what order.
#pragma once

#include <cmath>
#include <cstdint>

namespace aam::filters::baker {

/// A 32-bit hash of four words (the "lowbias32" finalizer chained over
/// them): well mixed, cheap, and the same on every machine.
inline uint32_t hash_words(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  auto mix = [](uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
  };
  uint32_t h = mix(a + 0x9e3779b9U);
  h = mix(h ^ (b + 0x85ebca6bU));
  h = mix(h ^ (c + 0xc2b2ae35U));
  return mix(h ^ (d + 0x27d4eb2fU));
}

/// A uniform number in [0, 1) from a hash (its top 24 bits).
inline float unit_float(uint32_t h) {
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

/// What a texel's random numbers are for (the third hash word).
enum class Purpose : uint32_t { Jitter = 1, Rotation = 2, SoftLight = 3, Bounce = 4 };

/// The random numbers of one texel.
struct TexelRandom {
  uint32_t page, texel;
  float operator()(Purpose purpose, uint32_t n) const {
    return unit_float(hash_words(page, texel, static_cast<uint32_t>(purpose), n));
  }
};

/// Van der Corput's radical inverse in base 2: the second coordinate of
/// the Hammersley set (i / n, radical_inverse(i)).
inline float radical_inverse(uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x55555555U) << 1) | ((i & 0xaaaaaaaaU) >> 1);
  i = ((i & 0x33333333U) << 2) | ((i & 0xccccccccU) >> 2);
  i = ((i & 0x0f0f0f0fU) << 4) | ((i & 0xf0f0f0f0U) >> 4);
  i = ((i & 0x00ff00ffU) << 8) | ((i & 0xff00ff00U) >> 8);
  return static_cast<float>(i) * 2.3283064365386963e-10f;
}

struct Dir {
  double x, y, z;
};

inline double dot(const Dir& a, const Dir& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/// Two unit vectors that make an orthonormal frame with unit `n` (Duff et
/// al., "Building an orthonormal basis, revisited").
inline void frame(const Dir& n, Dir* t, Dir* b) {
  const double s = std::copysign(1.0, n.z);
  const double a = -1.0 / (s + n.z);
  const double c = n.x * n.y * a;
  *t = {1.0 + s * n.x * n.x * a, s * c, -s * n.x};
  *b = {c, s + n.y * n.y * a, -n.y};
}

/// The direction of (u1, u2) in [0,1)^2 on the hemisphere around unit `n`,
/// cosine-weighted (Malley: a uniform point of the disk, lifted).
inline Dir cosine_direction(const Dir& n, double u1, double u2) {
  constexpr double kTwoPi = 6.283185307179586;
  const double r = std::sqrt(u1), phi = kTwoPi * u2;
  const double x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0, 1.0 - u1));
  Dir t, b;
  frame(n, &t, &b);
  return {x * t.x + y * b.x + z * n.x, x * t.y + y * b.y + z * n.y, x * t.z + y * b.z + z * n.z};
}

/// A direction uniform in solid angle inside the cone of half-angle
/// `angle` (radians) around unit `axis`.
inline Dir cone_direction(const Dir& axis, double angle, double u1, double u2) {
  constexpr double kTwoPi = 6.283185307179586;
  const double cos_t = 1.0 - u1 * (1.0 - std::cos(angle));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t)), phi = kTwoPi * u2;
  Dir t, b;
  frame(axis, &t, &b);
  const double x = sin_t * std::cos(phi), y = sin_t * std::sin(phi);
  return {x * t.x + y * b.x + cos_t * axis.x, x * t.y + y * b.y + cos_t * axis.y,
          x * t.z + y * b.z + cos_t * axis.z};
}

/// A point uniform on the unit sphere.
inline Dir sphere_point(double u1, double u2) {
  constexpr double kTwoPi = 6.283185307179586;
  const double z = 1.0 - 2.0 * u1, r = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = kTwoPi * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

} // namespace aam::filters::baker
