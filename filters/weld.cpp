// weld — see weld.h for the contract. This file keeps the reasons.
//
// Why these rules:
// - Exporters write one vertex per (position, face corner) or split vertices
//   along UV seams and material borders, so equal positions are common and
//   merging them is lossless (the texture indices are separate in AAM).
//   Tolerance 0 therefore merges equal positions only, as an equivalence:
//   remap.h's vertex_classes (a flat hash table on the value bits, -0.0 as
//   0.0, refined frame by frame) shared with compact and normals.
// - A tolerance merge is not an equivalence (a chain of points 0.6 d apart
//   would otherwise collapse to one point), so it needs an order: in index
//   order a vertex joins the lowest-index earlier representative within d in
//   every frame, or becomes a representative; representatives never move.
//   This is MeshLab's "merge close vertices" idea made deterministic and
//   checkable: a brute-force O(n^2) loop over the same rule gives the same
//   answer, which the tests compare. Only vertices some triangle uses take
//   part, so invisible data (unused vertices) never pulls visible vertices
//   together.
// - Full animation: a vertex that touches another in the rest pose but
//   leaves it later (a mouth opening) must stay separate, so closeness is
//   required in every frame, and a triangle is zero-area only if it is in
//   every frame.
// - Per-vertex colors (C_List) have no index of their own: merging two
//   vertices of different colors would change the rendering, so colors must
//   be equal too. SKIN: Y weights are opaque per-vertex lines: such objects
//   keep their vertex list.
//
// Zero area, conservatively: a triangle is dropped only when its three
// corners are exactly collinear (or coincide) in every frame, decided on the
// stored floats without an epsilon. A float filter cannot do this: a thin
// sliver's cross product can round to zero, and a collinear triple's to
// non-zero. The cross product's three components are 2x2 determinants;
// each is first computed in double with a forward error bound (|err| <=
// 4.01 eps * permanent, eps = 2^-53, so a value above 1e-15 * permanent has
// the exact sign), and only when that is inconclusive it is recomputed
// exactly with Shewchuk's expansion arithmetic (two_sum, two_product by
// fma): float differences are exact as double pairs, their products exact
// as double pairs, and the 16 terms are summed into a non-overlapping
// expansion, which is zero exactly when all of its terms are. No underflow
// is possible (every term is a multiple of 2^-298) nor overflow (|term| <
// 2^260), so the test is exact for every finite input. Visible slivers (of
// any positive area) stay; collinear triangles have no interior to render.
//
// Speed: the tolerance grid has cells of 2 * d' (d' >= d, below), so the
// d-ball around a point meets at most 2 cells per axis: its own and the
// neighbour on the side of the nearer cell half; 8 lookups per vertex in an
// open-addressing table keyed by the cell's integer coordinates, the
// representatives of a cell in a linked list through one array. The cell
// coordinates are floor(x * (1 / cell)) in double, with cell = 2 * max(d,
// m * 2^-28) * (1 + 2^-20) and m the largest |coordinate|: |x / cell| <=
// 2^27, so each quotient (two roundings) is off by less than 2^-25, and two
// points within d are less than 0.5 - 2^-21 + 2^-24 < 0.5 cells apart in
// every axis, which is what the 8-cell rule needs: it never misses a
// neighbour, whatever the magnitudes (a tiny d only makes cells coarser).
// The table is far larger than the caches for big meshes, so two things
// keep the lookups from waiting on memory: a bitmap with one bit per hash
// value (2 bytes per vertex) rejects empty cells, which are most of the 8,
// and the table slot and bitmap words of the vertex 8 places ahead are
// prefetched. Measured on make_large_mesh(1'000'000, 1) (502k vertices,
// 1.22M texture vertices, two TI: streams), one core: tolerance 0 about
// 64 ms (half of it classifying the texture vertices), tolerance 0.01 %
// about 102 ms; without the bitmap and prefetch the grid took 2x longer.
#include "weld.h"

#include "common/merge.h"
#include "common/remap.h"
#include "core_filters.h"

#include <aam/core_filter_names.h>
#include <aam/filter_binding.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace aam::filters {

