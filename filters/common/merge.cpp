// Merging equal items and dropping unused ones (see merge.h).
//
// note: every step is one pass over the items plus one over the corners:
// the classes come from remap.h's flat hash table, the representative of a
// class is found with one array indexed by class, and merging and dropping
// are a single remap (merging_remap), so the corner indices are rewritten
// once per list, not once for the merge and again for the compaction.
#include "merge.h"

#include <cassert>

namespace aam::filters {

bool vertex_list_editable(const Object& object) {
  if (object.skin.flag == Flag::Yes) return false;
  if (object.colors && object.colors->size() != object.positions.size()) return false;
  return true;
}

std::vector<char> used_normals(const Object& object) {
  std::vector<char> used(object.normals.size(), 0);
  for (const Group& g : object.groups)
    for (const auto& t : g.normal_indices)
      for (uint32_t v : t)
        used[v] = 1;
  return used;
}

std::vector<uint32_t> class_representatives(const std::vector<uint32_t>& classes, size_t class_count,
                                            const std::vector<char>& used) {
  assert(classes.size() == used.size());
  std::vector<uint32_t> first(class_count, kDropped);
  std::vector<uint32_t> rep(classes.size(), kDropped);
  for (size_t i = 0; i < classes.size(); ++i) {
    if (!used[i]) continue;
    uint32_t& f = first[classes[i]];
    if (f == kDropped) f = static_cast<uint32_t>(i);
    rep[i] = f;
  }
  return rep;
}

size_t merged_count(const std::vector<uint32_t>& rep) {
  size_t n = 0;
  for (size_t i = 0; i < rep.size(); ++i)
    if (rep[i] != kDropped && rep[i] != i) ++n;
  return n;
}

std::vector<uint32_t> merging_remap(const std::vector<uint32_t>& rep, const std::vector<char>& keep,
                                    size_t* kept) {
  assert(rep.size() == keep.size());
  std::vector<uint32_t> remap(rep.size(), kDropped);
  uint32_t next = 0;
  for (size_t i = 0; i < rep.size(); ++i) {
    const uint32_t r = rep[i];
    if (r == kDropped) continue;
    assert(r <= i && rep[r] == r);
    if (r == i)
      remap[i] = keep[i] ? next++ : kDropped;
    else
      remap[i] = remap[r];
  }
  *kept = next;
  return remap;
}

namespace {

/// Representatives of the used items: merged by `classes` or, without a
/// merge, each item its own.
std::vector<uint32_t> representatives(const std::vector<uint32_t>* classes, size_t class_count,
                                      const std::vector<char>& used) {
  if (classes) return class_representatives(*classes, class_count, used);
  std::vector<uint32_t> rep(used.size(), kDropped);
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) rep[i] = static_cast<uint32_t>(i);
  return rep;
}

/// Every used item's representative is used (by the corners of its class).
std::vector<char> keep_representatives(const std::vector<uint32_t>& rep) {
  std::vector<char> keep(rep.size(), 0);
  for (uint32_t r : rep)
    if (r != kDropped) keep[r] = 1;
  return keep;
}

MergeCounts counts(size_t before, size_t after, const std::vector<uint32_t>& rep) {
  MergeCounts c;
  c.merged = merged_count(rep);
  c.unused = before - after - c.merged;
  return c;
}

} // namespace

MergeCounts merge_equal_vertices(Object& object) {
  assert(vertex_list_editable(object));
  const size_t n = object.positions.size();
  const std::vector<char> used = used_vertices(object);
  size_t class_count = 0;
  const std::vector<uint32_t> classes = vertex_classes(object, true, true, &class_count);
  const std::vector<uint32_t> rep = class_representatives(classes, class_count, used);
  size_t kept = 0;
  const std::vector<uint32_t> remap = merging_remap(rep, keep_representatives(rep), &kept);
  if (kept != n) remap_vertices(object, remap, kept); // a merge always drops one
  return counts(n, kept, rep);
}

MergeCounts merge_equal_tex_coords(Object& object, bool merge) {
  const size_t n = object.tex_coords.size();
  const std::vector<char> used = used_tex_coords(object);
  size_t class_count = 0;
  std::vector<uint32_t> classes;
  if (merge) classes = value_classes(object.tex_coords, &class_count);
  const std::vector<uint32_t> rep = representatives(merge ? &classes : nullptr, class_count, used);
  size_t kept = 0;
  const std::vector<uint32_t> remap = merging_remap(rep, keep_representatives(rep), &kept);
  if (kept != n) remap_tex_coords(object, remap, kept);
  return counts(n, kept, rep);
}

MergeCounts merge_equal_normals(Object& object, bool merge) {
  const size_t n = object.normals.size();
  const std::vector<char> used = used_normals(object);
  size_t class_count = 0;
  std::vector<uint32_t> classes;
  if (merge) classes = value_classes(object.normals, &class_count);
  const std::vector<uint32_t> rep = representatives(merge ? &classes : nullptr, class_count, used);
  size_t kept = 0;
  const std::vector<uint32_t> remap = merging_remap(rep, keep_representatives(rep), &kept);
  if (kept != n) remap_normals(object, remap, kept);
  return counts(n, kept, rep);
}

} // namespace aam::filters
