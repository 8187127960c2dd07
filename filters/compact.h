// compact — the inverse of split: separate, minimal position, texture-vertex
// and normal lists.
#pragma once

#include <aam/filter.h>

#include <cstddef>

namespace aam::filters {

struct CompactOptions {
  /// Merge equal normals (Object::normals) and drop unused ones; false
  /// leaves the normals as they are. Default: true.
  bool normals = true;
};

inline constexpr CompactOptions kCompactDefaults{};

/// What a run did, summed over all objects. Per list, before = after +
/// merged + unused.
struct CompactReport {
  size_t vertices_before = 0, vertices_after = 0;
  size_t vertices_merged = 0; ///< equal (every frame, color) to a lower-index used vertex
  size_t vertices_unused = 0; ///< no triangle used them
  size_t tex_coords_before = 0, tex_coords_after = 0;
  size_t tex_coords_merged = 0, tex_coords_unused = 0;
  size_t normals_before = 0, normals_after = 0;
  size_t normals_merged = 0, normals_unused = 0;
  size_t objects_vertices_kept = 0; ///< SKIN: Y or a C_List not one color per vertex
};

/// Compacts every object in place; fills `report` if given.
///
/// Per object: used vertices that are equal in every Full frame and in their
/// per-vertex color (C_List with one color per vertex) merge onto the
/// lowest-index one; texture vertices with equal (u, v) and normals with
/// equal (x, y, z) likewise; then vertices, texture vertices and normals no
/// triangle uses are dropped. Values compare as numbers (0.0 equals -0.0).
/// The remaining items keep their order. No triangle is added, dropped or
/// reordered, and each keeps its corners' values, its smoothing mask and its
/// group (so its sub-material): only indices change. After `split` this
/// gives back separate lists as small as the values allow, e.g. the counts
/// the file had before the split when its lists held no duplicates.
///
/// Objects with SKIN: Y or a C_List not one color per vertex keep their
/// vertex list (counted in objects_vertices_kept); their texture vertices
/// and normals are still compacted.
///
/// Returns InvalidInput (document unchanged) for a document check_document
/// rejects; Cancelled when `progress` asks, with the objects done so far
/// compacted and the document valid.
///
/// Cost: linear in vertices, texture vertices, normals and corners (remap.h's
/// flat hash tables, one pass per Full frame); about 35 bytes of scratch per
/// item of the largest list. Deterministic.
///
/// report can be null.
/// progress can be null.
Status compact(Document& doc, const CompactOptions& options, CompactReport* report = nullptr,
               Progress* progress = nullptr);

} // namespace aam::filters
