// Where every scene triangle lies in the lightmap: its page, its chart and
// its layer-1 UVs. Made from kept UVs or from a generated atlas; read by the
// rasterizer, the bounces (light found at a hit point), the seam stitcher
// and the writer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aam::filters::baker {

/// One image of the bake.
struct Page {
  std::string file; ///< its file name, beside the output document
  uint32_t width = 0, height = 0;
};

struct Layout {
  std::vector<Page> pages;
  /// Per scene triangle: its page, its chart (ids global over pages) and
  /// its corners' UVs, u0 v0 u1 v1 u2 v2, in [0, 1].
  std::vector<int32_t> page;
  std::vector<uint32_t> chart;
  std::vector<float> uv;
  /// Per scene triangle: 1 when it is baked, 0 for a triangle without area
  /// in the world (it has UVs but no surface to light).
  std::vector<uint8_t> baked;
  uint32_t chart_count = 0;
};

/// The texel convention, the one place it is said: texel (x, y) of a W x H
/// page, row 0 at the top of the image, covers u in [x/W, (x+1)/W] and v in
/// [1 - (y+1)/H, 1 - y/H] (v grows upwards, as in 3ds Max, whose exporter
/// writes AAM's UVs, and OBJ). These give the continuous pixel position of
/// a UV.
inline float pixel_x(float u, uint32_t width) {
  return u * static_cast<float>(width);
}
inline float pixel_y(float v, uint32_t height) {
  return (1.0f - v) * static_cast<float>(height);
}

} // namespace aam::filters::baker
