// Index remapping shared by the filters: every change of an object's vertex,
// texture-vertex or normal lists goes through here, so Full frames, per-vertex
// colors and every index stream always move together.
#pragma once

#include <aam/document.h>

#include <cstdint>
#include <vector>

namespace aam::filters {

/// Marks an old index that has no new one (the item is dropped).
inline constexpr uint32_t kDropped = UINT32_MAX;

/// Rebuilds the vertex list: new vertex `remap[old]` takes old vertex `old`
/// (several old vertices may map to one new: the first one in old order gives
/// its position); `new_count` new vertices. Positions of every Full frame and
/// per-vertex colors (C_List with one color per vertex) follow; every `I:`
/// index is rewritten. Must: every index a triangle uses maps to a new one.
void remap_vertices(Object& object, const std::vector<uint32_t>& remap, size_t new_count);

/// The same for TV_List and the `TI:` streams.
void remap_tex_coords(Object& object, const std::vector<uint32_t>& remap, size_t new_count);

/// The same for Object::normals and Group::normal_indices.
void remap_normals(Object& object, const std::vector<uint32_t>& remap, size_t new_count);

/// Keeps the triangles of `group` whose `keep` flag is set, in order, with
/// their texture and normal index streams.
void keep_triangles(Group& group, const std::vector<char>& keep);

/// Reorders the triangles of `group`: new triangle i is old triangle order[i].
void reorder_triangles(Group& group, const std::vector<uint32_t>& order);

/// Which old indices the triangles use: used[i] != 0 for vertex i.
std::vector<char> used_vertices(const Object& object);
std::vector<char> used_tex_coords(const Object& object);

/// A remap that drops unused items and keeps the order of the rest; returns
/// the number kept in `*kept`.
std::vector<uint32_t> compacting_remap(const std::vector<char>& used, size_t* kept);

/// Classes of equal vertices: classes[v] == classes[w] exactly when vertices
/// v and w have the same frame-0 position and, with `every_frame`, the same
/// position in every Full frame, and, with `with_colors`, the same per-vertex
/// color (only when C_List has one color per vertex). Values compare as
/// numbers (0.0 equals -0.0), not as bits. Classes are numbered from 0 in the
/// order of their first vertex; `*count` gets their number.
/// Cost: one pass per frame over the vertices with a flat hash table (no node
/// allocation); 16 to 32 bytes of scratch per vertex (a table at most half
/// full) besides the result.
std::vector<uint32_t> vertex_classes(const Object& object, bool every_frame, bool with_colors, size_t* count);

/// Classes of equal values, as vertex_classes does for vertices: for texture
/// vertices (TV_List) and normals. classes[i] == classes[j] exactly when
/// values[i] and values[j] are equal as numbers (0.0 equals -0.0); classes
/// are numbered from 0 in the order of their first item; `*count` gets their
/// number. Cost: one pass with the same flat hash table.
std::vector<uint32_t> value_classes(const std::vector<Vec2>& values, size_t* count);
std::vector<uint32_t> value_classes(const std::vector<Vec3>& values, size_t* count);

/// Rebuilds the vertex list the other way round from remap_vertices: new
/// vertex i is a copy of old vertex `source[i]` (one old vertex may give
/// several new ones). Positions of every Full frame and per-vertex colors
/// follow. The triangles are not touched: the caller rewrites their indices.
/// Must: every source[i] < the old vertex count.
void gather_vertices(Object& object, const std::vector<uint32_t>& source);

} // namespace aam::filters
