// reorder — see reorder.h for the contract. This file keeps the reasons.
//
// Why: a GPU runs the vertex shader once per vertex that misses its small
// post-transform cache, and fetches vertex data faster when consecutive
// draws touch nearby memory. AAM exporters write triangles in modelling
// order (3ds Max: face creation order, often strips or scattered after
// edits) and vertices in creation order, so both are usually far from
// either optimum. meshoptimizer's two passes are the standard fix
// (gltfpack runs the same two): meshopt_optimizeVertexCache (Forsyth's
// linear-speed algorithm with a score table tuned for a 16-entry cache)
// on each draw call's index range, then meshopt_optimizeVertexFetchRemap
// (first use) over the whole vertex buffer.
//
// How it maps onto AAM:
// - A group is a draw call (one sub-material), so the cache pass runs per
//   group and triangles never leave their group: sub-materials and group
//   order are untouched. The cache pass sees only I: indices: they are the
//   render vertices in the pre-split layout (after `split`), and for files
//   with separate texture indices the position index is the best proxy the
//   file offers (the loader splits seam corners further, whatever we do).
// - meshoptimizer returns an index buffer, not a permutation, but the TI:
//   streams, normal indices and smoothing masks must move with their
//   triangles. The permutation is recovered by matching each output
//   triangle to an unused input triangle with the same corners (0.18 keeps
//   every triangle's corner order; a rotated match is accepted too, and the
//   input triangle's own first corner is kept). Identical triangles are
//   interchangeable: any matching keeps the set of triangles.
// - A group adopts the new order only when it strictly lowers the FIFO miss
//   count (meshopt_analyzeVertexCache, the same model the report uses).
//   The optimizer targets a cache model, not FIFO exactly, and on input
//   that is already well ordered (strips from an exporter, the output of
//   an earlier run) it can be a little worse: with the check, the reported
//   ACMR never rises and a second run changes no triangle order it cannot
//   improve.
// - Each group's indices are renumbered 0..n-1 in first-use order before
//   the meshoptimizer calls, so an object with many small groups does not
//   pay O(vertices) per group in meshoptimizer's tables. The optimizer uses
//   vertex ids only as keys, so its result does not depend on the numbering.
// - Vertex order is one permutation per object, applied through
//   filters::remap_vertices so every Full frame and per-vertex colors
//   follow. Unused vertices are kept, after the used ones: reorder is a pure
//   permutation, and dropping belongs to weld and compact. SKIN: Y objects
//   keep their vertex order because their weights are opaque lines that we
//   cannot renumber; a C_List of another size than V_List likewise (its
//   layout is undocumented).
// - Pre-split objects (TV_List = k x V_List, each TI: = I: + j x V) get the
//   vertex permutation on every block of texture vertices, so the layout
//   XVR loads without splitting survives. Other objects get texture vertices
//   in first-use order, corners in file order (I:, TI: 0, TI: 1).
//
// note: ACMR weighting. The report sums vertices transformed over all
// groups and divides by all triangles, i.e. the triangle-weighted mean of
// the per-group ACMRs; the cache is emptied between groups since each is a
// separate draw call. The cache size is 16 by default: the optimizer's table
// is tuned for 16 entries, meshoptimizer's demo and gltfpack report with 16,
// and it is at or below the post-transform caches of the GPUs XVR targets,
// so the figure is conservative. No warp or primitive-group limit is
// modelled, so the number depends on the order alone, not on a GPU.
#include "reorder.h"

#include "common/remap.h"
#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>

#include <meshoptimizer.h>

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <string>
#include <vector>

