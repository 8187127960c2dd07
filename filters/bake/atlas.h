// bake/atlas — the lightmap UV layer (UV layer 1, the one XVR draws a
// material's `TS: Y` lighting map through) for the baker: charts cut from
// the surface, each parameterized with low distortion, scaled to one texel
// density and packed into square atlas pages; and the check that decides
// whether an object's existing layer-1 UVs can be kept (`--uv auto|keep`).
//
// Library-internal to the filters layer (the bake filter calls it); nothing
// here touches the document. CGAL stays inside bake/chart_param.cpp.
#pragma once

#include <aam/document.h>
#include <aam/filter.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aam::filters::baker {

/// How a chart is flattened (CGAL's Surface_mesh_parameterization, free
/// border both; fold-overs are repaired by the MVC post-processor).
enum class ChartMethod : uint8_t {
  Lscm, ///< least-squares conformal maps with two pinned vertices: one sparse solve
  Arap, ///< as-rigid-as-possible from an LSCM start: slower, a little less area distortion
};

struct AtlasOptions {
  /// Page size in texels (square pages). Must be in 16..16384. Default: 1024.
  int resolution = 1024;
  /// World units per texel (positions as stored; see make_atlas for
  /// characters), the same for every chart. Must be >= 0. 0 (default):
  /// derived, the smallest texel size (to 0.5 %) at which every chart of
  /// the document fits one page: searched from the size at which the charts'
  /// own area would cover 70 % of the page, by factors of 2 and then by
  /// bisection, never below the size at which the longest chart spans the
  /// page (long charts are cut when that is what stops it: make_atlas). The
  /// fill is then what the packing reaches (45 to 78 % on the real files
  /// with 700 triangles or more). When no size fits one page (so many charts
  /// that their padding alone fills it), the 70 % size, on several pages.
  double texel_size = 0;
  /// Texels left empty between the footprints of two charts and between a
  /// chart and the page border. Must be in 2..resolution/8. Default: 2 (the
  /// baker's dilation grows each chart one texel into it).
  int padding = 2;
  /// Degrees: an edge whose two triangles' normals differ by more than this
  /// cuts the charts. Must be in (0, 180). Default 66, measured on the real
  /// files (LSCM, max_stretch 1.02): there smoothing groups make most cuts,
  /// and from 60 to 89 degrees the charts change by 2 % and the mean fill by
  /// 0.7 points; below 60 the charts grow (30: +7 %). On the one file where
  /// the angle is the main cut (Suzanne, one smoothing group) 20, 30, 45,
  /// 60, 66, 75, 89 degrees give 323, 185, 114, 90, 77, 69, 76 charts at L2
  /// stretch 1.0000 .. 1.0042; 66 is the fewest charts before the stretch
  /// rises (1.0013, 1.0042 at 75). Right-angle edges are always cut. Without
  /// SmGEnabled this is the only crease: pass the normals' crease angle
  /// (45 by default) to keep every shading crease on a chart border.
  double chart_angle = 66;
  /// Default Lscm. On the real files (chart_angle 66, max_stretch 1.02)
  /// LSCM and ARAP give 4060 and 4077 charts, mean fill 56.3 and 56.5 %, RMS
  /// L2 stretch 1.0006 and 1.0008, in 0.33 and 1.9 s; ARAP is better on
  /// strongly curved charts (a hemisphere: L2 1.026 against 1.081) but 6x
  /// slower, which the 1M-triangle bake cannot afford.
  ChartMethod method = ChartMethod::Lscm;
  /// A parameterized chart whose L2 stretch, normalized to its own area
  /// (Sander et al.; 1 = isometric up to scale), exceeds this is split in
  /// two and each half parameterized again. Must be > 1. Default 1.02: the
  /// measure is blind to moderate area distortion (an LSCM hemisphere scores
  /// 1.08 with the texel density varying 3.3x between its 5 % and 95 %
  /// area quantiles), and 1.02 bounds that to about 2x (a sphere gives four
  /// charts at 1.6x) while the real files get at most 8 % more charts than
  /// at 1.1.
  double max_stretch = 1.02;
};

inline constexpr AtlasOptions kAtlasDefaults{};

/// A triangle of the document: the `triangle`-th `I:` of group `group` of
/// object `object` (indices into the vectors of the Document).
struct TriangleRef {
  uint32_t object = 0, group = 0, triangle = 0;
};

