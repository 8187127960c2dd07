// bake — the lighting map XVR draws (a material's `TS: Y` secondary
// texture, map channel 5, through UV layer 1), traced with Embree on every
// core: suns, point lights and a sky with its occlusion, interreflection,
// written as PNG pages beside the document and wired into its materials.
#pragma once

#include <aam/filter.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aam::filters {

/// Where the lightmap UVs (layer 1) come from.
enum class BakeUv : uint8_t {
  /// An object's own layer-1 UVs when they are valid for baking (every
  /// triangle has them, inside [0, 1], no two triangles of one image
  /// overlap), generated ones otherwise.
  Auto,
  /// The objects' own layer-1 UVs; a bake whose UVs are not valid fails,
  /// naming the object and the first problem.
  Keep,
  /// Generated for every object (the old layer-1 UVs are replaced).
  Generate,
};

struct BakeOptions {
  BakeUv uv = BakeUv::Auto;
  /// Page size in texels (square pages). Must be in 16..16384. Default 1024.
  int resolution = 1024;
  /// World units per texel of generated UVs, the same everywhere. 0
  /// (default): the smallest size at which the generated charts fit one
  /// page. Must be >= 0.
  double texel_size = 0;
  /// Texels between generated charts (and from the page border). Must be in
  /// 2..64. Default 2.
  int padding = 2;
  /// Degrees: generated charts are cut where the surface turns more than
  /// this (and along smoothing-group and material borders). Default 66.
  double chart_angle = 66;
  /// Suns, `DX,DY,DZ:E[:R,G,B][:ANGLE]`, several separated by ';'.
  std::string sun;
  /// Point lights, `X,Y,Z:I[:R,G,B][:RADIUS]`, several separated by ';'.
  std::string point;
  /// The radiance of a uniform sky, `R,G,B` ("" = none).
  std::string sky;
  /// A lights file (schema aamopt-lights/1; lights.h). "" = none.
  std::string lights;
  /// Hemisphere rays per texel for the sky's occlusion (and the test for
  /// texels inside geometry, and each bounce). 0: the sky is unoccluded and
  /// no texel is found inside geometry. Must be in 0..4096. Default 64.
  int ao = 64;
  /// Occluders farther than this (world units) do not shadow the sky. 0
  /// (default): any distance.
  double ao_distance = 0;
  /// Diffuse interreflections. Must be in 0..8. Default 0.
  int bounces = 0;
  /// N: N x N sub-samples per texel (stratified, jittered). Must be in
  /// 1..8. Default 2.
  int samples = 2;
  /// The edge-aware denoiser over the noisy part (sky, soft shadows,
  /// bounces). Default true.
  bool denoise = true;
  /// Texel values are multiplied by this before 8-bit sRGB encoding. Must
  /// be > 0. Default 1.
  double exposure = 1;
  /// Also write each page as Radiance .hdr with the linear values.
  bool hdr = false;
  /// The stem the pages are named after (kOutputNameParam: a plan sets it
  /// to the output's stem). Default "" = "lightmap".
  std::string output_name;
  /// Where the materials' `Tx:` images are looked up for the albedo of
  /// bounces (the input's directory; kInputDirectoryParam). "" = not read.
  std::string input_dir;
};

inline constexpr int kBakeMaxResolution = 16384;

struct BakeReport {
  size_t pages = 0;
  size_t charts = 0;
  double fill = 0;           ///< covered texels / texels of all pages
  double density_spread = 0; ///< max / min texel density over generated charts (1: all equal)
  double stretch = 0;        ///< L2 stretch of the generated UVs (1: no distortion)
  size_t overlaps = 0;       ///< overlapping UV triangle pairs in generated layers (0)
  size_t objects_kept = 0, objects_generated = 0; ///< whose layer-1 UVs were kept / generated
  size_t texels_baked = 0;                        ///< texels a triangle touches
  size_t texels_filled = 0; ///< of those, found inside geometry and filled from their chart
  uint64_t rays = 0;
  size_t seams = 0;                 ///< seam edges stitched
  double seam_error = 0;            ///< largest difference across a seam after stitching, in 8-bit steps
  double seam_error_unstitched = 0; ///< the same before stitching
  size_t materials_cloned = 0, materials_added = 0;
  size_t uv_streams_dropped = 0; ///< layer-0 UVs of groups whose material draws no Tx (unused)
  size_t objects_split = 0;      ///< on several pages: groups split by page, a new multi-material
  /// One JSON object per object (name, kept, pages, charts, fill, density
  /// spread, stretch, overlaps), as a JSON array text: the bake command's
  /// report embeds it.
  std::string objects_json;
  /// One line per texture that could not be used for albedo, "; "-joined.
  std::string notes;
  /// The pages (PNG, and .hdr with `hdr`): written beside the document.
  std::vector<FilterFile> files;
};

/// Bakes the lighting of frame 0 into lightmap pages and wires them into
/// the document: layer-1 texture vertices and `TI:` streams, a `TS: Y` block
/// per material (FN: `<output_name>_lm<page>.png` for generated UVs,
/// `<output_name>_lm_m<ID>[s<SUB>].png` per material with kept ones; `Ch: 5`,
/// `In: 1`, tiling 1, offsets 0), materials cloned per page where objects
/// sharing one land on different pages (`<name> [lm <page>]`), a white
/// material per page for objects without one. Everything else stays.
///
/// A texel holds irradiance (linear, not multiplied by the material's
/// colour): Σ E·max(0, n·l)·V over suns and point lights (1/d² falloff),
/// plus the sky times its cosine-weighted unoccluded fraction, plus the
/// bounces. Positions are world positions as stored; characters' objects in
/// their bind pose with their TM applied (geometry.h). With no light given,
/// a white sky (1, 1, 1): an ambient-occlusion bake.
///
/// Deterministic: the same bytes whatever the thread count. Returns
/// InvalidInput for a bad light or option, or (uv Keep) UVs not valid for
/// baking; IoError for a lights file that cannot be read; Cancelled.
Status bake(Document& doc, const BakeOptions& options, BakeReport* report = nullptr,
            Progress* progress = nullptr);

} // namespace aam::filters