namespace aam::filters {

namespace {

constexpr uint32_t kNone = UINT32_MAX;

/// FIFO misses of a local index buffer (ids < local_count).
size_t fifo_misses(const std::vector<uint32_t>& indices, size_t local_count, int cache_size) {
  if (indices.empty()) return 0;
  return meshopt_analyzeVertexCache(indices.data(), indices.size(), local_count,
                                    static_cast<unsigned>(cache_size), 0, 0)
      .vertices_transformed;
}

/// The old triangle of each new one: output[j] is matched to an unused input
/// triangle with the same corners, in the same rotation if possible (one
/// lookup in the bucket of triangles starting at that corner), else rotated.
/// Returns false if some output triangle has no match (never for
/// meshoptimizer's output, which is a permutation of the input triangles).
bool recover_order(const std::vector<uint32_t>& input, const std::vector<uint32_t>& output,
                   size_t local_count, std::vector<uint32_t>& order) {
  const size_t n = input.size() / 3;
  // Triangles bucketed by their first corner (counting sort, stable).
  std::vector<uint32_t> start(local_count + 1, 0);
  for (size_t t = 0; t < n; ++t)
    ++start[input[3 * t] + 1];
  for (size_t v = 0; v < local_count; ++v)
    start[v + 1] += start[v];
  std::vector<uint32_t> bucket(n);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < n; ++t)
      bucket[fill[input[3 * t]]++] = static_cast<uint32_t>(t);
  }
  std::vector<char> used(n, 0);
  auto find = [&](uint32_t a, uint32_t b, uint32_t c) -> uint32_t {
    for (uint32_t k = start[a]; k < start[a + 1]; ++k) {
      const uint32_t t = bucket[k];
      if (!used[t] && input[3 * t + 1] == b && input[3 * t + 2] == c) return t;
    }
    return kNone;
  };
  order.resize(n);
  for (size_t j = 0; j < n; ++j) {
    const uint32_t a = output[3 * j], b = output[3 * j + 1], c = output[3 * j + 2];
    uint32_t t = find(a, b, c);
    if (t == kNone) t = find(b, c, a);
    if (t == kNone) t = find(c, a, b);
    if (t == kNone) return false;
    used[t] = 1;
    order[j] = t;
  }
  return true;
}

/// Builds a remap giving items in order of first use (use() in order);
/// finish() puts the items never used after the others, in their old order,
/// and counts the items that move.
class FirstUse {
public:
  explicit FirstUse(size_t count) : remap_(count, kNone) {}
  void use(uint32_t i) {
    if (remap_[i] == kNone) remap_[i] = next_++;
  }
  std::vector<uint32_t> finish(size_t* moved) {
    *moved = 0;
    for (size_t i = 0; i < remap_.size(); ++i) {
      if (remap_[i] == kNone) remap_[i] = next_++;
      *moved += remap_[i] != i;
    }
    return std::move(remap_);
  }

private:
  std::vector<uint32_t> remap_;
  uint32_t next_ = 0;
};

