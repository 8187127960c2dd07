// Index remapping shared by the filters (see remap.h).
#include "remap.h"

#include <cassert>
#include <cmath>
#include <cstring>

namespace aam::filters {

namespace {

template <class T>
std::vector<T> gather(const std::vector<T>& old, const std::vector<uint32_t>& remap, size_t n) {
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
  for (std::vector<Vec3>& frame : object.frame_positions)
    frame = gather(frame, remap, new_count);
  // note: C_List's layout is undocumented; a list with one color per vertex
  // is treated as per-vertex and follows, any other is left as read.
  if (object.colors && object.colors->size() == old_count)
    *object.colors = gather(*object.colors, remap, new_count);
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
  for (size_t i = 0; i < order.size(); ++i)
    out[i] = v[order[i]];
  v = std::move(out);
}
} // namespace

void keep_triangles(Group& group, const std::vector<char>& keep) {
  assert(keep.size() == group.triangles.size());
  keep_items(group.triangles, keep);
  for (auto& stream : group.tex)
    keep_items(stream, keep);
  keep_items(group.normal_indices, keep);
}

void reorder_triangles(Group& group, const std::vector<uint32_t>& order) {
  assert(order.size() == group.triangles.size());
  permute(group.triangles, order);
  for (auto& stream : group.tex)
    permute(stream, order);
  permute(group.normal_indices, order);
}

std::vector<char> used_vertices(const Object& object) {
  std::vector<char> used(object.positions.size(), 0);
  for (const Group& g : object.groups)
    for (const Triangle& t : g.triangles)
      for (uint32_t v : t.v)
        used[v] = 1;
  return used;
}

std::vector<char> used_tex_coords(const Object& object) {
  std::vector<char> used(object.tex_coords.size(), 0);
  for (const Group& g : object.groups)
    for (const auto& stream : g.tex)
      for (const TexTriangle& t : stream)
        for (uint32_t v : t)
          used[v] = 1;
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

namespace {

/// A class key: the class so far (0 for the first pass) and three values.
struct Key4 {
  uint32_t a, b, c, d;
  bool operator==(const Key4& o) const { return a == o.a && b == o.b && c == o.c && d == o.d; }
};

/// The bits of a float compared as a number: -0.0 gives the bits of 0.0.
uint32_t value_bits(float f) {
  f += 0.0f; // -0.0 + 0.0 == +0.0 (round to nearest)
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

uint64_t hash_key(const Key4& k) {
  uint64_t h = ((static_cast<uint64_t>(k.a) << 32) | k.b) * 0x9E3779B97F4A7C15ull;
  h ^= ((static_cast<uint64_t>(k.c) << 32) | k.d) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 32);
}

/// Numbers the distinct keys of items 0..n-1 in order of first occurrence.
/// note: open addressing with linear probing over a power-of-two table at
/// most half full. A slot holds the upper half of the key's hash and the
/// first item with that key (whose key is recomputed only when the hashes
/// match), so nothing is allocated per item and a new key costs one memory
/// access, which is prefetched 16 items ahead: the table is far larger than
/// the caches for big meshes, and waiting on each access would cost several
/// times the rest.
template <class KeyOf> std::vector<uint32_t> classify(size_t n, KeyOf key_of, size_t* count) {
  std::vector<uint32_t> classes(n);
  size_t capacity = 16;
  while (capacity < 2 * n)
    capacity <<= 1;
  const size_t mask = capacity - 1;
  std::vector<uint64_t> table(capacity, 0); // hash >> 32 << 32 | (item + 1); 0 = empty
  constexpr size_t kAhead = 16;
  uint64_t hashes[kAhead];
  for (size_t i = 0; i < n && i < kAhead; ++i) {
    hashes[i] = hash_key(key_of(i));
    __builtin_prefetch(&table[hashes[i] & mask]);
  }
  uint32_t next = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t h = hashes[i % kAhead];
    if (i + kAhead < n) {
      const uint64_t ahead = hash_key(key_of(i + kAhead));
      hashes[i % kAhead] = ahead;
      __builtin_prefetch(&table[ahead & mask]);
    }
    const uint64_t tag = h & 0xFFFFFFFF00000000ull;
    const Key4 k = key_of(i);
    for (size_t slot = h & mask;; slot = (slot + 1) & mask) {
      const uint64_t e = table[slot];
      if (e == 0) {
        table[slot] = tag | (i + 1);
        classes[i] = next++;
        break;
      }
      if ((e & 0xFFFFFFFF00000000ull) == tag) {
        const size_t first = static_cast<size_t>(e & 0xFFFFFFFFull) - 1;
        if (key_of(first) == k) {
          classes[i] = classes[first];
          break;
        }
      }
    }
  }
  *count = next;
  return classes;
}

} // namespace

std::vector<uint32_t> vertex_classes(const Object& object, bool every_frame, bool with_colors,
                                     size_t* count) {
  const size_t n = object.positions.size();
  const std::vector<Vec3>& p0 = object.positions;
  std::vector<uint32_t> classes = classify(
      n,
      [&](size_t i) {
        return Key4{0, value_bits(p0[i].x), value_bits(p0[i].y), value_bits(p0[i].z)};
      },
      count);
  // Refining can only split classes: once every vertex is alone, stop.
  if (every_frame)
    for (const std::vector<Vec3>& f : object.frame_positions) {
      if (*count == n) break;
      classes = classify(
          n,
          [&](size_t i) {
            return Key4{classes[i], value_bits(f[i].x), value_bits(f[i].y), value_bits(f[i].z)};
          },
          count);
    }
  if (with_colors && object.colors && object.colors->size() == n && *count != n) {
    const std::vector<Color>& c = *object.colors;
    classes = classify(
        n,
        [&](size_t i) {
          return Key4{classes[i], value_bits(c[i].r), value_bits(c[i].g), value_bits(c[i].b)};
        },
        count);
  }
  return classes;
}

std::vector<uint32_t> value_classes(const std::vector<Vec2>& values, size_t* count) {
  return classify(
      values.size(),
      [&](size_t i) {
        return Key4{0, value_bits(values[i].x), value_bits(values[i].y), 0};
      },
      count);
}

std::vector<uint32_t> value_classes(const std::vector<Vec3>& values, size_t* count) {
  return classify(
      values.size(),
      [&](size_t i) {
        return Key4{0, value_bits(values[i].x), value_bits(values[i].y), value_bits(values[i].z)};
      },
      count);
}

namespace {
template <class T> std::vector<T> pick(const std::vector<T>& old, const std::vector<uint32_t>& source) {
  std::vector<T> out(source.size());
  for (size_t i = 0; i < source.size(); ++i)
    out[i] = old[source[i]];
  return out;
}
} // namespace

void gather_vertices(Object& object, const std::vector<uint32_t>& source) {
  const size_t old_count = object.positions.size();
#ifndef NDEBUG
  for (uint32_t s : source)
    assert(s < old_count);
#endif
  object.positions = pick(object.positions, source);
  for (std::vector<Vec3>& frame : object.frame_positions)
    frame = pick(frame, source);
  // note: as in remap_vertices, only a C_List with one color per vertex follows.
  if (object.colors && object.colors->size() == old_count) *object.colors = pick(*object.colors, source);
}

} // namespace aam::filters
