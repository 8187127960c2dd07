// simplify — see simplify.h for the contract. This file keeps the reasons;
// the collapse engine is simplify/simplify_core.{h,cpp}.
//
// Why an engine of our own: OpenMesh's Decimater (about 45k collapses/s
// here) and CGAL's edge collapse (about 1 s for 200k triangles) are far from
// meshoptimizer's speed, and neither knows two UV layers, smoothing groups or
// Full frames. meshoptimizer is fast, but its simplifier (0.18 in Debian)
// has no attribute quadrics, no optimal placement (it only moves a vertex
// onto a neighbour) and no notion of frames. The core is meshoptimizer's
// pass structure (rank every edge, sort, collapse in order while the
// neighbourhood is untouched) with Garland-Heckbert plane quadrics, optimal
// placement for interior vertices, Hoppe's attribute quadrics per wedge, and
// feature lines (see simplify_core.cpp).
//
// What this file does: turns objects into the core's arrays and back.
// - Wedges: one core vertex per distinct (position in every frame, per-vertex
//   color, UV of layer 0, UV of layer 1) at a corner, so exporters' splits
//   (pre-split layout, TI = I) and real seams look the same: a seam is
//   where the corners' UV values differ, never where indices merely do.
// - Layers: the group's TI: streams map to layers through its material
//   (texture_layer_of_stream); attributes are (u0, v0, u1, v1), or (u0, v0)
//   when no group uses layer 1.
// - Regions: every group of every object is a region, so group (and so
//   sub-material) borders are feature lines and triangles never leave their
//   group. Smoothing masks go in as they are (with SmGEnabled).
// - Scene scope: every object goes into one core call, with its own
//   component (objects never share vertices even where they touch), so one
//   error order covers the scene: an object whose collapses are cheap (a
//   dense flat floor) gives more triangles away than one whose collapses are
//   costly (a detailed statue) — the "share proportional to its error
//   budget" of the issue, without a search. Characters' objects live in
//   their own local frames, whose errors do not compare: they always run one
//   object at a time.
// - Back: the output wedges become a V_List and a TV_List, each minimised by
//   exact equality (as compact does), so unmoved vertices and UVs keep their
//   bits. Normals no longer match the triangles and are cleared.
#include "simplify.h"

#include "common/merge.h"
#include "common/remap.h"
#include "core_filters.h"
#include "simplify/simplify_core.h"
#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>
#include <aam/hash.h>

#include <aam/aamio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace aam::filters {