namespace {

// ---- exact collinearity --------------------------------------------------

/// a + b = s + e exactly (Knuth's two-sum; no overflow for our magnitudes).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

/// a * b = p + e exactly (no underflow for our magnitudes).
inline void two_product(double a, double b, double& p, double& e) {
  p = a * b;
  e = std::fma(a, b, -p);
}

/// Whether (ax - px) * (by - py) - (ay - py) * (bx - px) is exactly zero for
/// floats widened to double: the 2x2 determinant of the edge vectors u = a - p
/// and v = b - p (a projection of the cross product).
bool exactly_zero_det(double u1h, double u1l, double v2h, double v2l, double u2h, double u2l, double v1h,
                      double v1l) {
  // Terms of u1 * v2 - u2 * v1, each product of (h + l) pairs split exactly.
  double terms[16];
  int n = 0;
  const double a[2] = {u1h, u1l}, b[2] = {v2h, v2l}, c[2] = {u2h, u2l}, d[2] = {v1h, v1l};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      double p, e;
      two_product(a[i], b[j], p, e);
      terms[n++] = p;
      terms[n++] = e;
      two_product(c[i], d[j], p, e);
      terms[n++] = -p;
      terms[n++] = -e;
    }
  // Grow a non-overlapping expansion one term at a time (Shewchuk's
  // grow_expansion with zero elimination); its sum is the exact sum.
  double expansion[17];
  int length = 0;
  for (int t = 0; t < n; ++t) {
    double q = terms[t];
    int out = 0;
    for (int k = 0; k < length; ++k) {
      double s, e;
      two_sum(q, expansion[k], s, e);
      q = s;
      if (e != 0.0) expansion[out++] = e;
    }
    if (q != 0.0) expansion[out++] = q;
    length = out;
  }
  return length == 0;
}

/// One projection of the cross product of (b - a) and (c - a): whether
/// (b.i - a.i)(c.j - a.j) - (b.j - a.j)(c.i - a.i) is exactly zero.
bool zero_component(float ai, float aj, float bi, float bj, float ci, float cj) {
  const double u1 = double(bi) - double(ai), u2 = double(bj) - double(aj);
  const double v1 = double(ci) - double(ai), v2 = double(cj) - double(aj);
  const double p1 = u1 * v2, p2 = u2 * v1;
  const double det = p1 - p2;
  const double permanent = std::fabs(p1) + std::fabs(p2);
  // note: a computed difference of distinct floats is never 0 and a product
  // of such differences never underflows, so permanent == 0 means a factor
  // of each product is exactly zero: the determinant is exactly 0.
  if (permanent == 0.0) return true;
  if (std::fabs(det) > 1e-15 * permanent) return false;
  double u1h, u1l, u2h, u2l, v1h, v1l, v2h, v2l;
  two_sum(double(bi), -double(ai), u1h, u1l);
  two_sum(double(bj), -double(aj), u2h, u2l);
  two_sum(double(ci), -double(ai), v1h, v1l);
  two_sum(double(cj), -double(aj), v2h, v2l);
  return exactly_zero_det(u1h, u1l, v2h, v2l, u2h, u2l, v1h, v1l);
}

/// Whether the three points are exactly collinear (or two or three coincide).
bool exactly_collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  return zero_component(a.x, a.y, b.x, b.y, c.x, c.y) && zero_component(a.y, a.z, b.y, b.z, c.y, c.z) &&
         zero_component(a.z, a.x, b.z, b.x, c.z, c.x);
}

// ---- tolerance merge -------------------------------------------------------

/// The closeness predicate of weld.h, in double from the float coordinates.
inline bool close(const Vec3& a, const Vec3& b, double d2) {
  const double dx = double(a.x) - double(b.x);
  const double dy = double(a.y) - double(b.y);
  const double dz = double(a.z) - double(b.z);
  return dx * dx + dy * dy + dz * dz <= d2;
}

inline bool same_color(const Color& a, const Color& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

struct Cell {
  int32_t x = 0, y = 0, z = 0;
  uint32_t head = kDropped; ///< last representative inserted; kDropped = empty slot
};

inline uint64_t cell_hash(int32_t x, int32_t y, int32_t z) {
  uint64_t h = (uint64_t(uint32_t(x)) << 32 | uint32_t(y)) * 0x9E3779B97F4A7C15ull;
  h ^= uint64_t(uint32_t(z)) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 32);
}

