// Seams: surface edges cut into two places of the lightmap (two charts, or
// two pages). Left alone, the two sides are baked independently and a line
// shows where they meet; stitching makes the texels along both sides agree.
#pragma once

#include "geometry.h"
#include "layout.h"
#include "page_image.h"

#include <cstdint>
#include <vector>

namespace aam::filters::baker {

/// One edge seen from its two triangles: side a runs from UV a0 to a1,
/// side b from b0 to b1, the same stretch of surface.
struct Seam {
  uint32_t page_a, page_b;
  float a0[2], a1[2], b0[2], b1[2];
};

/// Every edge exactly two baked triangles share (the same two world
/// positions, bit for bit) whose two sides have different UVs or pages and
/// the same smoothing normals at both ends (a smooth surface cut in two;
/// across a hard edge the light differs and is left so).
std::vector<Seam> find_seams(const BakeScene& scene, const Layout& layout);

/// Makes the bilinear lookups along both sides of every seam agree, by
/// moving the texels they read (a few Gauss-Seidel sweeps over samples a
/// half texel apart, seams in order). Texels away from seams are left
/// alone.
void stitch(const std::vector<Seam>& seams, std::vector<PageImage>* pages);

/// The largest difference across any seam, over the same samples, in
/// 8-bit sRGB steps of the encoded image (after `exposure`): what a viewer
/// of the lightmap would see as a line. 0 when there are no seams.
double seam_error(const std::vector<Seam>& seams, const std::vector<PageImage>& pages, double exposure);

} // namespace aam::filters::baker
