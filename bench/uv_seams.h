// Broken UV seams: does a simplified mesh keep the UV charts of its input,
// in each of the two UV layers? Used by bench_simplify (see bench/README.md,
// "Broken seams").
//
// Definitions, per UV layer k (0 = primary `Tx`, 1 = lighting map `TS`,
// mapped from the TI: streams with texture_layer_of_stream), for an input
// object and its simplification (objects matched by index):
//
// - A corner's UV is tex_coords[TI index] of the stream holding layer k.
// - Input charts: the input's triangles, joined across every edge (two
//   triangles sharing both end positions, by value) on which they have the
//   same UVs at both ends. A chart's UV triangles map its part of UV space
//   back onto the input surface (barycentric interpolation): the texture map.
// - An output corner lies in chart C when its UV is in one of C's UV
//   triangles, within a tolerance of 1e-5 of the layer's UV box diagonal, or
//   when the nearest of C's UV triangles is within half the input's mean UV
//   edge length of the layer (a UV moved along a jagged chart border). Its
//   preimage is that UV's point on the input surface through C's map.
//
// Broken seams, the count whose goal is 0, is the sum of:
// - straddling triangles: output triangles whose three corners lie in no
//   common chart (a seam collapsed across, so one triangle samples two
//   charts, or a UV left the atlas);
// - torn vertices: output vertices (output positions, by value) whose
//   corners' preimages, taken in each corner's triangle's common chart, are
//   more than `tolerance` apart: the two sides of a seam (or two corners
//   inside one chart, where the input had no seam) show different points of
//   the texture where they meet. `tolerance` is a fraction of the input's
//   mean edge length (default 1 %). A kept seam vertex with the input's own
//   wedges has preimages equal to its position on every side: gap 0.
//
// Also reported, not part of the goal: input and output seam vertices
// (positions with two or more distinct UVs in the layer) and the texture
// deviation, |preimage - corner position| over the output corners, as a
// fraction of the input's bounding-box diagonal.
#pragma once

#include <aam/document.h>

#include <cstddef>
#include <string>
#include <vector>

namespace aam::bench {

struct SeamLayerReport {
  int layer = 0;
  size_t input_seam_vertices = 0;  ///< input positions with >= 2 UVs in the layer
  size_t output_seam_vertices = 0; ///< the same in the output
  size_t input_charts = 0;
  size_t output_corners = 0; ///< output corners with a UV in this layer
  size_t straddling_triangles = 0;
  size_t torn_vertices = 0;
  double max_gap = 0;        ///< largest preimage gap at one vertex, fraction of the mean input edge length
  double max_deviation = 0;  ///< largest |preimage - position|, fraction of the input's diagonal
  double mean_deviation = 0; ///< mean of the same over the output corners
  size_t broken() const { return straddling_triangles + torn_vertices; }
};

struct SeamReport {
  std::vector<SeamLayerReport> layers; ///< the layers the input has, in order
  double tolerance = 0;                ///< as given: fraction of the mean input edge length
  std::string error;                   ///< why nothing could be compared, or ""
  size_t broken() const {
    size_t n = 0;
    for (const SeamLayerReport& l : layers)
      n += l.broken();
    return n;
  }
};

/// Compares `output` (a simplification of `input`) with `input` as above.
/// Must: both have the same number of objects, object i of the output
/// coming from object i of the input. Cost: O(corners) plus a grid lookup
/// per output corner.
SeamReport count_broken_seams(const Document& input, const Document& output, double tolerance = 0.01);

} // namespace aam::bench