/// One chart: triangles of one object that share one piece of the page.
struct AtlasChart {
  uint32_t object = 0;
  /// Indices into Atlas::triangles, ascending. A chart of only degenerate
  /// triangles (zero area: a point) exists only for an object that has no
  /// other triangle.
  std::vector<uint32_t> triangles;
  uint32_t page = 0;
  /// The chart's footprint in texels: every texel (column x .. x+width-1,
  /// row y .. y+height-1) that one of its triangles can touch lies inside;
  /// `padding` texels around it belong to no other chart and are inside the
  /// page. Texel (i, j) covers u in [i, i+1] / resolution, v in [j, j+1] /
  /// resolution (row j counted from v = 0: the baker decides which image row
  /// that is).
  int x = 0, y = 0, width = 0, height = 0;
  /// Texel lengths per world length: 1 / texel_size, less when the chart
  /// had to be scaled down to fit a page.
  double texels_per_unit = 0;
  bool scaled_down = false;
  double surface_area = 0; ///< world area of its triangles
  double uv_area = 0;      ///< their area in texels (from the final UVs)
};

/// What a run made, for the report, over a scope: the whole atlas, or one
/// object (whose split, cut and sliver counters stay 0: they are counted for
/// the whole atlas only).
struct AtlasStats {
  size_t triangles = 0;
  size_t charts = 0;
  size_t pages = 0;          ///< pages holding a chart of the scope
  size_t covered_texels = 0; ///< texels a triangle touches (conservative rasterization)
  /// covered_texels / (pages * resolution^2). For one object: of the pages
  /// it uses (other objects' charts may share them).
  double fill = 0;
  /// max / min over charts of surface area per texel area; 1 when every
  /// chart has the atlas density (only scaled-down charts differ). Charts
  /// whose UV area the rounding to 2^-24 could change by more than 0.1 %
  /// (slivers a thousandth of a texel thin) are left out; 0 when that
  /// leaves none.
  double density_spread = 0;
  /// Sander's L2 stretch over the triangles, normalized so that an
  /// isometry up to the one atlas scale gives 1 (area-weighted RMS of the
  /// singular values); >= 1. 0 without triangles of positive area.
  double stretch_l2 = 0;
  /// The largest singular value over the triangles, normalized the same way.
  double stretch_linf = 0;
  /// Pairs of triangles on one page whose UV triangles intersect with
  /// positive area, counted exactly on the final UVs: 0 (the atlas repairs
  /// what rounding breaks, see slivers_collapsed).
  size_t overlaps = 0;
  /// Parameterizations that failed (CGAL refused the chart or folds
  /// remained after the MVC post-processor): each chart was split in two
  /// and its halves parameterized again. Never an error.
  size_t failed_parameterizations = 0;
  size_t post_processed = 0; ///< charts the MVC post-processor repaired
  /// Charts split for max_stretch, or for an overlap or a near contact of
  /// the chart with itself.
  size_t stretch_splits = 0;
  /// Pieces split before parameterizing: closed, not of genus 0, more than
  /// 16384 triangles, or normals beyond a hemisphere.
  size_t topology_splits = 0;
  size_t scaled_down_charts = 0; ///< larger than a page at texel_size: scaled down to fit
  /// With the default texel size: charts cut in two because their length
  /// alone bounded the scale (see AtlasOptions::texel_size).
  size_t long_chart_cuts = 0;
  /// Zero-area triangles (two corners at one position, or collinear to
  /// 1e-10 of their longest edge): their
  /// three corners map to one point of a chart that holds one of their
  /// vertices (they cover nothing).
  size_t degenerate_triangles = 0;
  /// Thin triangles that rounding to the output grid would have made overlap
  /// a neighbour: collapsed to a point instead. Almost always 0.
  size_t slivers_collapsed = 0;
};

struct Atlas {
  int resolution = 0;
  size_t pages = 0;
  double texel_size = 0; ///< world units per texel used (derived when the option was 0)
  /// Every triangle of the document, in document order (objects, groups,
  /// triangles); the vectors below are parallel to it.
  std::vector<TriangleRef> triangles;
  std::vector<uint32_t> triangle_page;  ///< page index
  std::vector<uint32_t> triangle_chart; ///< index into charts
  /// The three corners' layer-1 UVs, in [0, 1] of the triangle's page, in
  /// the order of the I: corners. Every value is a multiple of 2^-24 (exact
  /// in float), so tests and checks can use exact integer predicates.
  std::vector<std::array<Vec2, 3>> triangle_uv;
  std::vector<AtlasChart> charts;       ///< ordered by object, then by first triangle
  AtlasStats stats;                     ///< the whole atlas
  std::vector<AtlasStats> object_stats; ///< per object of the document
};

