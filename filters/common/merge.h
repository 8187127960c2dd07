// Merging equal items and dropping unused ones: the core that weld and
// compact share. An item's class (which items are equal) comes from
// remap.h's vertex_classes / value_classes; here a class becomes one
// representative (its lowest-index used item) and the lists are rebuilt
// through remap.h, so Full frames, per-vertex colors and every index stream
// move together.
#pragma once

#include "remap.h"

#include <aam/document.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace aam::filters {

/// Whether an object's vertex list may be merged, dropped or renumbered:
/// not with SKIN: Y (the per-vertex weight lines are kept verbatim and could
/// not follow) nor with a C_List whose size is not the vertex count (its
/// layout is unknown).
bool vertex_list_editable(const Object& object);

/// Which normals the groups' normal_indices use.
std::vector<char> used_normals(const Object& object);

/// Representatives of classes: for every used item i, rep[i] is the lowest
/// used index j with classes[j] == classes[i] (so rep[i] <= i, and
/// rep[rep[i]] == rep[i]); kDropped for unused items.
std::vector<uint32_t> class_representatives(const std::vector<uint32_t>& classes, size_t class_count,
                                            const std::vector<char>& used);

/// Number of items that are not their own representative (kDropped ones
/// excluded): the items a merge removes.
size_t merged_count(const std::vector<uint32_t>& rep);

/// The remap that puts every item onto its representative and drops the
/// representatives r with keep[r] == 0 (with every item that joined them):
/// kept representatives are numbered in index order. Items with rep ==
/// kDropped map to kDropped. `*kept` gets the new count.
/// Must: rep[i] <= i and rep[rep[i]] == rep[i] (class_representatives
/// gives that).
std::vector<uint32_t> merging_remap(const std::vector<uint32_t>& rep, const std::vector<char>& keep,
                                    size_t* kept);

/// What a merge step removed from one list.
struct MergeCounts {
  size_t merged = 0; ///< items that joined an equal, lower-index one
  size_t unused = 0; ///< other items dropped: no triangle used them
};

/// Merges the used vertices that are equal in every Full frame (and in their
/// per-vertex color) onto the lowest-index one, and drops the vertices no
/// triangle uses. Values compare as numbers (0.0 equals -0.0). Triangles are
/// kept (a merge can give a triangle a repeated index; dropping it is
/// weld's business). Must: vertex_list_editable(object).
MergeCounts merge_equal_vertices(Object& object);

/// The same for texture vertices and the TI: streams; with `merge` false,
/// only drops the unused ones.
MergeCounts merge_equal_tex_coords(Object& object, bool merge);

/// The same for Object::normals and Group::normal_indices.
MergeCounts merge_equal_normals(Object& object, bool merge);

} // namespace aam::filters