namespace {

namespace core = simplify_core;

/// Where a core triangle comes from.
struct FaceSource {
  uint32_t object, group, triangle;
};

/// The wedges of one object: per wedge its vertex (an I: index) and its
/// texture vertex per layer (kDropped: none), per corner its wedge.
struct ObjectWedges {
  std::vector<uint32_t> vertex;
  std::vector<std::array<uint32_t, 2>> tex;
  std::vector<uint32_t> corner; ///< groups in order, triangles in order, 3 per triangle
  bool layer[2] = {false, false};
};

ObjectWedges object_wedges(const Document& doc, const Object& o) {
  ObjectWedges w;
  size_t vclass_count = 0, tclass_count = 0;
  const std::vector<uint32_t> vclass = vertex_classes(o, true, true, &vclass_count);
  const std::vector<uint32_t> tclass = value_classes(o.tex_coords, &tclass_count);
  const size_t corners = o.triangle_count() * 3;
  w.corner.reserve(corners);

  // Distinct (vertex class, layer-0 class, layer-1 class) in a flat table.
  size_t capacity = 16;
  while (capacity < 2 * corners)
    capacity <<= 1;
  const size_t mask = capacity - 1;
  std::vector<uint32_t> table(capacity, kDropped);
  std::vector<std::array<uint32_t, 3>> keys;
  for (const Group& g : o.groups) {
    const std::array<int, 2> layer = stream_layers(doc, o, g);
    for (size_t t = 0; t < g.triangles.size(); ++t)
      for (int c = 0; c < 3; ++c) {
        const uint32_t v = g.triangles[t].v[static_cast<size_t>(c)];
        std::array<uint32_t, 2> tex = {kDropped, kDropped};
        for (size_t s = 0; s < 2; ++s)
          if (layer[s] >= 0) {
            tex[static_cast<size_t>(layer[s])] = g.tex[s][t][static_cast<size_t>(c)];
            w.layer[layer[s]] = true;
          }
        const std::array<uint32_t, 3> key = {vclass[v], tex[0] == kDropped ? kDropped : tclass[tex[0]],
                                             tex[1] == kDropped ? kDropped : tclass[tex[1]]};
        uint64_t h =
            mix64((uint64_t(key[0]) << 32 | key[1]) ^ mix64(uint64_t(key[2]) + 0x9E3779B97F4A7C15ull));
        for (size_t slot = h & mask;; slot = (slot + 1) & mask) {
          const uint32_t e = table[slot];
          if (e == kDropped) {
            table[slot] = static_cast<uint32_t>(keys.size());
            w.corner.push_back(static_cast<uint32_t>(keys.size()));
            keys.push_back(key);
            w.vertex.push_back(v);
            w.tex.push_back(tex);
            break;
          }
          if (keys[e] == key) {
            w.corner.push_back(e);
            break;
          }
        }
      }
  }
  return w;
}

/// The core's input for some objects of a document, and the way back.
struct Batch {
  std::vector<uint32_t> objects;
  std::vector<ObjectWedges> wedges; ///< parallel to objects
  std::vector<uint32_t> wedge_base; ///< first core vertex of each object
  size_t frames = 1, attributes = 0, vertices = 0, triangles = 0;
  std::vector<float> positions, attribute_values, weights;
  std::vector<uint32_t> indices, smoothing, region, component;
  std::vector<FaceSource> faces;
  std::vector<uint32_t> masks; ///< per face, its smoothing mask as stored (smoothing may be all 1)
};

Batch make_batch(const Document& doc, const std::vector<uint32_t>& objects, const SimplifyOptions& options) {
  Batch b;
  b.objects = objects;
  bool layer[2] = {false, false};
  for (uint32_t oi : objects) {
    b.wedges.push_back(object_wedges(doc, doc.objects[oi]));
    layer[0] = layer[0] || b.wedges.back().layer[0];
    layer[1] = layer[1] || b.wedges.back().layer[1];
  }
  b.frames = 1 + doc.objects[objects.front()].frame_positions.size();
  b.attributes = layer[1] ? 4 : (layer[0] ? 2 : 0);
  b.weights = {float(options.uv_weight), float(options.uv_weight), float(options.lightmap_weight),
               float(options.lightmap_weight)};
  b.weights.resize(b.attributes);
  for (const ObjectWedges& w : b.wedges) {
    b.wedge_base.push_back(static_cast<uint32_t>(b.vertices));
    b.vertices += w.vertex.size();
    b.triangles += w.corner.size() / 3;
  }

  b.positions.resize(b.frames * b.vertices * 3);
  b.attribute_values.assign(b.vertices * b.attributes, 0.0f);
  if (objects.size() > 1) b.component.resize(b.vertices);
  b.indices.reserve(b.triangles * 3);
  b.faces.reserve(b.triangles);
  b.smoothing.reserve(b.triangles);
  b.masks.reserve(b.triangles);
  b.region.reserve(b.triangles);
  const bool smoothing = options.keep_smoothing && doc.smoothing_groups_enabled;
  uint32_t region = 0;
  for (size_t k = 0; k < objects.size(); ++k) {
    const Object& o = doc.objects[objects[k]];
    const ObjectWedges& w = b.wedges[k];
    const uint32_t base = b.wedge_base[k];
    for (size_t i = 0; i < w.vertex.size(); ++i) {
      const size_t v = w.vertex[i];
      for (size_t f = 0; f < b.frames; ++f) {
        const Vec3& p = f == 0 ? o.positions[v] : o.frame_positions[f - 1][v];
        float* out = &b.positions[(f * b.vertices + base + i) * 3];
        out[0] = p.x;
        out[1] = p.y;
        out[2] = p.z;
      }
      for (size_t l = 0; l < 2 && 2 * l < b.attributes; ++l)
        if (w.tex[i][l] != kDropped) {
          const Vec2& uv = o.tex_coords[w.tex[i][l]];
          b.attribute_values[(base + i) * b.attributes + 2 * l] = uv.x;
          b.attribute_values[(base + i) * b.attributes + 2 * l + 1] = uv.y;
        }
      if (!b.component.empty()) b.component[base + i] = static_cast<uint32_t>(k);
    }
    size_t corner = 0;
    for (size_t gi = 0; gi < o.groups.size(); ++gi, ++region) {
      const Group& g = o.groups[gi];
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        for (int c = 0; c < 3; ++c)
          b.indices.push_back(base + w.corner[corner++]);
        b.faces.push_back({objects[k], static_cast<uint32_t>(gi), static_cast<uint32_t>(t)});
        b.smoothing.push_back(smoothing ? g.triangles[t].smoothing : 1u);
        b.masks.push_back(g.triangles[t].smoothing);
        b.region.push_back(region);
      }
    }
  }
  return b;
}