/// Makes the lightmap layout of every triangle of `doc` into `*out`.
///
/// Positions: frame 0 as stored; an object with a TM (characters) is scaled
/// by the TM's scale first (its rotation and translation change no area).
/// Positions are welded per object: equal coordinates (0.0 equals -0.0) are
/// one vertex, so exporters' seam duplicates do not cut charts.
///
/// Charts. Two triangles of an object sharing an edge (used by exactly these
/// two, in opposite directions: other edges always cut) are in one chart
/// unless (1) they are in different groups (a material border); (2) with
/// SmGEnabled, their smoothing masks share no bit (a smoothing border), or
/// both masks are 0 (flat faces) and they are not coplanar (normals within
/// 1 degree); (3) their normals differ by more than chart_angle. Each
/// connected piece is then parameterized with options.method and split in
/// two (regions grown from its two most different normals, refined like a
/// 2-means; from its two farthest triangles when the normals are within 10
/// degrees) for as long as it
/// - is closed, not of genus 0, has more than 16384 triangles or normals
///   more than 90 degrees from their mean (split before any solve:
///   AtlasStats::topology_splits);
/// - fails to parameterize, or keeps folds after the MVC post-processor
///   (failed_parameterizations);
/// - stretches more than max_stretch, overlaps itself, or comes within
///   2^-18 of the scene's diagonal of itself where it is not connected (a
///   T-junction of the mesh touches an edge: the rounding below could make
///   that an overlap) (stretch_splits).
/// A single triangle is laid out isometrically, so every chart ends valid:
/// nothing here fails for a mesh's shape. Zero-area triangles (two corners
/// at one position, or the three nearly collinear) are not charted: their
/// corners all map to one point, that of one of their vertices in a chart of
/// their object (or a point chart of their own when the object has nothing
/// else).
///
/// Layout. Every chart is rotated to the minimal-area bounding box of its
/// convex hull, scaled to 1 / texel_size texels per unit (the world area per
/// texel is equal for all charts) and packed with stb_rect_pack as the
/// rectangle of its footprint plus `padding`, standing (higher than wide),
/// one rectangle per call in decreasing height (or perimeter) order with the
/// best-fit (or bottom-left) skyline: the first of these four variants that
/// fits one page is used (else the one needing the fewest pages). Charts that
/// do not fit the first page go to a second, and so on. With an explicit
/// texel_size a chart larger than a page is scaled down to fit
/// (scaled_down_charts). With the default texel size, while the charts would
/// cover less than half the page, the charts longer than half a page are
/// cut in two across their long side (at the median of their triangles'
/// centroids, keeping their parameterization) as long as that raises the
/// scale by 2 % (long_chart_cuts): one long chart otherwise sets the scale
/// of all. Within its footprint a chart is centred (at least 0.005 texel from
/// the footprint's border). Finally the UVs are rounded to multiples of
/// 2^-24 and every page is checked for overlaps exactly; a triangle that the
/// rounding made overlap a neighbour (a sliver) is collapsed to a point
/// (slivers_collapsed).
///
/// Returns InvalidInput (out untouched) for an option out of range, an
/// index out of range in `doc`, or a texel_size so small that the charts'
/// rectangles alone would need more than 4096 pages; Cancelled when
/// `progress` asks. Deterministic:
/// the same document and options give the same bytes (single-threaded; no
/// hash-order or address dependence).
///
/// Cost, on the project's 2-core machine, one thread: the real files take
/// 3 to 110 ms (7.8k triangles in 2954 charts); a closed smooth sphere of
/// 1M triangles 17 s and 0.5 GB (88 LSCM solves of about 11k triangles);
/// make_large_mesh(1M) at 4096 (flat and mixed-mask regions: 400k charts)
/// 26 s and 0.6 GB, most of it stb's skyline (each packing probe costs
/// about the charts times the page width).
///
/// progress can be null.
Status make_atlas(const Document& doc, const AtlasOptions& options, Atlas* out, Progress* progress = nullptr);

/// Whether existing layer-1 UVs can be baked into.
struct LayerCheck {
  bool valid = false;
  /// When not valid, the first problem, one line: the object's name and the
  /// triangle(s) (group and triangle indices), e.g. `object "Box01":
  /// triangles 3 and 17 of group 0 overlap in UV layer 1`.
  std::string problem;
};

/// Whether `object`'s layer-1 UVs are valid for baking: every triangle has
/// them (its group has a TI: stream addressing layer 1: layer_stream in
/// aam/queries.h), every one is inside [0, 1] (finite), and no two triangles
/// that share one image overlap: their UV triangles' interiors do not
/// intersect (decided exactly on the stored floats; touching along an edge
/// or at a point is fine, zero-area UV triangles never overlap). With kept
/// UVs each material (sub-material: group_material) has its own lighting
/// map, so only triangles of one material are compared. Problems are looked
/// for in that order (every triangle's UVs, then overlaps), in document
/// order: the first overlap is the earliest triangle overlapping an earlier
/// one, with the earliest such.
LayerCheck check_layer1(const Document& doc, const Object& object);

/// The same over several objects together (indices into doc.objects): objects
/// whose groups use one material share its image, so their triangles are
/// compared with each other too. check_layer1(doc, {i}) equals
/// check_layer1(doc, doc.objects[i]).
LayerCheck check_layer1(const Document& doc, const std::vector<uint32_t>& objects);

} // namespace aam::filters::baker
