// weld — merge coincident vertices and equal texture vertices, drop unused
// ones and degenerate triangles.
#pragma once

#include <aam/filter.h>

#include <cstddef>

namespace aam::filters {

struct WeldOptions {
  /// How close two vertices must be to merge, in percent of the diagonal of
  /// the document's bounding box (every vertex of every object in every Full
  /// frame, as stored). 0 merges only vertices whose positions are equal.
  /// Must be in 0..100. Default: 0.
  double tolerance = 0.0;
  /// Merge texture vertices with equal (u, v) (exactly equal; 0.0 equals
  /// -0.0). Default: true.
  bool merge_tex_coords = true;
  /// Drop degenerate triangles: a repeated vertex index after welding, or
  /// zero area (the three corners exactly collinear) in every frame.
  /// Default: true.
  bool remove_degenerate = true;
};

inline constexpr WeldOptions kWeldDefaults{};

/// What a run did, summed over all objects. Per list, before = after +
/// merged + unused.
struct WeldReport {
  /// The tolerance as a distance: diagonal * (tolerance / 100); 0 = exact.
  double tolerance_distance = 0;
  size_t vertices_before = 0, vertices_after = 0;
  size_t vertices_merged = 0; ///< vertices that joined a representative
  size_t vertices_unused = 0; ///< other vertices dropped: no kept triangle uses them
  size_t tex_coords_before = 0, tex_coords_after = 0;
  size_t tex_coords_merged = 0; ///< texture vertices equal to a lower-index used one
  size_t tex_coords_unused = 0; ///< texture vertices no kept triangle uses
  size_t normals_unused = 0;    ///< normals only dropped triangles used
  size_t triangles_before = 0, triangles_after = 0;
  size_t triangles_repeated_index = 0; ///< dropped: two corners on one vertex after welding
  size_t triangles_zero_area = 0;      ///< dropped: three distinct vertices, collinear in every frame
  size_t objects_vertices_kept = 0;    ///< SKIN: Y or a C_List not one color per vertex
};

/// Welds every object in place; fills `report` if given.
///
/// Vertices (only those some triangle uses; per object, in its own frame):
/// with tolerance 0, vertices equal in every Full frame merge (values compare
/// as numbers, 0.0 equals -0.0). With a tolerance, let d be the distance
/// above; two vertices are close in a frame when, in double precision from
/// their float coordinates, dx*dx + dy*dy + dz*dz <= d*d (dx = double(a.x) -
/// double(b.x), ...). In index order, each used vertex joins the lowest-index
/// earlier representative it is close to in every frame (and whose per-vertex
/// color is equal), else it becomes a representative itself. Representatives
/// keep their positions, so a vertex moves by at most d in each frame. The
/// relation is not transitive on purpose: a chain of close vertices does not
/// collapse into one. With d == 0 both rules agree.
///
/// Triangles, when remove_degenerate: a triangle whose corners (after
/// welding) repeat an index is dropped; so is one whose three corner
/// positions are exactly collinear (zero area, decided with exact arithmetic
/// on the stored floats, no epsilon) in every frame. Every triangle of
/// positive area in some frame is kept, however thin. Texture vertices are
/// then merged (merge_tex_coords) and vertices, texture vertices and normals
/// that no kept triangle uses are dropped; the order of the rest is kept.
/// Every Full frame and per-vertex colors follow the vertex remap; TI:
/// streams and normal_indices follow their triangles. Groups keep their ids
/// (so their sub-materials) even when they end up empty (cleanup removes
/// those).
///
/// Objects with SKIN: Y or a C_List not one color per vertex keep their
/// vertex list (counted in objects_vertices_kept); their triangles and
/// texture vertices are still processed.
///
/// Returns InvalidInput (document unchanged) for an option out of range or a
/// document check_document rejects; Cancelled when `progress` asks, with the
/// objects done so far welded and the document valid.
///
/// Cost: expected linear in vertices and triangles: a flat hash table
/// (tolerance 0) or a hash grid of cell 2d over frame 0 (8 cells per
/// vertex); the collinearity test is a floating-point filter with an exact
/// fallback only for nearly collinear triangles. About 64 ms per million
/// triangles at tolerance 0 and 100 ms with a tolerance on one core
/// (make_large_mesh). Extra memory about 35 bytes per vertex or texture
/// vertex (75 per vertex with a tolerance) and 1 per triangle of the largest
/// object. Deterministic: single-threaded, no clock.
///
/// report can be null.
/// progress can be null.
Status weld(Document& doc, const WeldOptions& options, WeldReport* report = nullptr,
            Progress* progress = nullptr);

} // namespace aam::filters