/// Whether the object is in the pre-split layout (see reorder.h): TV_List is
/// `*blocks` (1 or 2) times V_List and every TI: stream is its I: plus a
/// fixed multiple of the vertex count. False without any TI: stream.
bool is_pre_split(const Object& o, size_t* blocks) {
  const size_t nv = o.positions.size(), nt = o.tex_coords.size();
  if (nv == 0 || nt % nv != 0 || nt / nv < 1 || nt / nv > 2) return false;
  bool any = false;
  for (const Group& g : o.groups)
    for (const std::vector<TexTriangle>& stream : g.tex) {
      if (stream.empty()) continue;
      any = true;
      const uint32_t first = stream[0][0], base = g.triangles[0].v[0];
      if (first < base || (first - base) % nv != 0) return false;
      const uint32_t offset = first - base;
      for (size_t i = 0; i < stream.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (stream[i][k] != g.triangles[i].v[k] + offset) return false;
    }
  *blocks = nt / nv;
  return any;
}

/// Whether every normal index equals its I: index and there is one normal
/// per vertex (what a filter that computes per-vertex normals writes).
bool normals_aligned(const Object& o) {
  if (o.normals.empty() || o.normals.size() != o.positions.size()) return false;
  for (const Group& g : o.groups)
    for (size_t i = 0; i < g.normal_indices.size(); ++i)
      if (g.normal_indices[i] != g.triangles[i].v) return false;
  return true;
}

/// Index ranges and stream sizes, checked once so the meshoptimizer calls
/// and the remaps below can rely on them. "" when sound.
std::string check_object(const Object& o) {
  const size_t nv = o.positions.size(), nt = o.tex_coords.size(), nn = o.normals.size();
  for (const Group& g : o.groups) {
    const size_t n = g.triangles.size();
    for (const Triangle& t : g.triangles)
      for (uint32_t v : t.v)
        if (v >= nv) return "vertex index " + std::to_string(v) + " >= " + std::to_string(nv);
    for (const std::vector<TexTriangle>& stream : g.tex) {
      if (!stream.empty() && stream.size() != n) return "a TI: stream is not one entry per triangle";
      for (const TexTriangle& t : stream)
        for (uint32_t v : t)
          if (v >= nt) return "texture index " + std::to_string(v) + " >= " + std::to_string(nt);
    }
    if (!g.normal_indices.empty() && g.normal_indices.size() != n)
      return "normal indices are not one entry per triangle";
    for (const auto& t : g.normal_indices)
      for (uint32_t v : t)
        if (v >= nn) return "normal index " + std::to_string(v) + " >= " + std::to_string(nn);
  }
  return {};
}

struct Totals {
  size_t misses_before = 0, misses_after = 0;
};

/// Reorders one object (see the notes at the top). `proceed(n)` is called
/// after each group of n triangles; when it returns false the object is left
/// as it is (valid: only some groups reordered) and this returns false.
template <class Proceed>
bool reorder_object(Object& o, const ReorderOptions& options, Totals& totals, ReorderReport& r,
                    Proceed&& proceed) {
  const size_t nv = o.positions.size();
  size_t blocks = 0;
  const bool pre_split = is_pre_split(o, &blocks);
  const bool aligned = normals_aligned(o);

  // Per group: local numbering, cache statistics, optimized order.
  std::vector<uint32_t> local_of(nv, kNone), global_of, input, output, order;
  for (Group& g : o.groups) {
    const size_t n = g.triangles.size();
    if (n == 0) continue;
    r.triangles += n;
    input.resize(3 * n);
    global_of.clear();
    for (size_t t = 0; t < n; ++t)
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = g.triangles[t].v[k];
        if (local_of[v] == kNone) {
          local_of[v] = static_cast<uint32_t>(global_of.size());
          global_of.push_back(v);
        }
        input[3 * t + k] = local_of[v];
      }
    const size_t local_count = global_of.size();
    for (uint32_t v : global_of)
      local_of[v] = kNone; // ready for the next group
    const size_t before = fifo_misses(input, local_count, options.cache_size);
    totals.misses_before += before;
    size_t after = before;
    if (options.triangles && n >= 2) {
      output.resize(3 * n);
      meshopt_optimizeVertexCache(output.data(), input.data(), input.size(), local_count);
      const size_t optimized = fifo_misses(output, local_count, options.cache_size);
      const bool found = optimized < before && recover_order(input, output, local_count, order);
      assert(optimized >= before || found);
      if (found) {
        reorder_triangles(g, order);
        after = optimized;
        ++r.groups_reordered;
      } else {
        ++r.groups_kept;
      }
    }
    totals.misses_after += after;
    if (!proceed(n)) return false;
  }

  if (!options.vertices) return true;

  // Vertices: first use over the groups in order.
  const bool keep_vertices =
      o.skin.flag == Flag::Yes || (o.colors && o.colors->size() != nv && !o.colors->empty());
  std::vector<uint32_t> vertex_remap;
  if (keep_vertices) {
    ++r.objects_vertex_order_kept;
  } else if (nv > 0) {
    std::vector<uint32_t> all(3 * o.triangle_count());
    size_t at = 0;
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        for (uint32_t v : t.v)
          all[at++] = v;
    vertex_remap.assign(nv, kNone);
    uint32_t next = all.empty() ? 0u
                                : static_cast<uint32_t>(meshopt_optimizeVertexFetchRemap(
                                      vertex_remap.data(), all.data(), all.size(), nv));
    for (uint32_t& v : vertex_remap)
      if (v == kNone) v = next++; // unused: after the used ones, old order
    size_t moved = 0;
    for (size_t i = 0; i < nv; ++i)
      moved += vertex_remap[i] != i;
    r.vertices_moved += moved;
    if (moved == 0)
      vertex_remap.clear();
    else
      remap_vertices(o, vertex_remap, nv);
  }

  // Texture vertices: the same permutation per block, or first use.
  const size_t nt = o.tex_coords.size();
  if (pre_split) {
    if (!vertex_remap.empty()) {
      std::vector<uint32_t> tex_remap(nt);
      for (size_t b = 0; b < blocks; ++b)
        for (size_t i = 0; i < nv; ++i)
          tex_remap[b * nv + i] = static_cast<uint32_t>(b * nv + vertex_remap[i]);
      for (size_t i = 0; i < nt; ++i)
        r.tex_coords_moved += tex_remap[i] != i;
      remap_tex_coords(o, tex_remap, nt);
    }
  } else if (nt > 0) {
    FirstUse first(nt);
    for (const Group& g : o.groups) {
      const int streams = g.tex_stream_count();
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (int s = 0; s < streams; ++s)
          for (uint32_t v : g.tex[s][t])
            first.use(v);
    }
    size_t moved = 0;
    std::vector<uint32_t> tex_remap = first.finish(&moved);
    r.tex_coords_moved += moved;
    if (moved > 0) remap_tex_coords(o, tex_remap, nt);
  }

  // Normals: aligned ones stay aligned, others by first use.
  const size_t nn = o.normals.size();
  if (nn == 0) return true;
  if (aligned) {
    if (!vertex_remap.empty()) remap_normals(o, vertex_remap, nn);
  } else {
    FirstUse first(nn);
    for (const Group& g : o.groups)
      for (const auto& t : g.normal_indices)
        for (uint32_t v : t)
          first.use(v);
    size_t moved = 0;
    std::vector<uint32_t> normal_remap = first.finish(&moved);
    if (moved > 0) remap_normals(o, normal_remap, nn);
  }
  return true;
}

} // namespace