/// Representatives under the tolerance rule of weld.h (rep[i] <= i, kDropped
/// for unused vertices).
std::vector<uint32_t> tolerance_representatives(const Object& o, double d, const std::vector<char>& used) {
  const size_t n = o.positions.size();
  const std::vector<Vec3>& p0 = o.positions;
  const double d2 = d * d;
  const bool colors = o.colors && o.colors->size() == n;

  size_t active = 0;
  double largest = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    ++active;
    largest = std::max(
        {largest, std::fabs(double(p0[i].x)), std::fabs(double(p0[i].y)), std::fabs(double(p0[i].z))});
  }
  // note: the floor 2^-1000 keeps 1 / cell finite for any positive d (a
  // coarser cell is always correct, only slower).
  const double cell =
      2.0 * std::max({d, std::ldexp(largest, -28), std::ldexp(1.0, -1000)}) * (1.0 + std::ldexp(1.0, -20));

  size_t capacity = 16;
  while (capacity < 2 * active)
    capacity <<= 1;
  const size_t mask = capacity - 1;
  std::vector<Cell> table(capacity);
  // note: one bit per hash value (8 per slot, 2 bytes per vertex, so it
  // stays in cache) says whether a cell may be occupied: most of the 8
  // cells looked up per vertex are empty, and this rejects them without a
  // cache miss in the table. Inserting a representative needs the table
  // anyway; its slot and the bitmap words are prefetched 8 vertices ahead.
  const size_t bit_mask = capacity * 8 - 1;
  std::vector<uint64_t> occupied(capacity / 8, 0);
  std::vector<uint32_t> next(n, kDropped);
  auto find = [&](uint64_t h, int32_t x, int32_t y, int32_t z) -> Cell& {
    for (size_t slot = h & mask;; slot = (slot + 1) & mask) {
      Cell& c = table[slot];
      if (c.head == kDropped || (c.x == x && c.y == y && c.z == z)) return c;
    }
  };

  // The cell and the near side per axis of every used vertex, computed
  // first so that the table slot and bitmap words of a vertex a few places
  // ahead can be prefetched (the lookups are random accesses).
  struct Place {
    int32_t k[3];
    int32_t side[3];
    uint32_t vertex;
  };
  std::vector<Place> places;
  places.reserve(active);
  const double inverse = 1.0 / cell;
  for (size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    Place pl;
    const float coords[3] = {p0[i].x, p0[i].y, p0[i].z};
    for (int a = 0; a < 3; ++a) {
      const double q = double(coords[a]) * inverse;
      const double f = std::floor(q);
      pl.k[a] = static_cast<int32_t>(f);
      pl.side[a] = q - f < 0.5 ? -1 : 1;
    }
    pl.vertex = static_cast<uint32_t>(i);
    places.push_back(pl);
  }
  auto neighbour_hash = [](const Place& pl, int c) {
    return cell_hash(pl.k[0] + ((c & 1) ? pl.side[0] : 0), pl.k[1] + ((c & 2) ? pl.side[1] : 0),
                     pl.k[2] + ((c & 4) ? pl.side[2] : 0));
  };

  constexpr size_t kAhead = 8;
  std::vector<uint32_t> rep(n, kDropped);
  for (size_t p = 0; p < places.size(); ++p) {
    if (p + kAhead < places.size()) {
      const Place& ahead = places[p + kAhead];
      for (int c = 0; c < 8; ++c) {
        const uint64_t h = neighbour_hash(ahead, c);
        __builtin_prefetch(&occupied[(h & bit_mask) >> 6]);
        if (c == 0) __builtin_prefetch(&table[h & mask]);
      }
    }
    const Place& pl = places[p];
    const uint32_t i = pl.vertex;
    uint32_t best = kDropped;
    uint64_t own_hash = 0;
    for (int c = 0; c < 8; ++c) {
      const uint64_t h = neighbour_hash(pl, c);
      if (c == 0) own_hash = h;
      const size_t bit = h & bit_mask;
      if (!(occupied[bit >> 6] >> (bit & 63) & 1)) continue;
      const int32_t x = pl.k[0] + ((c & 1) ? pl.side[0] : 0);
      const int32_t y = pl.k[1] + ((c & 2) ? pl.side[1] : 0);
      const int32_t z = pl.k[2] + ((c & 4) ? pl.side[2] : 0);
      const Cell& cl = find(h, x, y, z);
      for (uint32_t r = cl.head; r != kDropped; r = next[r]) {
        if (r >= best || !close(p0[r], p0[i], d2)) continue;
        bool all = !colors || same_color((*o.colors)[r], (*o.colors)[i]);
        for (size_t f = 0; all && f < o.frame_positions.size(); ++f)
          all = close(o.frame_positions[f][r], o.frame_positions[f][i], d2);
        if (all) best = r;
      }
    }
    if (best != kDropped) {
      rep[i] = best;
      continue;
    }
    rep[i] = i;
    Cell& own = find(own_hash, pl.k[0], pl.k[1], pl.k[2]);
    own.x = pl.k[0];
    own.y = pl.k[1];
    own.z = pl.k[2];
    next[i] = own.head;
    own.head = i;
    const size_t bit = own_hash & bit_mask;
    occupied[bit >> 6] |= uint64_t(1) << (bit & 63);
  }
  return rep;
}