struct ProgressContext {
  Progress* progress;
  double start, span;
};

bool core_progress(void* context, double fraction) {
  const ProgressContext* c = static_cast<const ProgressContext*>(context);
  return !c->progress || c->progress->update(c->start + c->span * std::min(1.0, std::max(0.0, fraction)));
}

/// Rebuilds the batch's objects of `doc` from the core's result.
void rebuild(Document& doc, const Batch& b, const core::CoreResult& r, SimplifyReport& report) {
  const size_t m = r.vertex_count, k = b.attributes;
  // Output vertex -> its object (through its input wedge).
  std::vector<uint32_t> object_of(m);
  for (size_t i = 0; i < m; ++i) {
    const uint32_t w = r.vertex_source[i];
    const size_t slot = static_cast<size_t>(std::upper_bound(b.wedge_base.begin(), b.wedge_base.end(), w) -
                                            b.wedge_base.begin()) -
                        1;
    object_of[i] = static_cast<uint32_t>(slot);
  }
  // Local vertex numbers, in the order of first use by the object's triangles.
  std::vector<uint32_t> local(m, kDropped);
  std::vector<std::vector<uint32_t>> used(b.objects.size()); // local -> output vertex
  for (uint32_t v : r.indices)
    if (local[v] == kDropped) {
      std::vector<uint32_t>& list = used[object_of[v]];
      local[v] = static_cast<uint32_t>(list.size());
      list.push_back(v);
    }

  for (size_t slot = 0; slot < b.objects.size(); ++slot) {
    Object& o = doc.objects[b.objects[slot]];
    const ObjectWedges& w = b.wedges[slot];
    const std::vector<uint32_t>& verts = used[slot];
    const uint32_t base = b.wedge_base[slot];
    report.vertices_before += o.positions.size();
    report.tex_coords_before += o.tex_coords.size();
    if (!o.normals.empty()) ++report.normals_dropped;

    // Vertices: one per output wedge (merged by equal values below).
    const bool colors = o.colors && o.colors->size() == o.positions.size();
    std::vector<Vec3> positions(verts.size());
    std::vector<std::vector<Vec3>> frames(b.frames - 1, std::vector<Vec3>(verts.size()));
    std::vector<Color> new_colors(colors ? verts.size() : 0);
    for (size_t i = 0; i < verts.size(); ++i) {
      const uint32_t v = verts[i];
      for (size_t f = 0; f < b.frames; ++f) {
        const float* p = &r.positions[(f * m + v) * 3];
        (f == 0 ? positions[i] : frames[f - 1][i]) = {p[0], p[1], p[2]};
      }
      if (colors) new_colors[i] = (*o.colors)[w.vertex[r.vertex_source[v] - base]];
    }
    // Texture vertices: per output wedge and layer of the object.
    int layers = 0;
    int layer_slot[2] = {-1, -1};
    for (int l = 0; l < 2; ++l)
      if (w.layer[l]) layer_slot[l] = layers++;
    std::vector<Vec2> tex(verts.size() * static_cast<size_t>(layers));
    for (size_t i = 0; i < verts.size(); ++i)
      for (int l = 0; l < 2; ++l)
        if (layer_slot[l] >= 0) {
          const float* a = &r.attributes[verts[i] * k + 2 * static_cast<size_t>(l)];
          tex[i * static_cast<size_t>(layers) + static_cast<size_t>(layer_slot[l])] = {a[0], a[1]};
        }

    // Triangles, back into their groups in input order.
    std::vector<std::array<int, 2>> group_layers;
    for (Group& g : o.groups) {
      group_layers.push_back(stream_layers(doc, o, g));
      g.triangles.clear();
      g.tex[0].clear();
      g.tex[1].clear();
      g.normal_indices.clear();
    }
    o.normals.clear();
    for (size_t t = 0; t < r.face_source.size(); ++t) {
      const FaceSource& src = b.faces[r.face_source[t]];
      if (src.object != b.objects[slot]) continue;
      Group& g = o.groups[src.group];
      Triangle tri;
      tri.smoothing = b.masks[r.face_source[t]];
      std::array<uint32_t, 3> corner{};
      for (int c = 0; c < 3; ++c)
        corner[static_cast<size_t>(c)] = local[r.indices[3 * t + static_cast<size_t>(c)]];
      tri.v = corner;
      g.triangles.push_back(tri);
      const std::array<int, 2>& layer = group_layers[src.group];
      for (size_t s = 0; s < 2; ++s)
        if (layer[s] >= 0) {
          TexTriangle ti;
          for (size_t c = 0; c < 3; ++c)
            ti[c] = corner[c] * static_cast<uint32_t>(layers) + static_cast<uint32_t>(layer_slot[layer[s]]);
          g.tex[s].push_back(ti);
        }
    }
    o.positions = std::move(positions);
    o.frame_positions = std::move(frames);
    if (colors) o.colors = std::move(new_colors);
    o.tex_coords = std::move(tex);

    // Minimal lists: equal positions (and colors) share a vertex, equal UVs a
    // texture vertex.
    size_t count = 0;
    const std::vector<uint32_t> vclass = vertex_classes(o, true, true, &count);
    if (count != o.positions.size()) remap_vertices(o, vclass, count);
    const std::vector<char> tex_used = used_tex_coords(o);
    std::vector<Vec2> used_values;
    std::vector<uint32_t> used_index(o.tex_coords.size(), kDropped);
    for (size_t i = 0; i < o.tex_coords.size(); ++i)
      if (tex_used[i]) {
        used_index[i] = static_cast<uint32_t>(used_values.size());
        used_values.push_back(o.tex_coords[i]);
      }
    const std::vector<uint32_t> tclass = value_classes(used_values, &count);
    std::vector<uint32_t> tremap(o.tex_coords.size(), kDropped);
    for (size_t i = 0; i < o.tex_coords.size(); ++i)
      if (used_index[i] != kDropped) tremap[i] = tclass[used_index[i]];
    remap_tex_coords(o, tremap, count);

    report.vertices_after += o.positions.size();
    report.tex_coords_after += o.tex_coords.size();
    ++report.objects_simplified;
  }
}

