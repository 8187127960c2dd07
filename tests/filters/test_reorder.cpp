// reorder: the rendered surface is unchanged (every triangle keeps its group,
// smoothing mask and corners up to rotation), the ACMR it reports is what an
// independent FIFO simulation says, it does not rise, the pre-split layout,
// Full frames and sub-materials survive, and the output is deterministic,
// valid and round-trips.
#include <aam/aamio.h>

#include "core_filters.h"
#include "generators.h"
#include "reorder.h"
#include "roundtrip_check.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <map>
#include <string>
#include <vector>

namespace aam {
namespace {

using filters::kReorderDefaults;
using filters::reorder;
using filters::ReorderOptions;
using filters::ReorderReport;

// ---- helpers ----------------------------------------------------------------

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

/// A deterministic generator (splitmix64), so shuffles are the same everywhere.
struct Rng {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }
};

std::vector<uint32_t> random_permutation(size_t n, Rng& rng) {
  std::vector<uint32_t> p(n);
  for (size_t i = 0; i < n; ++i)
    p[i] = static_cast<uint32_t>(i);
  for (size_t i = n; i > 1; --i)
    std::swap(p[i - 1], p[rng.below(static_cast<uint32_t>(i))]);
  return p;
}

/// Texture layouts of make_grid.
enum class Layout {
  Separate,  ///< per-quad texture vertices (4 per quad), one TI: stream
  PreSplit1, ///< TV_List = V_List, TI: = I:
  PreSplit2, ///< TV_List = 2 x V_List, TI: 0 = I:, TI: 1 = I: + V
};

/// An nx x ny grid of quads (two triangles each) in one object and one group.
Document make_grid(uint32_t nx, uint32_t ny, Layout layout) {
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Grid";
  for (uint32_t j = 0; j <= ny; ++j)
    for (uint32_t i = 0; i <= nx; ++i)
      o.positions.push_back(
          {static_cast<float>(i), static_cast<float>(j), static_cast<float>((i * 7 + j * 3) % 5)});
  const uint32_t nv = static_cast<uint32_t>(o.positions.size());
  if (layout != Layout::Separate)
    for (int b = 0; b < (layout == Layout::PreSplit2 ? 2 : 1); ++b)
      for (const Vec3& p : o.positions)
        o.tex_coords.push_back(
            {p.x / static_cast<float>(nx) + static_cast<float>(b), p.y / static_cast<float>(ny)});
  Group& g = o.groups.emplace_back();
  g.id = 0;
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      const uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      const uint32_t mask = 1u << ((i / 4 + j / 4) % 32);
      g.triangles.push_back({{a, b, c}, mask});
      g.triangles.push_back({{a, c, d}, mask});
      if (layout == Layout::Separate) {
        const uint32_t t = static_cast<uint32_t>(o.tex_coords.size());
        for (int k = 0; k < 4; ++k)
          o.tex_coords.push_back(
              {static_cast<float>(k & 1) + static_cast<float>(i), static_cast<float>(k >> 1)});
        g.tex[0].push_back({t, t + 1, t + 3});
        g.tex[0].push_back({t, t + 3, t + 2});
      } else {
        g.tex[0].push_back({a, b, c});
        g.tex[0].push_back({a, c, d});
        if (layout == Layout::PreSplit2) {
          g.tex[1].push_back({a + nv, b + nv, c + nv});
          g.tex[1].push_back({a + nv, c + nv, d + nv});
        }
      }
    }
  return doc;
}

/// Shuffles an object the way a careless exporter might: triangles in random
/// order inside each group, each rotated by a random amount (its TI: and
/// normal indices with it), and vertices renumbered at random (Full frames
/// and colors with them). Texture vertices are renumbered too, blockwise
/// like the vertices when `keep_pre_split`.
void shuffle_object(Object& o, Rng& rng, bool keep_pre_split) {
  for (Group& g : o.groups) {
    const std::vector<uint32_t> p = random_permutation(g.triangles.size(), rng);
    Group out = g;
    for (size_t i = 0; i < p.size(); ++i) {
      const int rot = static_cast<int>(rng.below(3));
      for (int k = 0; k < 3; ++k) {
        const int from = (k + rot) % 3;
        out.triangles[i].v[k] = g.triangles[p[i]].v[from];
        for (int s = 0; s < 2; ++s)
          if (!g.tex[s].empty()) out.tex[s][i][k] = g.tex[s][p[i]][from];
        if (!g.normal_indices.empty()) out.normal_indices[i][k] = g.normal_indices[p[i]][from];
      }
      out.triangles[i].smoothing = g.triangles[p[i]].smoothing;
    }
    g = std::move(out);
  }
  // New index of old vertex i: pv[i].
  const size_t nv = o.positions.size();
  const std::vector<uint32_t> pv = random_permutation(nv, rng);
  auto permute = [&](auto& list, const std::vector<uint32_t>& perm) {
    auto copy = list;
    for (size_t i = 0; i < perm.size(); ++i)
      list[perm[i]] = copy[i];
  };
  permute(o.positions, pv);
  for (auto& f : o.frame_positions)
    permute(f, pv);
  if (o.colors) permute(*o.colors, pv);
  for (Group& g : o.groups)
    for (Triangle& t : g.triangles)
      for (uint32_t& v : t.v)
        v = pv[v];
  std::vector<uint32_t> pt;
  if (keep_pre_split) {
    for (size_t b = 0; b * nv < o.tex_coords.size(); ++b)
      for (size_t i = 0; i < nv; ++i)
        pt.push_back(static_cast<uint32_t>(b * nv + pv[i]));
  } else {
    pt = random_permutation(o.tex_coords.size(), rng);
  }
  permute(o.tex_coords, pt);
  for (Group& g : o.groups)
    for (auto& stream : g.tex)
      for (TexTriangle& t : stream)
        for (uint32_t& v : t)
          v = pt[v];
}

