// Which texels a bake computes, and where on the surface each one looks:
// conservative rasterization of the layout's triangles in UV space, then
// N x N stratified, jittered sub-samples inside each texel, kept only where
// they fall inside a triangle.
#pragma once

#include "layout.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::filters::baker {

/// The triangles whose UV footprint touches each texel of one page
/// (conservatively: a texel square and a triangle that share any point,
/// however thin the triangle), in ascending scene-triangle order.
struct PageCover {
  uint32_t width = 0, height = 0;
  /// CSR: the triangles of texel i are triangles[first[i] .. first[i + 1]).
  std::vector<uint32_t> first;
  std::vector<uint32_t> triangles;

  bool covered(size_t texel) const { return first[texel + 1] > first[texel]; }
  size_t covered_count() const;
};

/// Rasterizes every triangle of `page`. Triangles with no UV area still
/// cover the texels their corners and edges pass through.
PageCover rasterize_page(const Layout& layout, uint32_t page);

/// A point on the surface a texel sees: a scene triangle and barycentric
/// coordinates (the point is (1-b1-b2) p0 + b1 p1 + b2 p2).
struct SurfaceSample {
  uint32_t triangle = 0;
  float b1 = 0, b2 = 0;
};

/// The sub-samples of texel (x, y) of a page: `samples` x `samples` cells,
/// each jittered by `jitter` (two numbers in [0, 1) per cell, so the caller
/// decides the random sequence), each kept when it falls inside one of the
/// texel's triangles (the first that holds it). When none falls inside (a
/// triangle thinner than the sub-sample spacing), the texel gets one
/// sample: the point of its first triangle nearest the texel's centre. The
/// barycentrics are pulled a hair inside the triangle, so a sample never
/// sits exactly on an edge shared with a wall it must not see through.
/// Returns the number written to `out` (at most samples^2, or 1).
size_t texel_samples(const Layout& layout, const PageCover& cover, uint32_t x, uint32_t y, int samples,
                     const float* jitter, SurfaceSample* out);

} // namespace aam::filters::baker
