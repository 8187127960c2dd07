// A page of linear RGB values and its bilinear lookup, in the texel
// convention of layout.h (the lookup XVR's texture unit does).
#pragma once

#include "layout.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::filters::baker {

struct PageImage {
  uint32_t width = 0, height = 0;
  std::vector<float> rgb; ///< 3 floats per texel, row 0 at the top

  PageImage() = default;
  PageImage(uint32_t w, uint32_t h) : width(w), height(h), rgb(3 * static_cast<size_t>(w) * h, 0.0f) {}
  float* at(size_t texel) { return rgb.data() + 3 * texel; }
  const float* at(size_t texel) const { return rgb.data() + 3 * texel; }
};

/// The four texels a bilinear lookup at (u, v) reads and their weights
/// (clamped at the page's border).
struct Bilinear {
  size_t texel[4];
  float weight[4];
};

inline Bilinear bilinear(uint32_t width, uint32_t height, float u, float v) {
  const float px = pixel_x(u, width) - 0.5f, py = pixel_y(v, height) - 0.5f;
  const float fx = std::floor(px), fy = std::floor(py);
  const float tx = px - fx, ty = py - fy;
  auto cx = [&](float x) { return static_cast<size_t>(std::clamp<float>(x, 0.0f, width - 1.0f)); };
  auto cy = [&](float y) { return static_cast<size_t>(std::clamp<float>(y, 0.0f, height - 1.0f)); };
  const size_t x0 = cx(fx), x1 = cx(fx + 1), y0 = cy(fy), y1 = cy(fy + 1);
  return {{y0 * width + x0, y0 * width + x1, y1 * width + x0, y1 * width + x1},
          {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty}};
}

inline void sample(const PageImage& image, float u, float v, float out[3]) {
  const Bilinear b = bilinear(image.width, image.height, u, v);
  for (int c = 0; c < 3; ++c) {
    out[c] = 0;
    for (int k = 0; k < 4; ++k)
      out[c] += b.weight[k] * image.rgb[3 * b.texel[k] + c];
  }
}

} // namespace aam::filters::baker