// ---- one object -------------------------------------------------------------

/// Whether the triangle (by representative indices) is collinear in every frame.
bool zero_area(const Object& o, uint32_t a, uint32_t b, uint32_t c) {
  if (!exactly_collinear(o.positions[a], o.positions[b], o.positions[c])) return false;
  for (const std::vector<Vec3>& f : o.frame_positions)
    if (!exactly_collinear(f[a], f[b], f[c])) return false;
  return true;
}

void weld_object(Object& o, const WeldOptions& options, double d, WeldReport& r) {
  const size_t nv = o.positions.size();
  r.vertices_before += nv;
  r.tex_coords_before += o.tex_coords.size();
  r.triangles_before += o.triangle_count();

  // Representatives of the vertices (identity when the list is locked).
  const bool editable = vertex_list_editable(o);
  if (!editable) ++r.objects_vertices_kept;
  const std::vector<char> used = used_vertices(o);
  std::vector<uint32_t> rep;
  if (!editable) {
    rep.assign(nv, kDropped);
    for (size_t i = 0; i < nv; ++i)
      rep[i] = static_cast<uint32_t>(i);
  } else if (d > 0) {
    rep = tolerance_representatives(o, d, used);
  } else {
    size_t class_count = 0;
    const std::vector<uint32_t> classes = vertex_classes(o, true, true, &class_count);
    rep = class_representatives(classes, class_count, used);
  }

  // Degenerate triangles, judged on the welded corners.
  if (options.remove_degenerate) {
    std::vector<char> keep;
    for (Group& g : o.groups) {
      keep.assign(g.triangles.size(), 1);
      size_t dropped = 0;
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        const auto& v = g.triangles[t].v;
        const uint32_t a = rep[v[0]], b = rep[v[1]], c = rep[v[2]];
        if (a == b || b == c || a == c) {
          ++r.triangles_repeated_index;
        } else if (zero_area(o, a, b, c)) {
          ++r.triangles_zero_area;
        } else {
          continue;
        }
        keep[t] = 0;
        ++dropped;
      }
      if (dropped > 0) keep_triangles(g, keep);
    }
  }

  // Vertices: merge onto the representatives, drop those no kept triangle uses.
  if (editable) {
    std::vector<char> keep(nv, 0);
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        for (uint32_t v : t.v)
          keep[rep[v]] = 1;
    size_t kept = 0;
    const std::vector<uint32_t> remap = merging_remap(rep, keep, &kept);
    const size_t merged = merged_count(rep);
    r.vertices_merged += merged;
    r.vertices_unused += nv - kept - merged;
    if (kept != nv) remap_vertices(o, remap, kept);
  }

  const MergeCounts tex = merge_equal_tex_coords(o, options.merge_tex_coords);
  r.tex_coords_merged += tex.merged;
  r.tex_coords_unused += tex.unused;
  r.normals_unused += merge_equal_normals(o, false).unused;

  r.vertices_after += o.positions.size();
  r.tex_coords_after += o.tex_coords.size();
  r.triangles_after += o.triangle_count();
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

} // namespace

Status weld(Document& doc, const WeldOptions& options, WeldReport* report, Progress* progress) {
  if (!(options.tolerance >= 0.0 && options.tolerance <= 100.0))
    return Status::invalid("weld: tolerance must be in 0..100 (percent of the bounding-box diagonal), got " +
                           number(options.tolerance));
  const std::string problem = check_document(doc);
  if (!problem.empty()) return Status::invalid("weld: " + problem);

  WeldReport r;
  const double d = options.tolerance > 0.0 ? document_diagonal(doc) * (options.tolerance / 100.0) : 0.0;
  r.tolerance_distance = d;
  const size_t total = doc.triangle_count();
  size_t done = 0;
  Status status;
  for (Object& o : doc.objects) {
    if (progress && !progress->update(total ? double(done) / double(total) : 0.0)) {
      status = Status::cancelled("weld: cancelled");
      break;
    }
    done += o.triangle_count();
    weld_object(o, options, d, r);
  }
  if (status.ok() && progress) progress->update(1.0);
  if (report) *report = r;
  return status;
}

