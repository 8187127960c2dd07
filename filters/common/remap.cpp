// Index remapping shared by the filters (see remap.h).
#include "remap.h"

#include <cassert>

namespace aam::filters {

namespace {

template <class T> std::vector<T> gather(const std::vector<T>& old, const std::vector<uint32_t>& remap, size_t n) {
  std::vector<T> out(n);
  std::vector<char> set(n, 0);
  for (size_t i = 0; i < old.size() && i < remap.size(); ++i) {
    uint32_t to = remap[i];
    if (to == kDropped || set[to]) continue;
    out[to] = old[i];
    set[to] = 1;
  }
  return out;
}

} // namespace

void remap_vertices(Object& object, const std::vector<uint32_t>& remap, size_t new_count) {
  assert(remap.size() == object.positions.size());
  const size_t old_count = object.positions.size();
  object.positions = gather(object.positions, remap, new_count);
  for (std::vector<Vec3>& frame : object.frame_positions) frame = gather(frame, remap, new_count);
  // note: C_List's layout is undocumented; a list with one color per vertex
  // is treated as per-vertex and follows, any other is left as read.
  if (object.colors && object.colors->size() == old_count) *object.colors = gather(*object.colors, remap, new_count);
  for (Group& g : object.groups)
    for (Triangle& t : g.triangles)
      for (uint32_t& v : t.v) {
        assert(remap[v] != kDropped);
        v = remap[v];
      }
}

void remap_tex_coords(Object& object, const std::vector<uint32_t>& remap, size_t new_count) {
  assert(remap.size() == object.tex_coords.size());
  object.tex_coords = gather(object.tex_coords, remap, new_count);
  for (Group& g : object.groups)
    for (auto& stream : g.tex)
      for (TexTriangle& t : stream)
        for (uint32_t& v : t) {
          assert(remap[v] != kDropped);
          v = remap[v];
        }
}

void remap_normals(Object& object, const std::vector<uint32_t>& remap, size_t new_count) {
  assert(remap.size() == object.normals.size());
  object.normals = gather(object.normals, remap, new_count);
  for (Group& g : object.groups)
    for (auto& t : g.normal_indices)
      for (uint32_t& v : t) {
        assert(remap[v] != kDropped);
        v = remap[v];
      }
}

namespace {
template <class T> void keep_items(std::vector<T>& v, const std::vector<char>& keep) {
  if (v.empty()) return;
  size_t out = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[out++] = v[i];
  v.resize(out);
}
template <class T> void permute(std::vector<T>& v, const std::vector<uint32_t>& order) {
  if (v.empty()) return;
  std::vector<T> out(order.size());
  for (size_t i = 0; i < order.size(); ++i) out[i] = v[order[i]];
  v = std::move(out);
}
} // namespace

void keep_triangles(Group& group, const std::vector<char>& keep) {
  assert(keep.size() == group.triangles.size());
  keep_items(group.triangles, keep);
  for (auto& stream : group.tex) keep_items(stream, keep);
  keep_items(group.normal_indices, keep);
}

void reorder_triangles(Group& group, const std::vector<uint32_t>& order) {
  assert(order.size() == group.triangles.size());
  permute(group.triangles, order);
  for (auto& stream : group.tex) permute(stream, order);
  permute(group.normal_indices, order);
}

std::vector<char> used_vertices(const Object& object) {
  std::vector<char> used(object.positions.size(), 0);
  for (const Group& g : object.groups)
    for (const Triangle& t : g.triangles)
      for (uint32_t v : t.v) used[v] = 1;
  return used;
}

std::vector<char> used_tex_coords(const Object& object) {
  std::vector<char> used(object.tex_coords.size(), 0);
  for (const Group& g : object.groups)
    for (const auto& stream : g.tex)
      for (const TexTriangle& t : stream)
        for (uint32_t v : t) used[v] = 1;
  return used;
}

std::vector<uint32_t> compacting_remap(const std::vector<char>& used, size_t* kept) {
  std::vector<uint32_t> remap(used.size(), kDropped);
  uint32_t next = 0;
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) remap[i] = next++;
  *kept = next;
  return remap;
}

} // namespace aam::filters