/// What one corner renders: the position in every frame, the texture
/// coordinate of each TI: stream, the normal. As float bits.
using Corner = std::vector<uint32_t>;

Corner corner(const Object& o, const Group& g, size_t tri, int k) {
  Corner c;
  const uint32_t v = g.triangles[tri].v[k];
  auto push3 = [&](const Vec3& p) {
    c.push_back(bits(p.x));
    c.push_back(bits(p.y));
    c.push_back(bits(p.z));
  };
  push3(o.positions[v]);
  for (const auto& f : o.frame_positions)
    push3(f[v]);
  if (o.colors && o.colors->size() == o.positions.size()) {
    const Color& col = (*o.colors)[v];
    c.insert(c.end(), {bits(col.r), bits(col.g), bits(col.b)});
  }
  for (int s = 0; s < 2; ++s) {
    if (g.tex[s].empty()) {
      c.push_back(0xFFFFFFFFu); // no stream
      continue;
    }
    const Vec2& uv = o.tex_coords[g.tex[s][tri][k]];
    c.push_back(bits(uv.x));
    c.push_back(bits(uv.y));
  }
  if (!g.normal_indices.empty()) push3(o.normals[g.normal_indices[tri][k]]);
  return c;
}

/// One rendered triangle: object, group (index and id), smoothing mask and
/// the three corners, rotated so the smallest corner comes first (rotation
/// keeps the winding; a reflection would not, so it is not allowed).
using RenderedTriangle = std::vector<uint32_t>;