namespace {

std::string summary(const WeldOptions& options, const WeldReport& r) {
  std::string s = "merged " + std::to_string(r.vertices_merged) + " vertices and " +
                  std::to_string(r.tex_coords_merged) + " texture vertices; dropped " +
                  std::to_string(r.vertices_unused) + " unused vertices, " +
                  std::to_string(r.tex_coords_unused) + " unused texture vertices, " +
                  std::to_string(r.triangles_repeated_index + r.triangles_zero_area) +
                  " degenerate triangles (" + std::to_string(r.triangles_repeated_index) +
                  " repeated index, " + std::to_string(r.triangles_zero_area) + " zero area)";
  if (options.tolerance > 0) s += "; tolerance " + number(r.tolerance_distance);
  if (r.objects_vertices_kept > 0)
    s +=
        "; vertex list kept in " + std::to_string(r.objects_vertices_kept) + " object(s) (SKIN: Y or C_List)";
  return s;
}

} // namespace

const Filter& weld_filter() {
  static const FilterBinding<WeldOptions, WeldReport> filter{
      {core_filters::kWeld, "Weld vertices", FilterCategory::Cleaning,
       "Merges vertices whose positions are equal, or within a tolerance given in percent of the "
       "bounding-box diagonal (in index order, each vertex joins the lowest-index earlier representative "
       "close to it in every Full frame; representatives do not move), merges equal texture vertices, "
       "drops degenerate triangles (a repeated vertex after welding, or exactly collinear corners in "
       "every frame) and drops the vertices, texture vertices and normals no triangle uses. Every Full "
       "frame, per-vertex colors and every index stream follow; groups keep their sub-materials."},
      ParamTable<WeldOptions>()
          .percentage(core_filters::weld::kTolerance, &WeldOptions::tolerance, "Tolerance",
                      "Largest distance between merged vertices, in percent of the bounding-box diagonal "
                      "(0: equal positions only).",
                      0, 100)
          .flag("merge_tex_coords", &WeldOptions::merge_tex_coords, "Merge texture vertices",
                "Merge texture vertices with equal (u, v).")
          .flag("remove_degenerate", &WeldOptions::remove_degenerate, "Remove degenerate triangles",
                "Drop triangles with a repeated vertex after welding or exactly collinear corners in "
                "every frame."),
      OutputTable<WeldReport>()
          .number("tolerance_distance", &WeldReport::tolerance_distance,
                  "The tolerance as a distance: diagonal * tolerance / 100 (0: exact).")
          .count("vertices_before", &WeldReport::vertices_before, "V_List entries before, all objects.")
          .count("vertices_after", &WeldReport::vertices_after, "V_List entries after.")
          .count("vertices_merged", &WeldReport::vertices_merged, "Vertices that joined a representative.")
          .count("vertices_unused", &WeldReport::vertices_unused,
                 "Other vertices dropped: no kept triangle uses them.")
          .count("tex_coords_before", &WeldReport::tex_coords_before, "TV_List entries before.")
          .count("tex_coords_after", &WeldReport::tex_coords_after, "TV_List entries after.")
          .count("tex_coords_merged", &WeldReport::tex_coords_merged,
                 "Texture vertices equal to a lower-index used one.")
          .count("tex_coords_unused", &WeldReport::tex_coords_unused,
                 "Texture vertices no kept triangle uses.")
          .count("normals_unused", &WeldReport::normals_unused, "Normals only dropped triangles used.")
          .count("triangles_before", &WeldReport::triangles_before, "Triangles before.")
          .count("triangles_after", &WeldReport::triangles_after, "Triangles after.")
          .count("triangles_repeated_index", &WeldReport::triangles_repeated_index,
                 "Dropped: two corners on one vertex after welding.")
          .count("triangles_zero_area", &WeldReport::triangles_zero_area,
                 "Dropped: three distinct vertices, collinear in every frame.")
          .count("objects_vertices_kept", &WeldReport::objects_vertices_kept,
                 "Objects whose vertex list was kept (SKIN: Y, or a C_List not one color per vertex)."),
      weld,
      summary};
  return filter;
}

} // namespace aam::filters