Status reorder(Document& doc, const ReorderOptions& options, ReorderReport* report, Progress* progress) {
  if (options.cache_size < 3 || options.cache_size > 256)
    return Status::invalid("reorder: cache_size must be in 3..256, got " +
                           std::to_string(options.cache_size));
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const std::string problem = check_object(doc.objects[i]);
    if (!problem.empty())
      return Status::invalid("reorder: objects[" + std::to_string(i) + "] (" + doc.objects[i].name +
                             "): " + problem);
  }

  ReorderReport r;
  r.cache_size = options.cache_size;
  Totals totals;
  const size_t total = doc.triangle_count();
  size_t done = 0;
  auto proceed = [&](size_t triangles) {
    done += triangles;
    return !progress || progress->update(total ? double(done) / double(total) : 1.0);
  };
  Status status;
  for (Object& o : doc.objects)
    if (!proceed(0) || !reorder_object(o, options, totals, r, proceed)) {
      status = Status::cancelled("reorder: cancelled");
      break;
    }
  if (r.triangles > 0) {
    r.acmr_before = double(totals.misses_before) / double(r.triangles);
    r.acmr_after = double(totals.misses_after) / double(r.triangles);
  }
  if (report) *report = r;
  return status;
}

namespace {

std::string summary(const ReorderOptions&, const ReorderReport& r) {
  char line[160];
  std::snprintf(line, sizeof line,
                "ACMR %.3f -> %.3f (FIFO %d) over %zu triangles; %zu group%s reordered, %zu vertices moved",
                r.acmr_before, r.acmr_after, r.cache_size, r.triangles, r.groups_reordered,
                r.groups_reordered == 1 ? "" : "s", r.vertices_moved);
  std::string s = line;
  if (r.objects_vertex_order_kept > 0)
    s += "; vertex order kept in " + std::to_string(r.objects_vertex_order_kept) +
         " object(s) (SKIN: Y or C_List)";
  return s;
}

} // namespace

const Filter& reorder_filter() {
  static const FilterBinding<ReorderOptions, ReorderReport> filter{
      {core_filters::kReorder, "Reorder for vertex cache and fetch", FilterCategory::Remeshing,
       "Reorders the triangles inside each group for the GPU's post-transform vertex cache "
       "(meshoptimizer's optimizeVertexCache; a group keeps its order unless the new one has fewer "
       "cache misses), then renumbers vertices in order of first use for fetch locality, with every "
       "Full frame, per-vertex colors, texture vertices and normals following. Nothing is added or "
       "removed and no triangle changes group or sub-material; the pre-split layout is kept. Reports "
       "the ACMR (vertices transformed per triangle in a FIFO cache) before and after."},
      ParamTable<ReorderOptions>()
          .flag("triangles", &ReorderOptions::triangles, "Reorder triangles",
                "Reorder the triangles inside each group for the vertex cache.")
          .flag("vertices", &ReorderOptions::vertices, "Reorder vertices",
                "Renumber vertices, texture vertices and normals in order of first use.")
          .integer(
              "cache_size", &ReorderOptions::cache_size, "Cache size",
              "Entries of the FIFO vertex cache that measures the ACMR and decides whether a new order is "
              "kept.",
              3, 256),
      OutputTable<ReorderReport>()
          .number("acmr_before", &ReorderReport::acmr_before,
                  "Vertices transformed per triangle before, in a FIFO of cache_size entries.")
          .number("acmr_after", &ReorderReport::acmr_after, "The same after.")
          .count("cache_size", &ReorderReport::cache_size, "The FIFO size measured with.")
          .count("triangles", &ReorderReport::triangles, "Triangles over all groups.")
          .count("groups_reordered", &ReorderReport::groups_reordered, "Groups whose triangle order changed.")
          .count("groups_kept", &ReorderReport::groups_kept,
                 "Non-trivial groups the optimizer did not improve.")
          .count("vertices_moved", &ReorderReport::vertices_moved, "Vertices whose index changed.")
          .count("tex_coords_moved", &ReorderReport::tex_coords_moved,
                 "Texture vertices whose index changed.")
          .count("objects_vertex_order_kept", &ReorderReport::objects_vertex_order_kept,
                 "Objects whose vertex order was kept (SKIN: Y, or a C_List not one color per vertex)."),
      reorder,
      summary};
  return filter;
}

} // namespace aam::filters