std::vector<RenderedTriangle> rendered_triangles(const Document& doc) {
  std::vector<RenderedTriangle> out;
  for (size_t oi = 0; oi < doc.objects.size(); ++oi) {
    const Object& o = doc.objects[oi];
    for (size_t gi = 0; gi < o.groups.size(); ++gi) {
      const Group& g = o.groups[gi];
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        Corner c[3] = {corner(o, g, t, 0), corner(o, g, t, 1), corner(o, g, t, 2)};
        int first = 0;
        for (int k = 1; k < 3; ++k)
          if (c[k] < c[first]) first = k;
        RenderedTriangle r = {static_cast<uint32_t>(oi), static_cast<uint32_t>(gi),
                              static_cast<uint32_t>(g.id), g.triangles[t].smoothing};
        for (int k = 0; k < 3; ++k) {
          const Corner& ck = c[(first + k) % 3];
          r.push_back(static_cast<uint32_t>(ck.size()));
          r.insert(r.end(), ck.begin(), ck.end());
        }
        out.push_back(std::move(r));
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// An independent FIFO post-transform cache: a vertex is a hit when it is
/// among the last `size` vertices that missed; hits do not refresh. The
/// cache is emptied at each group. Returns misses per triangle over the
/// whole document (0 without triangles).
double fifo_acmr(const Document& doc, size_t size) {
  size_t misses = 0, triangles = 0;
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups) {
      std::deque<uint32_t> cache;
      for (const Triangle& t : g.triangles) {
        ++triangles;
        for (uint32_t v : t.v) {
          if (std::find(cache.begin(), cache.end(), v) != cache.end()) continue;
          ++misses;
          cache.push_back(v);
          if (cache.size() > size) cache.pop_front();
        }
      }
    }
  return triangles == 0 ? 0.0 : double(misses) / double(triangles);
}

/// The triangles' corner positions in document order (not sorted: the
/// order is what this compares), as float bits.
std::vector<uint32_t> position_sequence(const Document& doc) {
  std::vector<uint32_t> out;
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        for (uint32_t v : t.v)
          out.insert(out.end(), {bits(o.positions[v].x), bits(o.positions[v].y), bits(o.positions[v].z)});
  return out;
}

/// Each vertex's trajectory (its position in every frame), as a sorted list.
std::vector<std::vector<uint32_t>> trajectories(const Object& o) {
  std::vector<std::vector<uint32_t>> out;
  for (size_t v = 0; v < o.positions.size(); ++v) {
    std::vector<uint32_t> t = {bits(o.positions[v].x), bits(o.positions[v].y), bits(o.positions[v].z)};
    for (const auto& f : o.frame_positions)
      t.insert(t.end(), {bits(f[v].x), bits(f[v].y), bits(f[v].z)});
    out.push_back(std::move(t));
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// True when every index in `indices` appears for the first time in the
/// order 0, 1, 2, ... (first-use numbering) and the never-used ones are
/// the highest.
bool first_use_order(const std::vector<uint32_t>& indices) {
  uint32_t next = 0;
  std::vector<char> seen;
  for (uint32_t i : indices) {
    if (i >= seen.size()) seen.resize(i + 1, 0);
    if (seen[i]) continue;
    if (i != next) return false;
    seen[i] = 1;
    ++next;
  }
  return true;
}

Status run(Document& doc, ReorderReport* report = nullptr, ReorderOptions options = kReorderDefaults) {
  return reorder(doc, options, report);
}

void expect_valid_and_round_trips(const Document& doc) {
  EXPECT_EQ(check_document(doc), "");
  Document no_normals = doc; // normals are not part of AAM files
  for (Object& o : no_normals.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  testing::expect_round_trips(no_normals);
}

// ---- the rendered surface ---------------------------------------------------

TEST(Reorder, KeepsEveryRenderedTriangleOfTheLargeMesh) {
  Document doc = testing::make_large_mesh(20'000, 7);
  Rng rng{3};
  shuffle_object(doc.objects[0], rng, false);
  const auto before = rendered_triangles(doc);
  const size_t nv = doc.objects[0].positions.size(), nt = doc.objects[0].tex_coords.size();
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_EQ(rendered_triangles(doc), before);
  EXPECT_EQ(doc.objects[0].positions.size(), nv);
  EXPECT_EQ(doc.objects[0].tex_coords.size(), nt);
  EXPECT_EQ(report.groups_reordered, 6u) << "every band is shuffled, so the optimizer improves each";
  EXPECT_GT(report.vertices_moved, 0u);
  EXPECT_GT(report.tex_coords_moved, 0u);
  expect_valid_and_round_trips(doc);
}

TEST(Reorder, KeepsNormalsWithTheirCornersAndAlignedNormalsAligned) {
  // Aligned: one normal per vertex, normal index = I: index.
  Document aligned = make_grid(12, 9, Layout::Separate);
  {
    Object& o = aligned.objects[0];
    for (size_t v = 0; v < o.positions.size(); ++v)
      o.normals.push_back({0.0f, static_cast<float>(v), 1.0f});
    for (Group& g : o.groups)
      for (const Triangle& t : g.triangles)
        g.normal_indices.push_back(t.v);
  }
  Rng rng{11};
  shuffle_object(aligned.objects[0], rng, false);
  const auto before = rendered_triangles(aligned);
  ASSERT_TRUE(run(aligned).ok());
  EXPECT_EQ(rendered_triangles(aligned), before);
  for (const Group& g : aligned.objects[0].groups)
    for (size_t t = 0; t < g.triangles.size(); ++t)
      EXPECT_EQ(g.normal_indices[t], g.triangles[t].v) << "aligned normals must stay aligned";

  // Per corner: three normals per triangle, normal indices unrelated to I:.
  Document corners = make_grid(12, 9, Layout::Separate);
  {
    Object& o = corners.objects[0];
    for (Group& g : o.groups)
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        const uint32_t n = static_cast<uint32_t>(o.normals.size());
        for (int k = 0; k < 3; ++k)
          o.normals.push_back({static_cast<float>(t), static_cast<float>(k), 0.5f});
        g.normal_indices.push_back({n + 2, n, n + 1});
      }
  }
  shuffle_object(corners.objects[0], rng, false);
  const auto before_corners = rendered_triangles(corners);
  ASSERT_TRUE(run(corners).ok());
  EXPECT_EQ(rendered_triangles(corners), before_corners);
  EXPECT_EQ(check_document(corners), "");
}

// ---- ACMR -------------------------------------------------------------------

TEST(Reorder, AcmrOfAShuffledGridFallsAndMatchesAFifoSimulation) {
  Document doc = make_grid(40, 40, Layout::Separate); // 3200 triangles, 1681 vertices
  Rng rng{5};
  shuffle_object(doc.objects[0], rng, false);
  const double simulated_before = fifo_acmr(doc, 16);
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_EQ(report.cache_size, 16);
  EXPECT_EQ(report.triangles, 3200u);
  EXPECT_DOUBLE_EQ(report.acmr_before, simulated_before);
  EXPECT_DOUBLE_EQ(report.acmr_after, fifo_acmr(doc, 16));
  EXPECT_LE(report.acmr_after, report.acmr_before);
  // In random order a triangle rarely shares a vertex with the few triangles
  // still in a 16-entry cache: close to 3 misses per triangle.
  EXPECT_GT(report.acmr_before, 2.5);
  // A grid has about half as many vertices as triangles (0.5 is the ideal);
  // plain row-by-row strips reach about 1; a cache optimizer must beat that.
  EXPECT_LT(report.acmr_after, 1.0);
  EXPECT_GE(report.acmr_after, 1681.0 / 3200.0) << "every vertex misses at least once";
  EXPECT_EQ(report.groups_reordered, 1u);
}

TEST(Reorder, AcmrUsesTheCacheSizeAsked) {
  // Triangles (0,1,2), (3,4,5), (0,1,2): with 3 entries the third triangle
  // finds 0, 1, 2 evicted by 3, 4, 5 (9 misses / 3); with 6 entries it hits
  // (6 misses / 3). Six distinct vertices: no order has fewer than 6 misses.
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Three";
  for (int i = 0; i < 6; ++i)
    o.positions.push_back({static_cast<float>(i), static_cast<float>(i % 2), 0.0f});
  Group& g = o.groups.emplace_back();
  g.triangles = {{{0, 1, 2}, 1}, {{3, 4, 5}, 2}, {{0, 1, 2}, 4}};

  ReorderOptions measure_only = kReorderDefaults;
  measure_only.triangles = false;
  measure_only.vertices = false;
  for (int size : {3, 6}) {
    Document copy = doc;
    ReorderOptions options = measure_only;
    options.cache_size = size;
    ReorderReport report;
    ASSERT_TRUE(run(copy, &report, options).ok());
    EXPECT_DOUBLE_EQ(report.acmr_before, size == 3 ? 3.0 : 2.0) << "cache " << size;
    EXPECT_DOUBLE_EQ(report.acmr_after, report.acmr_before) << "nothing reordered";
    EXPECT_TRUE(copy == doc);
  }

  ReorderOptions small = kReorderDefaults;
  small.cache_size = 3;
  ReorderReport report;
  Document copy = doc;
  ASSERT_TRUE(run(copy, &report, small).ok());
  EXPECT_DOUBLE_EQ(report.acmr_before, 3.0);
  EXPECT_DOUBLE_EQ(report.acmr_after, fifo_acmr(copy, 3));
  EXPECT_GE(report.acmr_after, 2.0);
  EXPECT_LE(report.acmr_after, 3.0);
  // The two copies of (0,1,2) differ in their smoothing masks: both survive.
  EXPECT_EQ(rendered_triangles(copy), rendered_triangles(doc));
}

TEST(Reorder, NeverRaisesAcmrAndASecondRunStartsWhereTheFirstEnded) {
  // A triangle strip is already near the best order for a FIFO cache; the
  // optimizer may not beat it, and then the group keeps its order.
  Document strip = testing::make_full_animation(1, 200, 4);
  ReorderReport first;
  ASSERT_TRUE(run(strip, &first).ok());
  EXPECT_LE(first.acmr_after, first.acmr_before);
  EXPECT_DOUBLE_EQ(first.acmr_after, fifo_acmr(strip, 16));

  // Row by row, a grid 7 quads wide is nearly ideal for a 16-entry FIFO:
  // the 8 vertices of the row below and the 8 of the row being drawn just
  // fit, so each row costs about 8 misses. An optimizer aiming at another
  // cache model can do worse here; the filter must then keep the order.
  Document rows = make_grid(7, 40, Layout::Separate);
  const Document rows_input = rows;
  ASSERT_TRUE(run(rows, &first).ok());
  EXPECT_DOUBLE_EQ(first.acmr_before, fifo_acmr(rows_input, 16));
  EXPECT_DOUBLE_EQ(first.acmr_after, fifo_acmr(rows, 16));
  EXPECT_LE(first.acmr_after, first.acmr_before);
  EXPECT_LE(first.acmr_before, (16.0 + 39.0 * 9.0) / 560.0) << "at most one extra miss per row";
  if (first.groups_reordered == 0) {
    EXPECT_EQ(first.groups_kept, 1u);
    EXPECT_EQ(position_sequence(rows), position_sequence(rows_input)) << "the triangle order is kept";
  }

  Document grid = make_grid(30, 20, Layout::Separate);
  Rng rng{9};
  shuffle_object(grid.objects[0], rng, false);
  ASSERT_TRUE(run(grid, &first).ok());
  ReorderReport second;
  ASSERT_TRUE(run(grid, &second).ok());
  // Renumbering vertices does not change which corners hit the cache.
  EXPECT_DOUBLE_EQ(second.acmr_before, first.acmr_after);
  EXPECT_LE(second.acmr_after, second.acmr_before);
  if (second.groups_reordered == 0) { // first-use order is stable when the triangle order is
    EXPECT_EQ(second.vertices_moved, 0u);
    EXPECT_EQ(second.tex_coords_moved, 0u);
  }
}

// ---- vertex and texture-vertex order -----------------------------------------

TEST(Reorder, NumbersVerticesAndTextureVerticesByFirstUse) {
  Document doc = make_grid(16, 10, Layout::Separate);
  Object& o = doc.objects[0];
  Rng rng{21};
  shuffle_object(o, rng, false);
  o.positions.push_back({99.0f, 99.0f, 99.0f});                   // unused vertex, last
  o.positions.insert(o.positions.begin(), {-9.0f, -9.0f, -9.0f}); // unused vertex, first
  for (Group& g : o.groups)
    for (Triangle& t : g.triangles)
      for (uint32_t& v : t.v)
        ++v;
  o.tex_coords.push_back({7.0f, 7.0f}); // unused texture vertex
  const auto before = rendered_triangles(doc);
  const size_t nv = o.positions.size(), nt = o.tex_coords.size();
  ASSERT_TRUE(run(doc).ok());
  EXPECT_EQ(rendered_triangles(doc), before);
  ASSERT_EQ(o.positions.size(), nv) << "unused vertices are kept";
  ASSERT_EQ(o.tex_coords.size(), nt);
  std::vector<uint32_t> vertex_uses, tex_uses;
  for (const Group& g : o.groups)
    for (size_t t = 0; t < g.triangles.size(); ++t) {
      vertex_uses.insert(vertex_uses.end(), g.triangles[t].v.begin(), g.triangles[t].v.end());
      tex_uses.insert(tex_uses.end(), g.tex[0][t].begin(), g.tex[0][t].end());
    }
  EXPECT_TRUE(first_use_order(vertex_uses));
  EXPECT_TRUE(first_use_order(tex_uses));
  // The two unused vertices go last, in their old order (-9 was before 99);
  // the unused texture vertex is last.
  EXPECT_EQ(o.positions[nv - 2].x, -9.0f);
  EXPECT_EQ(o.positions[nv - 1].x, 99.0f);
  EXPECT_EQ(o.tex_coords[nt - 1].x, 7.0f);
}

TEST(Reorder, KeepsThePreSplitLayout) {
  for (Layout layout : {Layout::PreSplit1, Layout::PreSplit2}) {
    SCOPED_TRACE(layout == Layout::PreSplit1 ? "one layer" : "two layers");
    Document doc = make_grid(20, 14, layout);
    Rng rng{13};
    shuffle_object(doc.objects[0], rng, true);
    const auto before = rendered_triangles(doc);
    ReorderReport report;
    ASSERT_TRUE(run(doc, &report).ok());
    EXPECT_EQ(rendered_triangles(doc), before);
    EXPECT_GT(report.vertices_moved, 0u);
    const Object& o = doc.objects[0];
    const uint32_t nv = static_cast<uint32_t>(o.positions.size());
    ASSERT_EQ(o.tex_coords.size(), layout == Layout::PreSplit1 ? nv : 2 * nv);
    for (const Group& g : o.groups)
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(g.tex[0][t][k], g.triangles[t].v[k]) << "triangle " << t;
          if (layout == Layout::PreSplit2) {
            ASSERT_EQ(g.tex[1][t][k], g.triangles[t].v[k] + nv) << "triangle " << t;
          }
        }
    expect_valid_and_round_trips(doc);
  }
}

TEST(Reorder, TheFullAnimationKeepsItsFramesAndMotion) {
  Document doc = testing::make_full_animation(4, 40, 2);
  for (Object& o : doc.objects) {
    Rng rng{static_cast<uint64_t>(o.id) + 31};
    shuffle_object(o, rng, true); // the strip is pre-split (TI: = I:)
  }
  const auto before = rendered_triangles(doc); // corners carry their trajectory
  std::vector<std::vector<std::vector<uint32_t>>> motion;
  for (const Object& o : doc.objects)
    motion.push_back(trajectories(o));
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_GT(report.vertices_moved, 0u);
  ASSERT_EQ(doc.frame_labels, (std::vector<int32_t>{0, 1, 2, 3}));
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object& o = doc.objects[i];
    ASSERT_EQ(o.frame_positions.size(), 3u);
    for (const auto& f : o.frame_positions)
      EXPECT_EQ(f.size(), o.positions.size());
    EXPECT_EQ(trajectories(o), motion[i]) << o.name;
  }
  EXPECT_EQ(doc.objects[0].positions.size(), 40u);
  EXPECT_EQ(rendered_triangles(doc), before);
  for (const Group& g : doc.objects[0].groups)
    for (size_t t = 0; t < g.triangles.size(); ++t)
      EXPECT_EQ(g.tex[0][t], g.triangles[t].v) << "the strip stays pre-split";
  expect_valid_and_round_trips(doc);
}

TEST(Reorder, PerVertexColorsFollowTheirVertices) {
  Document doc = make_grid(10, 10, Layout::Separate);
  Object& o = doc.objects[0];
  o.colors.emplace();
  for (const Vec3& p : o.positions)
    o.colors->push_back({p.x / 10.0f, p.y / 10.0f, 0.25f});
  Rng rng{17};
  shuffle_object(o, rng, false);
  const auto before = rendered_triangles(doc); // corners carry their color
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_GT(report.vertices_moved, 0u);
  EXPECT_EQ(rendered_triangles(doc), before);
  expect_valid_and_round_trips(doc);
}

TEST(Reorder, SkinnedObjectsAndOddColorListsKeepTheirVertexOrder) {
  Document doc = make_grid(10, 10, Layout::Separate);
  Rng rng{19};
  shuffle_object(doc.objects[0], rng, false);
  doc.objects.push_back(doc.objects[0]);
  doc.objects[0].skin.flag = Flag::Yes;
  doc.objects[0].skin.lines = {"0 1 1.0"}; // opaque per-vertex weights
  doc.objects[1].name = "Colored";
  doc.objects[1].colors = std::vector<Color>(5, Color{1.0f, 0.0f, 0.0f}); // not one per vertex
  const Document input = doc;
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_EQ(report.objects_vertex_order_kept, 2u);
  EXPECT_EQ(report.vertices_moved, 0u);
  EXPECT_EQ(report.groups_reordered, 2u) << "triangles are still reordered";
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(doc.objects[i].positions.size() == input.objects[i].positions.size());
    for (size_t v = 0; v < doc.objects[i].positions.size(); ++v)
      ASSERT_EQ(bits(doc.objects[i].positions[v].x), bits(input.objects[i].positions[v].x));
  }
  EXPECT_EQ(doc.objects[0].skin.lines, input.objects[0].skin.lines);
  EXPECT_EQ(rendered_triangles(doc), rendered_triangles(input));
}

// ---- materials, characters, determinism ---------------------------------------

TEST(Reorder, TrianglesStayOnTheirSubMaterials) {
  Document doc = testing::make_nested_multimaterial(2, 3);
  // More triangles per group so there is something to reorder: append a
  // shuffled grid to each group of object 0 under the group's id.
  Object& o = doc.objects[0];
  for (Group& g : o.groups) {
    const uint32_t v0 = static_cast<uint32_t>(o.positions.size()),
                   t0 = static_cast<uint32_t>(o.tex_coords.size());
    for (uint32_t j = 0; j <= 4; ++j)
      for (uint32_t i = 0; i <= 4; ++i) {
        o.positions.push_back(
            {static_cast<float>(i) + 10.0f * static_cast<float>(g.id), static_cast<float>(j), 2.0f});
        o.tex_coords.push_back({static_cast<float>(i) / 4.0f, static_cast<float>(j) / 4.0f});
      }
    for (uint32_t j = 0; j < 4; ++j)
      for (uint32_t i = 0; i < 4; ++i) {
        const uint32_t a = j * 5 + i, b = a + 1, c = a + 6, d = a + 5;
        g.triangles.push_back({{v0 + a, v0 + b, v0 + c}, 2});
        g.triangles.push_back({{v0 + a, v0 + c, v0 + d}, 2});
        for (int s = 0; s < 2; ++s) {
          g.tex[s].push_back({t0 + a, t0 + b, t0 + c});
          g.tex[s].push_back({t0 + a, t0 + c, t0 + d});
        }
      }
  }
  Rng rng{23};
  shuffle_object(o, rng, false);
  ASSERT_EQ(check_document(doc), "");

  // Per triangle: the name of the material it renders with and its
  // position triple (rotated to start at the smallest corner).
  auto by_material = [](const Document& d) {
    std::vector<std::vector<uint32_t>> out;
    std::map<std::string, uint32_t> names;
    for (const Object& obj : d.objects)
      for (const Group& g : obj.groups) {
        const Material* m = group_material(d, obj, g);
        const std::string name = m && m->name ? *m->name : "(none)";
        const uint32_t id = names.emplace(name, static_cast<uint32_t>(names.size())).first->second;
        for (const Triangle& t : g.triangles) {
          std::vector<uint32_t> c[3];
          for (int k = 0; k < 3; ++k)
            c[k] = {bits(obj.positions[t.v[k]].x), bits(obj.positions[t.v[k]].y),
                    bits(obj.positions[t.v[k]].z)};
          const int first = static_cast<int>(std::min_element(c, c + 3) - c);
          std::vector<uint32_t> key = {id};
          for (int k = 0; k < 3; ++k)
            key.insert(key.end(), c[(first + k) % 3].begin(), c[(first + k) % 3].end());
          out.push_back(std::move(key));
        }
      }
    std::sort(out.begin(), out.end());
    return std::make_pair(out, names);
  };
  const auto before = by_material(doc);
  std::vector<int32_t> ids_before;
  for (const Group& g : o.groups)
    ids_before.push_back(g.id);
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_GE(report.groups_reordered, 3u);
  EXPECT_EQ(by_material(doc), before);
  std::vector<int32_t> ids_after;
  for (const Group& g : doc.objects[0].groups)
    ids_after.push_back(g.id);
  EXPECT_EQ(ids_after, ids_before) << "groups keep their order and ids";
  EXPECT_EQ(rendered_triangles(doc).size(), doc.triangle_count());
  expect_valid_and_round_trips(doc);
}

TEST(Reorder, CharactersKeepTracksTransformsAndParents) {
  const Document input = testing::make_character_all_tracks(3);
  Document doc = input;
  ASSERT_TRUE(run(doc).ok());
  ASSERT_EQ(doc.objects.size(), input.objects.size());
  for (size_t i = 0; i < doc.objects.size(); ++i) {
    const Object &a = doc.objects[i], &b = input.objects[i];
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_TRUE(a.pivot == b.pivot);
    EXPECT_TRUE(a.transform == b.transform);
    EXPECT_EQ(a.mirror, b.mirror);
    ASSERT_EQ(a.tracks.size(), b.tracks.size());
    for (size_t t = 0; t < a.tracks.size(); ++t) {
      EXPECT_EQ(a.tracks[t].frames, b.tracks[t].frames);
      EXPECT_TRUE(a.tracks[t].values == b.tracks[t].values);
    }
  }
  EXPECT_EQ(rendered_triangles(doc), rendered_triangles(input));
  expect_valid_and_round_trips(doc);
}

TEST(Reorder, IsDeterministic) {
  Document doc = testing::make_large_mesh(5000, 2);
  Rng rng{29};
  shuffle_object(doc.objects[0], rng, false);
  Document a = doc, b = doc;
  ReorderReport ra, rb;
  ASSERT_TRUE(run(a, &ra).ok());
  ASSERT_TRUE(run(b, &rb).ok());
  EXPECT_EQ(first_difference(a, b), "");
  EXPECT_TRUE(write_string(a) == write_string(b));
  EXPECT_EQ(ra.acmr_after, rb.acmr_after);
  EXPECT_EQ(ra.vertices_moved, rb.vertices_moved);
}

TEST(Reorder, EmptyDocumentsAndObjects) {
  Document doc;
  doc.objects.emplace_back().name = "Empty";
  doc.objects.emplace_back().name = "No triangles";
  doc.objects.back().positions = {{1, 2, 3}};
  doc.objects.back().groups.emplace_back();
  ReorderReport report;
  ASSERT_TRUE(run(doc, &report).ok());
  EXPECT_EQ(report.triangles, 0u);
  EXPECT_EQ(report.acmr_before, 0.0);
  EXPECT_EQ(report.acmr_after, 0.0);
  EXPECT_EQ(check_document(doc), "");
}

TEST(Reorder, RejectsBadOptionsAndIndicesWithoutChangingTheDocument) {
  Document doc = make_grid(4, 4, Layout::Separate);
  const Document input = doc;
  ReorderOptions bad = kReorderDefaults;
  bad.cache_size = 2;
  Status s = reorder(doc, bad);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_NE(s.message.find("reorder: cache_size"), std::string::npos) << s.message;
  EXPECT_TRUE(doc == input);

  doc.objects[0].groups[0].tex[0][3][1] = 10'000;
  s = reorder(doc, kReorderDefaults);
  EXPECT_EQ(s.code, Status::Code::InvalidInput);
  EXPECT_EQ(s.message.rfind("reorder: objects[0] (Grid): texture index 10000", 0), 0u) << s.message;
}

TEST(Reorder, RealFilesKeepTheirSurfacesAndValidity) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    SCOPED_TRACE(path);
    ReadResult r = read_file(path);
    ASSERT_TRUE(r.ok()) << r.error()->format();
    Document doc = *r.document;
    ReorderReport report;
    ASSERT_TRUE(run(doc, &report).ok());
    EXPECT_EQ(rendered_triangles(doc), rendered_triangles(*r.document));
    EXPECT_DOUBLE_EQ(report.acmr_before, fifo_acmr(*r.document, 16));
    EXPECT_DOUBLE_EQ(report.acmr_after, fifo_acmr(doc, 16));
    EXPECT_LE(report.acmr_after, report.acmr_before);
    EXPECT_EQ(report.triangles, r.document->triangle_count());
    for (size_t i = 0; i < doc.objects.size(); ++i) {
      // One-layer pre-split before (TV_List = V_List, TI: = I:) means after.
      const Object &a = r.document->objects[i], &b = doc.objects[i];
      bool was = !a.positions.empty() && a.tex_coords.size() == a.positions.size();
      for (const Group& g : a.groups)
        for (size_t t = 0; was && t < g.tex[0].size(); ++t)
          was = g.tex[0][t] == g.triangles[t].v;
      if (!was) continue;
      for (const Group& g : b.groups)
        for (size_t t = 0; t < g.tex[0].size(); ++t)
          ASSERT_EQ(g.tex[0][t], g.triangles[t].v) << b.name << " was pre-split";
    }
    expect_valid_and_round_trips(doc);
  }
}

