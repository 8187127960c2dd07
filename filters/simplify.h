// simplify — quadric edge collapse that keeps what XVR renders: both UV
// layers, smoothing groups, materials and Full animation.
#pragma once

#include <aam/filter.h>

#include <cstddef>
#include <string>

namespace aam::filters {

enum class SimplifyScope : uint8_t {
  /// One error order for the whole scene: the targets apply to the scene's
  /// triangle total and each object keeps the share its geometry needs
  /// (objects whose collapses cost little give more triangles away).
  Scene,
  /// Each object on its own, the targets applied to it proportionally.
  Object,
};

struct SimplifyOptions {
  /// Keep this fraction of the triangles (0..1]. Default 0.5.
  double ratio = 0.5;
  /// Keep at most this many triangles (with scope Object: each object its
  /// proportional share). 0: no absolute target. Default 0.
  size_t target_triangles = 0;
  /// Never do a collapse whose quadric error (the square root of the plane
  /// and weighted UV terms per unit of the area merged: an RMS distance)
  /// exceeds this fraction of the document's bounding-box diagonal
  /// (document_diagonal). 0: no limit.
  /// Must be in 0..1. Default 0.
  double max_error = 0;
  /// Never move a vertex on an open border. Default false: open borders are
  /// feature lines (their vertices move only along them).
  bool lock_borders = false;
  /// Weight of texture layer 0 (Tx) and layer 1 (TS, the lightmap layer) in
  /// the error, per unit of UV against the diagonal. Seams are kept whatever
  /// the weights; the weights decide how much UV distortion inside a chart
  /// counts against geometric error. Must be >= 0. Default 1.
  double uv_weight = 1;
  double lightmap_weight = 1;
  /// Smoothing-group borders (masks sharing no bit, and the edges of mask-0
  /// faces, except between two coplanar mask-0 faces, which render alike)
  /// are feature lines. Default true; without SmGEnabled they never are.
  bool keep_smoothing = true;
  SimplifyScope scope = SimplifyScope::Scene;
};

inline constexpr SimplifyOptions kSimplifyDefaults{};

/// What a run did, summed over the objects simplified.
struct SimplifyReport {
  size_t triangles_before = 0, triangles_after = 0; ///< of the whole document
  size_t target = 0;                                ///< the triangle target for the objects simplified
  size_t vertices_before = 0, vertices_after = 0;   ///< V_List entries
  size_t tex_coords_before = 0, tex_coords_after = 0;
  /// The largest geometric collapse error, as a fraction of the diagonal:
  /// the RMS distance of the new vertex to the planes of the original faces
  /// it stands for (an estimate; `aamopt compare` measures).
  double error = 0;
  /// The largest quadric error (planes plus weighted UV terms), which ranks
  /// the collapses and which max_error limits.
  double quadric_error = 0;
  double diagonal = 0;
  size_t objects_simplified = 0;
  size_t objects_skipped = 0; ///< SKIN: Y or a C_List not one color per vertex: unchanged
  size_t feature_vertices = 0, locked_vertices = 0;
  size_t collapses = 0;
  size_t normals_dropped = 0;      ///< objects whose normals were cleared (run normals after)
  size_t degenerate_triangles = 0; ///< dropped: two corners at one position (in every frame)
  /// Feature edges by cause (see simplify_core's CoreStats): what holds the
  /// mesh when it stops above its target.
  size_t smoothing_edges = 0, region_edges = 0, seam_edges = 0, border_edges = 0, non_manifold_edges = 0;
  /// When the objects simplified end more than 10 % above their target: one
  /// sentence saying what stopped them (max_error, or the feature lines by
  /// cause, with the parameter that releases them where one does); else "".
  std::string limit;
};

/// Simplifies every object in place; fills `report` if given.
///
/// The stop: ratio and target_triangles give a triangle target (the smaller
/// one), max_error an error limit; whichever is reached first stops, or when
/// no valid collapse is left. The targets count the triangles of the objects
/// simplified (skipped objects keep theirs on top); with scope Object each
/// object gets its share of target_triangles, rounded (at least 1), so the
/// shares may sum to a little more. A collapse removes one or two
/// triangles: a target can be undershot by one.
///
/// What is kept: vertices at one position (in every Full frame) are one
/// vertex, whatever the exporter split; an edge is a feature line when it is
/// an open border, a UV seam of either layer (the corners' UVs differ across
/// it), a smoothing border, or a border between groups (so sub-materials);
/// vertices on a feature line move only along it, onto a neighbour on the
/// line, and junctions of feature lines (1 or 3 and more feature edges)
/// never move; a vertex where one line turns (a rectangle's corner) moves
/// only along the line, and only when the target leaves no cheaper collapse
/// (a max_error keeps it). A feature line that closes on itself (the
/// outline of a UV island, a hole) keeps at least three edges, so no island
/// vanishes. Vertices of more than 256 corners (pathological fans) never
/// move, nor do their neighbours. Every collapse keeps the
/// mesh manifold where it was (link condition) and no triangle turns by
/// more than about 78 degrees or degenerates, in any frame. Triangles keep
/// their group, smoothing mask and corner order; vertices that did not move
/// keep their positions and UVs bit for bit.
///
/// Full animation: one simplification for all frames (the errors of every
/// frame summed for the order, averaged for max_error and the reports), so
/// every frame keeps the same topology. Characters
/// (AAM_CHARACTER, AAM_AVATAR): always per object, in the object's own frame.
///
/// After it, V_List and TV_List are minimal (equal positions and equal UVs
/// shared, as compact leaves them); normals are cleared (run `normals`
/// after). Triangles with two corners at one position in every frame (no
/// area, no edge to collapse) are dropped and counted. Objects with SKIN: Y or a C_List not one color per
/// vertex are left unchanged and counted.
///
/// Returns InvalidInput (document unchanged) for an option out of range or a
/// document check_document rejects; Cancelled when `progress` asks, with the
/// document unchanged.
///
/// Deterministic: single-threaded, no clock; the same input and options give
/// the same output.
///
/// report can be null.
/// progress can be null.
Status simplify(Document& doc, const SimplifyOptions& options, SimplifyReport* report = nullptr,
                Progress* progress = nullptr);

} // namespace aam::filters
