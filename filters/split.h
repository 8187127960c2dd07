// split — unified render vertices in the "pre-split" layout newer exporters
// write (TV_List as long as V_List, each TI: equal to its I:).
#pragma once

#include <aam/filter.h>

#include <cstddef>

namespace aam::filters {

struct SplitOptions {
  /// Split by the UV layers too, and write the pre-split texture layout.
  /// false: one vertex per distinct (position, normal) only; TV_List and the
  /// TI: streams stay as they are (they index TV_List, not V_List) — what an
  /// export with per-vertex normals (PLY) needs. Default: true.
  bool uv = true;
};

inline constexpr SplitOptions kSplitDefaults{};

struct SplitReport {
  size_t objects_split = 0;     ///< objects whose vertices were rebuilt
  size_t objects_skipped = 0;   ///< objects left alone: SKIN: Y (its per-vertex lines are opaque)
  size_t two_layer_objects = 0; ///< objects using both UV layers (TV_List twice as long as V_List)
  size_t vertices_before = 0, vertices_after = 0;     ///< V_List entries, all objects
  size_t tex_coords_before = 0, tex_coords_after = 0; ///< TV_List entries, all objects
};

/// Rebuilds every object's vertices as render vertices: one vertex per
/// distinct (position in every Full frame, per-vertex color when C_List has
/// one per vertex, normal, UV of layer 0, UV of layer 1) among the corners,
/// every group keeping its triangles (in order, with their smoothing masks)
/// and its TI: streams. Values compare as numbers (0.0 equals -0.0), so equal
/// vertices with different indices merge, and vertices no triangle uses are
/// dropped. Returns success, or Cancelled between objects (those before are
/// split, the rest unchanged; the document is valid).
///
/// Texture layout ("pre-split", which XVR loads without splitting): TV_List
/// holds as many entries as V_List and each TI: equals its I:. An object
/// whose groups use both UV layers cannot hold both in one TV_List at the
/// same index, so it gets layer 0 at TV[0..V) and layer 1 at TV[V..2V): a
/// layer-0 TI: equals its I:, a layer-1 TI: is I: + V (a valid file for any
/// reader; whether XVR then skips its own split is not documented). Streams
/// map to layers through texture_layer_of_stream(group_material(...)), the
/// reader's rule, so the file means the same. A corner whose group lacks a
/// layer counts as UV (0, 0) for it. An object without TI: lines gets an
/// empty TV_List.
///
/// Normals: when every non-empty group of an object has normal_indices
/// (from the normals filter), the normal is part of the vertex, and after
/// the split there is one normal per vertex and normal_indices equals I;
/// otherwise the object's normals are cleared (split does not compute them:
/// run normals first).
///
/// Objects with SKIN: Y are skipped and counted (the weight lines are kept
/// verbatim and their layout is unknown, so they could not follow the new
/// vertices); objects without triangles are left as they are.
///
/// `report` and `progress` can be null. Must: check_document(doc) is empty.
/// Cost: linear in corners, with one short list walk per corner (the render
/// vertices already made at that position): on make_large_mesh(1'000'000, 1)
/// after normals, one core, about 50 ms of computing and 75 to 100 ms with
/// the page faults of the new lists (see split.cpp). Scratch: 20 bytes per
/// render vertex and 20 to 36 per vertex.
Status split(Document& doc, const SplitOptions& options, SplitReport* report = nullptr,
             Progress* progress = nullptr);

} // namespace aam::filters