// ---- the registration ---------------------------------------------------------

struct CancelAfter : Progress {
  int calls_left;
  explicit CancelAfter(int n) : calls_left(n) {}
  bool update(double) override { return calls_left-- > 0; }
};

TEST(ReorderFilter, DescribesItselfWithTheLibraryDefaults) {
  const Filter& f = filters::reorder_filter();
  const FilterInfo& info = f.info();
  EXPECT_EQ(info.id, "reorder");
  EXPECT_FALSE(info.name.empty());
  EXPECT_FALSE(info.description.empty());
  const ParamSpec* cache = info.find_param("cache_size");
  ASSERT_NE(cache, nullptr);
  EXPECT_EQ(cache->type, ParamType::Int);
  EXPECT_EQ(std::get<int64_t>(cache->default_value), kReorderDefaults.cache_size);
  EXPECT_EQ(cache->min, 3);
  ASSERT_NE(info.find_param("triangles"), nullptr);
  EXPECT_EQ(std::get<bool>(info.find_param("triangles")->default_value), kReorderDefaults.triangles);
  ASSERT_NE(info.find_param("vertices"), nullptr);
  EXPECT_EQ(std::get<bool>(info.find_param("vertices")->default_value), kReorderDefaults.vertices);
  ParamSet p = ParamSet::defaults(info);
  EXPECT_NE(p.set_text(info, "cache_size", "2"), "") << "below the range";
}