size_t scaled_target(size_t triangles, size_t total, const SimplifyOptions& options) {
  size_t target = 0; // 0: no triangle target
  if (options.ratio > 0 && options.ratio < 1)
    target = static_cast<size_t>(std::llround(options.ratio * double(triangles)));
  else if (options.ratio >= 1)
    target = triangles;
  if (options.target_triangles > 0) {
    const size_t share = total == 0 ? 0
                                    : static_cast<size_t>(std::llround(double(options.target_triangles) *
                                                                       double(triangles) / double(total)));
    target = target == 0 ? share : std::min(target, share);
  }
  if (target == 0 && (options.ratio > 0 || options.target_triangles > 0)) target = 1;
  return target;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

} // namespace

namespace {

/// Why the objects simplified stopped more than 10 % above their target
/// (SimplifyReport::limit), or "".
std::string limit_text(const SimplifyReport& r, size_t after, bool error_limited, const SimplifyOptions& options) {
  if (r.target == 0 || double(after) <= 1.1 * double(r.target)) return {};
  if (error_limited)
    return "max_error " + number(options.max_error) + " refused the collapses that were left (raise max_error)";
  std::vector<std::string> causes;
  auto add = [&](size_t n, const std::string& what) {
    if (n > 0) causes.push_back(std::to_string(n) + " " + what);
  };
  add(r.smoothing_edges, "smoothing-border edges (keep_smoothing=false releases them)");
  add(r.seam_edges, "UV-seam edges (always kept)");
  add(r.region_edges, "group-border edges (sub-materials; always kept)");
  add(r.border_edges, std::string("open-border edges") + (options.lock_borders ? " (lock_borders=false lets them move along)" : ""));
  add(r.non_manifold_edges, "non-manifold edge sides (their ends never move)");
  std::string s = "no valid collapse was left: " + std::to_string(r.feature_vertices) + " vertices on feature lines and " +
                  std::to_string(r.locked_vertices) + " locked";
  for (size_t i = 0; i < causes.size(); ++i)
    s += (i == 0 ? "; feature lines: " : ", ") + causes[i];
  return s;
}

/// The rule across the targets, shared by simplify() and the filter's
/// parameter check (so `simplify:ratio=0` alone is a usage error).
std::string stop_rule(const SimplifyOptions& options) {
  if (options.ratio == 0.0 && options.target_triangles == 0 && options.max_error == 0.0)
    return "nothing would stop it: ratio, target_triangles and max_error are all 0 (give at least one)";
  return {};
}

} // namespace

