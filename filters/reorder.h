// reorder — triangle order for the post-transform vertex cache and vertex
// order for fetch locality (meshoptimizer), with the ACMR before and after.
#pragma once

#include <aam/filter.h>

#include <cstddef>

namespace aam::filters {

struct ReorderOptions {
  /// Reorder the triangles inside each group for the vertex cache
  /// (meshopt_optimizeVertexCache). A group keeps its order unless the new
  /// one transforms strictly fewer vertices in the FIFO model below.
  /// Default: true.
  bool triangles = true;
  /// Then renumber vertices in order of first use over the object's groups
  /// (meshopt_optimizeVertexFetchRemap), every Full frame and per-vertex
  /// colors with them; texture vertices and normals follow the same way.
  /// Default: true.
  bool vertices = true;
  /// Entries of the FIFO cache that the ACMR is measured with (and that
  /// decides whether a group's new order is kept). 16 is the size
  /// meshoptimizer's optimizer is tuned for and the one its own tools report
  /// with. Must be in 3..256. Default: 16.
  int cache_size = 16;
};

inline constexpr ReorderOptions kReorderDefaults{};

/// What a run did. ACMR = vertices transformed per triangle (3 = no reuse,
/// about 0.5 is the limit for a regular grid), from meshopt_analyzeVertexCache
/// with a FIFO of `cache_size` entries and no warp or primitive-group limits,
/// the cache emptied at the start of every group (each group is its own draw
/// call), weighted by triangle count over every group of the document.
struct ReorderReport {
  double acmr_before = 0, acmr_after = 0;
  int cache_size = 0;
  size_t triangles = 0;                 ///< over all groups
  size_t groups_reordered = 0;          ///< groups whose triangle order changed
  size_t groups_kept = 0;               ///< non-trivial groups the optimizer did not improve
  size_t vertices_moved = 0;            ///< vertices whose index changed
  size_t tex_coords_moved = 0;          ///< texture vertices whose index changed
  size_t objects_vertex_order_kept = 0; ///< SKIN: Y or a C_List not one color per vertex
};

/// Reorders, in place, the triangles inside each group for the vertex cache,
/// then vertices for fetch locality; fills `report` if given.
///
/// A pure permutation: every list keeps its size and every triangle its
/// corners (position, texture and normal indices, smoothing mask, winding
/// and first corner), so the rendered surface is unchanged. Groups keep their
/// order and their ids, so no triangle changes sub-material. Vertices that no
/// triangle uses go after the used ones, in their old order (dropping them is
/// weld's and compact's job). The pre-split layout (TV_List a whole multiple
/// k of V_List, k in 1..2, and every TI: stream of each group its I: plus a
/// fixed multiple of the vertex count: what `split` writes and newer 3ds Max
/// exports) is kept: every block of texture vertices is permuted like the
/// vertices. Otherwise texture vertices go in order of first use in file
/// order (I:, then each TI: of a triangle). Normals aligned with the vertices
/// (one per vertex, each normal index equal to its I: index) stay aligned;
/// others go in order of first use.
///
/// Objects with `SKIN: Y` (per-vertex weights we keep verbatim) or a C_List
/// whose size is not the vertex count keep their vertex order (counted in
/// objects_vertex_order_kept); their triangles are still reordered.
///
/// Returns InvalidInput (document unchanged) for an option out of range or
/// an index out of range; Cancelled when `progress` asks, with the objects
/// done so far reordered and the document valid.
///
/// Cost: linear in triangles and vertices (meshoptimizer's optimizer
/// dominates); extra memory about 50 bytes per triangle of the largest
/// object. Deterministic: the same input gives the same output everywhere.
///
/// progress can be null.
/// report can be null.
Status reorder(Document& doc, const ReorderOptions& options, ReorderReport* report = nullptr,
               Progress* progress = nullptr);

} // namespace aam::filters