TEST(ReorderFilter, ApplyReportsNamedOutputsAndHonoursParameters) {
  const Filter& f = filters::reorder_filter();
  Document doc = make_grid(20, 20, Layout::Separate);
  Rng rng{37};
  shuffle_object(doc.objects[0], rng, false);
  ParamSet params = ParamSet::defaults(f.info());
  ASSERT_EQ(params.set_text(f.info(), "cache_size", "8"), "");
  Progress progress;
  const double simulated_before = fifo_acmr(doc, 8);
  FilterResult r = f.apply(doc, params, progress);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  std::map<std::string, OutputValue> out;
  for (const FilterOutput& o : r.outputs)
    out[o.name] = o.value;
  for (const char* name : {"acmr_before", "acmr_after", "cache_size", "triangles", "groups_reordered",
                           "groups_kept", "vertices_moved", "tex_coords_moved", "objects_vertex_order_kept"})
    EXPECT_EQ(out.count(name), 1u) << name;
  EXPECT_DOUBLE_EQ(std::get<double>(out["acmr_before"]), simulated_before);
  EXPECT_DOUBLE_EQ(std::get<double>(out["acmr_after"]), fifo_acmr(doc, 8));
  EXPECT_EQ(std::get<int64_t>(out["cache_size"]), 8);
  EXPECT_EQ(std::get<int64_t>(out["triangles"]), 800);
  EXPECT_NE(r.summary.find("ACMR"), std::string::npos) << r.summary;
  EXPECT_EQ(r.summary.find('\n'), std::string::npos);

  // triangles=false, vertices=false: nothing changes.
  Document untouched = make_grid(6, 6, Layout::Separate);
  shuffle_object(untouched.objects[0], rng, false);
  const Document input = untouched;
  ASSERT_EQ(params.set_text(f.info(), "triangles", "false"), "");
  ASSERT_EQ(params.set_text(f.info(), "vertices", "false"), "");
  ASSERT_TRUE(f.apply(untouched, params, progress).status.ok());
  EXPECT_TRUE(untouched == input);
}

TEST(ReorderFilter, CancellationLeavesAValidDocument) {
  const Filter& f = filters::reorder_filter();
  Document doc = testing::make_large_mesh(3000, 5);
  Rng rng{41};
  shuffle_object(doc.objects[0], rng, false);
  const auto before = rendered_triangles(doc);
  CancelAfter cancel(3); // stops after a few groups
  FilterResult r = f.apply(doc, ParamSet::defaults(f.info()), cancel);
  EXPECT_EQ(r.status.code, Status::Code::Cancelled);
  EXPECT_EQ(check_document(doc), "");
  EXPECT_EQ(rendered_triangles(doc), before);
}

} // namespace
} // namespace aam