Status simplify(Document& doc, const SimplifyOptions& options, SimplifyReport* report, Progress* progress) {
  if (!(options.ratio >= 0.0 && options.ratio <= 1.0))
    return Status::invalid("simplify: ratio must be in 0..1 (a fraction of the triangles), got " +
                           number(options.ratio));
  if (!(options.max_error >= 0.0 && options.max_error <= 1.0))
    return Status::invalid(
        "simplify: max_error must be in 0..1 (a fraction of the bounding-box diagonal), got " +
        number(options.max_error));
  if (!(options.uv_weight >= 0.0) || !(options.lightmap_weight >= 0.0) || !std::isfinite(options.uv_weight) ||
      !std::isfinite(options.lightmap_weight))
    return Status::invalid("simplify: uv_weight and lightmap_weight must be finite and >= 0");
  if (std::string problem = stop_rule(options); !problem.empty())
    return Status::invalid("simplify: " + problem);
  const std::string problem = check_document(doc);
  if (!problem.empty()) return Status::invalid("simplify: " + problem);

  SimplifyReport r;
  r.triangles_before = doc.triangle_count();
  r.diagonal = document_diagonal(doc);

  // Which objects, in which batches.
  std::vector<uint32_t> candidates;
  size_t total = 0;
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object& o = doc.objects[i];
    if (o.triangle_count() == 0) continue;
    if (!vertex_list_editable(o)) {
      ++r.objects_skipped;
      continue;
    }
    candidates.push_back(static_cast<uint32_t>(i));
    total += o.triangle_count();
  }
  const bool character = doc.header == Header::Character || doc.header == Header::Avatar;
  bool scene = options.scope == SimplifyScope::Scene && !character;
  for (uint32_t i : candidates)
    if (doc.objects[i].frame_positions.size() != doc.objects[candidates.front()].frame_positions.size())
      scene = false;
  std::vector<std::vector<uint32_t>> batches;
  if (scene && !candidates.empty())
    batches.push_back(candidates);
  else
    for (uint32_t i : candidates)
      batches.push_back({i});

  // Every batch is simplified before any object changes, so that a
  // cancelled run leaves the document as it was.
  std::vector<std::pair<Batch, core::CoreResult>> runs;
  size_t done = 0;
  bool error_limited = false;
  for (const std::vector<uint32_t>& objects : batches) {
    Batch b = make_batch(doc, objects, options);
    core::CoreMesh mesh;
    mesh.vertex_count = b.vertices;
    mesh.frame_count = b.frames;
    mesh.positions = b.positions.data();
    mesh.attribute_count = b.attributes;
    mesh.attributes = b.attributes ? b.attribute_values.data() : nullptr;
    mesh.indices = b.indices.data();
    mesh.index_count = b.indices.size();
    mesh.face_smoothing = b.smoothing.data();
    mesh.face_region = b.region.data();
    mesh.vertex_component = b.component.empty() ? nullptr : b.component.data();

    core::CoreOptions co;
    co.target_triangles = scaled_target(b.triangles, total, options);
    r.target += co.target_triangles;
    co.max_error = options.max_error > 0 ? options.max_error : 1.0;
    co.lock_borders = options.lock_borders;
    co.attribute_weights = b.attributes ? b.weights.data() : nullptr;
    co.diagonal = r.diagonal;
    ProgressContext pc{progress, total ? double(done) / double(total) : 0.0,
                       total ? double(b.triangles) / double(total) : 1.0};
    co.progress = core_progress;
    co.progress_context = &pc;
    core::CoreResult result = core::simplify_mesh(mesh, co);
    if (result.cancelled) return Status::cancelled("simplify: cancelled (the document is unchanged)");
    done += b.triangles;
    r.error = std::max(r.error, result.geometric_error);
    r.quadric_error = std::max(r.quadric_error, result.error);
    r.feature_vertices += result.stats.feature_vertices;
    r.locked_vertices += result.stats.locked_vertices;
    r.collapses += result.stats.collapses;
    r.degenerate_triangles += result.stats.degenerate_triangles;
    r.smoothing_edges += result.stats.smoothing_edges;
    r.region_edges += result.stats.region_edges;
    r.seam_edges += result.stats.seam_edges;
    r.border_edges += result.stats.border_edges;
    r.non_manifold_edges += result.stats.non_manifold_edges;
    error_limited = error_limited || result.stats.error_limited;
    // The core copied what it needs: the input arrays can go now.
    b.positions = {};
    b.attribute_values = {};
    b.indices = {};
    b.smoothing = {};
    b.region = {};
    b.component = {};
    runs.emplace_back(std::move(b), std::move(result));
  }
  for (const auto& [b, result] : runs)
    rebuild(doc, b, result, r);
  std::vector<char> simplified(doc.objects.size(), 0);
  for (uint32_t i : candidates)
    simplified[i] = 1;
  for (size_t i = 0; i < doc.objects.size(); ++i)
    if (!simplified[i]) {
      r.vertices_before += doc.objects[i].positions.size();
      r.vertices_after += doc.objects[i].positions.size();
      r.tex_coords_before += doc.objects[i].tex_coords.size();
      r.tex_coords_after += doc.objects[i].tex_coords.size();
    }
  r.triangles_after = doc.triangle_count();
  size_t simplified_after = 0;
  for (uint32_t i : candidates)
    simplified_after += doc.objects[i].triangle_count();
  r.limit = limit_text(r, simplified_after, error_limited, options);
  if (progress) progress->update(1.0);
  if (report) *report = r;
  return Status::success();
}

namespace {

std::string summary(const SimplifyOptions&, const SimplifyReport& r) {
  std::string s = std::to_string(r.triangles_before) + " -> " + std::to_string(r.triangles_after) +
                  " triangles (target " + std::to_string(r.target) + "), error " + number(r.error) +
                  " of the diagonal; " + std::to_string(r.feature_vertices) + " vertices on feature lines, " +
                  std::to_string(r.locked_vertices) + " locked";
  if (r.objects_skipped > 0)
    s += "; " + std::to_string(r.objects_skipped) + " object(s) unchanged (SKIN: Y or C_List)";
  if (r.degenerate_triangles > 0)
    s += "; " + std::to_string(r.degenerate_triangles) + " degenerate triangles dropped";
  if (r.normals_dropped > 0) s += "; normals cleared (run normals after)";
  if (!r.limit.empty()) s += "; above the target: " + r.limit;
  return s;
}

OutputValue error_distance(const SimplifyReport& r) {
  return r.error * r.diagonal;
}

} // namespace

const Filter& simplify_filter() {
  static const FilterBinding<SimplifyOptions, SimplifyReport> filter{
      {core_filters::kSimplify, "Simplify (quadric edge collapse)", FilterCategory::Remeshing,
       "Reduces the triangle count by quadric edge collapse with optimal vertex placement, keeping what XVR "
       "renders: UV seams of both layers, smoothing-group borders, group (sub-material) borders and open "
       "borders are feature lines whose vertices move only along them; no triangle flips and the mesh stays "
       "manifold where it was. Full animation is simplified once for all frames (errors summed), so every "
       "frame keeps the same topology; characters are simplified per object in their own frames. By default "
       "the targets apply to the scene total with one error order for all objects. Stops at the first of "
       "ratio, target_triangles and max_error. Normals are cleared (run normals after)."},
      ParamTable<SimplifyOptions>()
          .number(kRatioParam, &SimplifyOptions::ratio, "Ratio",
                  "Fraction of the triangles to keep (0..1; 0: no ratio target).", 0, 1)
          .integer(kTargetTrianglesParam, &SimplifyOptions::target_triangles, "Target triangles",
                   "Keep at most this many triangles (0: no absolute target).", 0, 4294967295)
          .number("max_error", &SimplifyOptions::max_error, "Maximum error",
                  "Never collapse where the quadric error (an RMS distance to the original faces, UV terms "
                  "included) would exceed this fraction of the bounding-box diagonal (0: no limit).",
                  0, 1)
          .flag("lock_borders", &SimplifyOptions::lock_borders, "Lock open borders",
                "Never move a vertex on an open border (otherwise it moves only along the border).")
          .number("uv_weight", &SimplifyOptions::uv_weight, "UV weight",
                  "Weight of texture layer 0 in the error, per UV unit against the diagonal (seams are kept "
                  "whatever the weight).",
                  0, 1e6)
          .number("lightmap_weight", &SimplifyOptions::lightmap_weight, "Lightmap UV weight",
                  "Weight of texture layer 1 (the lightmap layer) in the error, per UV unit against the "
                  "diagonal.",
                  0, 1e6)
          .flag("keep_smoothing", &SimplifyOptions::keep_smoothing, "Keep smoothing borders",
                "Treat smoothing-group borders (and the edges of flat mask-0 faces not coplanar with their "
                "neighbour) as feature lines (with SmGEnabled).")
          .choice(
              "scope", &SimplifyOptions::scope, "Scope",
              "scene: the targets apply to the scene total, one error order for all objects; object: each "
              "object on its own.",
              {{"scene", SimplifyScope::Scene}, {"object", SimplifyScope::Object}})
          .rule(stop_rule),
      OutputTable<SimplifyReport>()
          .count("triangles_before", &SimplifyReport::triangles_before,
                 "Triangles of the whole document before.")
          .count("triangles_after", &SimplifyReport::triangles_after,
                 "Triangles of the whole document after.")
          .count("target", &SimplifyReport::target, "The triangle target for the objects simplified.")
          .number("error", &SimplifyReport::error,
                  "The largest geometric collapse error, a fraction of the diagonal (an estimate; aamopt "
                  "compare measures).")
          .computed("error_distance", "error times the diagonal: the same as a distance.", error_distance)
          .number(
              "quadric_error", &SimplifyReport::quadric_error,
              "The largest quadric error (planes and weighted UV terms), which ranks the collapses and which "
              "max_error limits.")
          .count("vertices_before", &SimplifyReport::vertices_before, "V_List entries before.")
          .count("vertices_after", &SimplifyReport::vertices_after, "V_List entries after.")
          .count("tex_coords_before", &SimplifyReport::tex_coords_before, "TV_List entries before.")
          .count("tex_coords_after", &SimplifyReport::tex_coords_after, "TV_List entries after.")
          .count("objects_simplified", &SimplifyReport::objects_simplified, "Objects simplified.")
          .count("objects_skipped", &SimplifyReport::objects_skipped,
                 "Objects left unchanged: SKIN: Y, or a C_List not one color per vertex.")
          .count("feature_vertices", &SimplifyReport::feature_vertices,
                 "Vertices on feature lines (borders, UV seams, smoothing and group borders).")
          .count("locked_vertices", &SimplifyReport::locked_vertices, "Vertices that could not move.")
          .count("collapses", &SimplifyReport::collapses, "Edge collapses done.")
          .count("normals_dropped", &SimplifyReport::normals_dropped,
                 "Objects whose normals were cleared (run normals after).")
          .count("degenerate_triangles", &SimplifyReport::degenerate_triangles,
                 "Dropped: two corners at one position in every frame.")
          .count("smoothing_edges", &SimplifyReport::smoothing_edges,
                 "Feature edges between faces whose smoothing masks share no bit (not two flat faces).")
          .count("seam_edges", &SimplifyReport::seam_edges, "Feature edges on UV seams of either layer.")
          .count("region_edges", &SimplifyReport::region_edges, "Feature edges between groups or objects.")
          .count("border_edges", &SimplifyReport::border_edges, "Open-border edges.")
          .count("non_manifold_edges", &SimplifyReport::non_manifold_edges,
                 "Face sides on edges shared by three or more faces.")
          .text(kLimitOutput, &SimplifyReport::limit,
                "When the result is more than 10 % above its target: what stopped it and what would release "
                "it; empty otherwise."),
      simplify,
      summary};
  return filter;
}

} // namespace aam::filters
