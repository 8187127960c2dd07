// weld: the tolerance rule against a brute-force O(n^2) loop, exact welding
// of seam duplicates, unused and degenerate counts (exact collinearity),
// Full frames, colors, skins, sub-materials, the filter registration, and
// the real exporter files.
#include "cleaning_checks.h"
#include "core_filters.h"
#include "generators.h"
#include "test_paths.h"
#include "weld.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace aam {
namespace {

using filters::weld;
using filters::WeldOptions;
using filters::WeldReport;
using testing::TestRng;

// ---- brute force ------------------------------------------------------------

/// The bounding-box diagonal as weld.h defines it (every vertex, every frame).
double bbox_diagonal(const Document& doc) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const Object& o : doc.objects)
    for (size_t f = 0; f <= o.frame_positions.size(); ++f)
      for (const Vec3& p : testing::frame_of(o, f)) {
        const double c[3] = {p.x, p.y, p.z};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], c[a]);
          hi[a] = std::max(hi[a], c[a]);
        }
      }
  const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

bool close(const Vec3& a, const Vec3& b, double d) {
  const double dx = double(a.x) - double(b.x), dy = double(a.y) - double(b.y), dz = double(a.z) - double(b.z);
  return dx * dx + dy * dy + dz * dz <= d * d;
}

/// weld.h's rule, literally: in index order, each used vertex joins the
/// lowest earlier representative close in every frame, else is one.
std::vector<uint32_t> brute_force_representatives(const Object& o, double d, size_t* rep_count) {
  const size_t n = o.positions.size();
  std::vector<char> used(n, 0);
  for (const Group& g : o.groups)
    for (const Triangle& t : g.triangles)
      for (uint32_t v : t.v)
        used[v] = 1;
  std::vector<uint32_t> reps, rep(n, UINT32_MAX);
  for (uint32_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    for (uint32_t r : reps) {
      bool all = true;
      for (size_t f = 0; f <= o.frame_positions.size() && all; ++f)
        all = close(testing::frame_of(o, f)[r], testing::frame_of(o, f)[i], d);
      if (all) {
        rep[i] = r;
        break;
      }
    }
    if (rep[i] == UINT32_MAX) {
      rep[i] = i;
      reps.push_back(i);
    }
  }
  *rep_count = reps.size();
  return rep;
}

/// Compares a weld run (remove_degenerate off, so every triangle stays in
/// place) with the brute-force representatives: two old vertices share a
/// new index exactly when they share a representative, and the new vertex
/// has the representative's positions in every frame.
void expect_matches_brute_force(const Object& before, const Object& after, const std::vector<uint32_t>& rep,
                                size_t rep_count) {
  ASSERT_EQ(after.positions.size(), rep_count);
  ASSERT_EQ(after.groups.size(), before.groups.size());
  std::map<uint32_t, uint32_t> new_of_rep, rep_of_new;
  for (size_t g = 0; g < before.groups.size(); ++g) {
    ASSERT_EQ(after.groups[g].triangles.size(), before.groups[g].triangles.size());
    for (size_t t = 0; t < before.groups[g].triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = before.groups[g].triangles[t].v[k], w = after.groups[g].triangles[t].v[k];
        const uint32_t r = rep[v];
        auto a = new_of_rep.emplace(r, w);
        ASSERT_EQ(a.first->second, w) << "vertex " << v << " (representative " << r << ")";
        auto b = rep_of_new.emplace(w, r);
        ASSERT_EQ(b.first->second, r) << "new vertex " << w << " holds two representatives";
        for (size_t f = 0; f <= before.frame_positions.size(); ++f) {
          const Vec3 p = testing::frame_of(after, f)[w], q = testing::frame_of(before, f)[r];
          ASSERT_TRUE(std::memcmp(&p, &q, sizeof p) == 0) << "vertex " << v << " frame " << f;
        }
      }
  }
}

// ---- point clouds -----------------------------------------------------------

struct CloudSpec {
  uint64_t seed = 1;
  size_t base = 2000;   ///< random points
  float size = 1.0f;    ///< side of the cube they fill
  Vec3 offset{};        ///< added to every point
  float near = 1.7e-4f; ///< planted copies lie within 0 .. 2 * near of their source
  int frames = 1;       ///< Full frames (1 = no animation)
};

/// Random points in a cube, a third of them with 1 to 3 planted copies
/// (some exactly equal, some within `near`, some a bit farther, some copies
/// of copies), shuffled, every vertex used by exactly one triangle corner.
/// With frames > 1, every frame translates all points, and in the last frames
/// some planted copies drift away from their source.
Document make_cloud(const CloudSpec& spec) {
  TestRng rng(spec.seed);
  std::vector<Vec3> points;
  auto random_point = [&] {
    return Vec3{spec.offset.x + rng.range(0, spec.size), spec.offset.y + rng.range(0, spec.size),
                spec.offset.z + rng.range(0, spec.size)};
  };
  for (size_t i = 0; i < spec.base; ++i)
    points.push_back(random_point());
  std::vector<char> planted(points.size(), 0);
  for (size_t i = 0; i < spec.base; i += 3) {
    const int copies = 1 + static_cast<int>(rng.below(3));
    size_t source = i;
    for (int c = 0; c < copies; ++c) {
      Vec3 p = points[source];
      const size_t kind = rng.below(5);
      if (kind > 0) {
        // a random direction, length up to 2 * near
        float dx = rng.range(-1, 1), dy = rng.range(-1, 1), dz = rng.range(-1, 1);
        const float len = std::sqrt(dx * dx + dy * dy + dz * dz) + 1e-6f;
        const float r = spec.near * rng.range(0.0f, 2.0f) / len;
        p = {p.x + dx * r, p.y + dy * r, p.z + dz * r};
      }
      points.push_back(p);
      planted.push_back(1);
      if (kind == 4) source = points.size() - 1; // the next copy derives from this one: chains
    }
    if (rng.below(4) == 0) {
      // An unused vertex close to the source: it must not attract anything.
      const Vec3 p = points[i];
      points.push_back({p.x + 0.6f * spec.near, p.y, p.z});
      planted.push_back(2);
    }
  }
  size_t used = 0;
  for (char k : planted)
    used += k != 2;
  for (; used % 3 != 0; ++used) {
    points.push_back(random_point());
    planted.push_back(0);
  }
  // Shuffle the vertex order (Fisher-Yates with our generator).
  std::vector<size_t> order(points.size());
  for (size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  for (size_t i = order.size(); i > 1; --i)
    std::swap(order[i - 1], order[rng.below(i)]);

  Document doc;
  doc.materials.clear();
  Object& o = doc.objects.emplace_back();
  o.name = "Cloud";
  for (size_t i : order)
    o.positions.push_back(points[i]);
  if (spec.frames > 1) {
    doc.header = Header::MeshMultiframe;
    doc.animation_mode = AnimationMode::Full;
    doc.frame_count = spec.frames;
    doc.frame_labels.clear();
    for (int f = 0; f < spec.frames; ++f)
      doc.frame_labels.push_back(f);
    for (int f = 1; f < spec.frames; ++f) {
      std::vector<Vec3> frame = o.positions;
      for (size_t j = 0; j < frame.size(); ++j) {
        frame[j].x += 0.25f * static_cast<float>(f);
        if (f >= 2 && planted[order[j]] && rng.below(4) == 0) frame[j].y += 10.0f * spec.near;
      }
      o.frame_positions.push_back(std::move(frame));
    }
  }
  std::vector<uint32_t> corners;
  for (uint32_t i = 0; i < o.positions.size(); ++i)
    if (planted[order[i]] != 2) corners.push_back(i);
  for (size_t i = corners.size(); i > 1; --i)
    std::swap(corners[i - 1], corners[rng.below(i)]);
  Group& g = o.groups.emplace_back();
  for (size_t i = 0; i + 2 < corners.size(); i += 3)
    g.triangles.push_back({{corners[i], corners[i + 1], corners[i + 2]}, 1});
  return doc;
}

/// Runs weld at `tolerance` % on the cloud and compares with the brute force;
/// returns the number of vertices merged (for the caller's sanity checks).
size_t check_cloud(const CloudSpec& spec, double tolerance) {
  const Document before = make_cloud(spec);
  EXPECT_EQ(check_document(before), "");
  const double d = bbox_diagonal(before) * (tolerance / 100.0);
  size_t rep_count = 0;
  const std::vector<uint32_t> rep = brute_force_representatives(before.objects[0], d, &rep_count);

  Document doc = before;
  WeldOptions options;
  options.tolerance = tolerance;
  options.remove_degenerate = false;
  WeldReport report;
  const Status s = weld(doc, options, &report);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(report.tolerance_distance, d);
  EXPECT_NO_FATAL_FAILURE(expect_matches_brute_force(before.objects[0], doc.objects[0], rep, rep_count));
  const size_t n = before.objects[0].positions.size();
  size_t unused = 0;
  for (uint32_t r : rep)
    unused += r == UINT32_MAX;
  EXPECT_GT(unused, 0u);
  EXPECT_EQ(report.vertices_merged, n - unused - rep_count);
  EXPECT_EQ(report.vertices_unused, unused);
  EXPECT_EQ(report.vertices_after, rep_count);
  EXPECT_NO_FATAL_FAILURE(testing::expect_valid_round_trip(doc));
  return n - unused - rep_count;
}

TEST(WeldTolerance, MatchesBruteForceOnPlantedNearDuplicates) {
  // Tolerance 0.01 % (the issue's --weld=0.01). The planted copies lie
  // within 0 .. 2 * near of their source, near = d: about half merge.
  for (uint64_t seed : {1u, 2u, 3u}) {
    CloudSpec spec;
    spec.seed = seed;
    spec.near = static_cast<float>(std::sqrt(3.0) * 1e-4);
    const size_t merged = check_cloud(spec, 0.01);
    // The planted copies (about 1300) are a fair mix of within and beyond d.
    EXPECT_GT(merged, 300u) << "seed " << seed;
    EXPECT_LT(merged, 1200u) << "seed " << seed;
  }
}

TEST(WeldTolerance, MatchesBruteForceInDenseClouds) {
  // Larger tolerances in the same cloud: many candidates per grid cell and
  // chains of close points (the rule is not transitive).
  for (double tolerance : {1.0, 3.0, 6.0}) {
    CloudSpec spec;
    spec.seed = 7;
    spec.base = 1500;
    spec.near = 0.02f;
    const size_t merged = check_cloud(spec, tolerance);
    EXPECT_GT(merged, 100u) << tolerance;
  }
}

TEST(WeldTolerance, MatchesBruteForceFarFromTheOrigin) {
  // Coordinates around 3e4: the grid cell is the tolerance, not the
  // coordinates' precision.
  CloudSpec spec;
  spec.seed = 11;
  spec.size = 100.0f;
  spec.offset = {1.0e4f, -2.0e4f, 3.0e4f};
  spec.near = 0.02f;
  EXPECT_GT(check_cloud(spec, 0.01), 100u);
  // A tolerance far below the float spacing there (the cell is then widened
  // to 2^-28 of the coordinates): only equal points can merge.
  spec.base = 900;
  check_cloud(spec, 1e-9);
}

TEST(WeldTolerance, MatchesBruteForceOverFullFrames) {
  // 4 frames; in frames 2 and 3 some planted copies drift 10 * near away:
  // they are close in frames 0 and 1 only and must not merge.
  CloudSpec spec;
  spec.seed = 5;
  spec.frames = 4;
  spec.near = static_cast<float>(std::sqrt(3.0) * 1e-4);
  EXPECT_GT(check_cloud(spec, 0.01), 200u);
  // The drift separates pairs that frame 0 alone would merge.
  const Document cloud = make_cloud(spec);
  Document frame0_only = cloud;
  frame0_only.animation_mode = AnimationMode::None;
  frame0_only.frame_labels = {0};
  frame0_only.objects[0].frame_positions.clear();
  size_t reps_all = 0, reps_first = 0;
  const double d = bbox_diagonal(cloud) * (0.01 / 100.0);
  brute_force_representatives(cloud.objects[0], d, &reps_all);
  brute_force_representatives(frame0_only.objects[0], d, &reps_first);
  EXPECT_GT(reps_all, reps_first + 20);
}

TEST(WeldTolerance, UnusedVerticesDoNotPullVerticesTogether) {
  // Vertex 0 is used by no triangle; 1 and 2 lie 0.0006 on either side of
  // it, 0.0012 apart. The diagonal is sqrt(3), so 0.05 % gives d = 0.000866:
  // 1 and 2 are each within d of 0 but not of each other, so they would both
  // join 0 if unused vertices took part.
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Bridge";
  o.positions = {{0.5f, 0.5f, 0.5f}, {0.5006f, 0.5f, 0.5f}, {0.4994f, 0.5f, 0.5f}, {1, 1, 1}, {0, 0, 0},
                 {0, 1, 0}};
  o.groups.emplace_back().triangles = {{{1, 3, 5}, 0}, {{2, 4, 5}, 0}};
  WeldOptions options;
  options.tolerance = 0.05;
  WeldReport r;
  ASSERT_TRUE(weld(doc, options, &r).ok());
  EXPECT_EQ(r.vertices_merged, 0u);
  EXPECT_EQ(r.vertices_unused, 1u);
  EXPECT_EQ(doc.objects[0].positions.size(), 5u);
}

// ---- exact welding ------------------------------------------------------------

/// A unit cube exported the way 3ds Max does for a box with one UV chart per
/// face: 4 vertices and 4 texture vertices per face, 24 of each. Corner
/// (x, y, z) of the cube is at (x, y, z) in {0, 1}; -0.0 is used for some
/// zeros, which must weld with 0.0.
Document make_seam_cube() {
  Document doc;
  Material m;
  m.id = 0;
  m.class_name = "Standard";
  m.diffuse = Color{0.5f, 0.5f, 0.5f};
  m.primary.flag = Flag::Yes;
  m.primary.texture.file = "box.png";
  doc.materials.push_back(m);
  Object& o = doc.objects.emplace_back();
  o.name = "Box";
  o.material_id = 0;
  // Each face: axis, side, and 4 corners in counter-clockwise order.
  const int faces[6][4][3] = {
      {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
      {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
  };
  const Vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Group& g = o.groups.emplace_back();
  for (int f = 0; f < 6; ++f) {
    const uint32_t base = static_cast<uint32_t>(o.positions.size());
    for (int k = 0; k < 4; ++k) {
      const int* c = faces[f][k];
      // odd faces write their zeros as -0.0
      const float zero = (f % 2) ? -0.0f : 0.0f;
      o.positions.push_back({c[0] ? 1.0f : zero, c[1] ? 1.0f : zero, c[2] ? 1.0f : zero});
      o.tex_coords.push_back(uv[k]);
    }
    g.triangles.push_back({{base, base + 1, base + 2}, 1u << f});
    g.triangles.push_back({{base, base + 2, base + 3}, 1u << f});
    g.tex[0].push_back({base, base + 1, base + 2});
    g.tex[0].push_back({base, base + 2, base + 3});
  }
  return doc;
}

TEST(WeldExact, MergesSeamDuplicatesOfACube) {
  const Document before = make_seam_cube();
  ASSERT_EQ(check_document(before), "");
  Document doc = before;
  WeldReport r;
  ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
  const Object& o = doc.objects[0];
  // A cube has 8 corners; each of the 24 exported vertices is one of them.
  EXPECT_EQ(o.positions.size(), 8u);
  EXPECT_EQ(r.vertices_merged, 16u);
  // 4 distinct UVs (the corners of the unit square), written 6 times.
  EXPECT_EQ(o.tex_coords.size(), 4u);
  EXPECT_EQ(r.tex_coords_merged, 20u);
  EXPECT_EQ(r.vertices_unused + r.tex_coords_unused + r.triangles_repeated_index + r.triangles_zero_area, 0u);
  EXPECT_EQ(o.triangle_count(), 12u);
  // Every corner keeps its position, UV and mask: the rendered triangles are the same.
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  // The 8 remaining positions are the 8 corners.
  std::set<std::string> corners;
  for (const Vec3& p : o.positions)
    corners.insert(testing::vec_text(p));
  EXPECT_EQ(corners.size(), 8u);
  testing::expect_valid_round_trip(doc);

  // Welding again changes nothing.
  Document again = doc;
  ASSERT_TRUE(weld(again, filters::kWeldDefaults, &r).ok());
  EXPECT_EQ(first_difference(again, doc), "");
  EXPECT_EQ(r.vertices_merged + r.tex_coords_merged, 0u);
}

TEST(WeldExact, ATinyToleranceWeldsLikeExactEquality) {
  // d = 1e-300 % of the diagonal is far below any float spacing here: only
  // equal points are that close. The second object lies at the origin only,
  // where the grid's cell comes from its lower bound, not from d.
  Document doc = make_seam_cube();
  Object& zeros = doc.objects.emplace_back();
  zeros.id = 1;
  zeros.name = "Zeros";
  zeros.positions = {{0, 0, 0}, {-0.0f, 0, 0}, {0, 0, 0}};
  zeros.groups.emplace_back().triangles = {{{0, 1, 2}, 0}};
  Document exact = doc, tiny = doc;
  ASSERT_TRUE(weld(exact, filters::kWeldDefaults).ok());
  for (double tolerance : {1e-300, 1e-320}) {
    tiny = doc;
    WeldOptions options;
    options.tolerance = tolerance;
    WeldReport r;
    ASSERT_TRUE(weld(tiny, options, &r).ok());
    EXPECT_GT(r.tolerance_distance, 0.0);
    EXPECT_EQ(first_difference(tiny, exact), "") << tolerance;
    EXPECT_EQ(r.triangles_repeated_index, 1u); // the zeros' triangle
  }
}

TEST(WeldExact, SplitGroupBordersWeldBackAndKeepSubMaterials) {
  // A terrain with a 4-sub multi-material and 6 bands (group ids band % 4):
  // give every group its own copy of the vertices it uses, so the bands
  // touch only through duplicated positions; weld merges them back.
  Document before = testing::make_large_mesh(3000, 3);
  Object& o = before.objects[0];
  const size_t original = o.positions.size();
  std::vector<Vec3> positions;
  for (Group& g : o.groups) {
    std::map<uint32_t, uint32_t> local;
    for (Triangle& t : g.triangles)
      for (uint32_t& v : t.v) {
        auto it = local.emplace(v, static_cast<uint32_t>(positions.size()));
        if (it.second) positions.push_back(o.positions[v]);
        v = it.first->second;
      }
  }
  const size_t split = positions.size();
  o.positions = std::move(positions);
  ASSERT_EQ(check_document(before), "");
  ASSERT_GT(split, original); // the bands share border rows

  Document doc = before;
  WeldReport r;
  ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
  EXPECT_EQ(doc.objects[0].positions.size(), original); // the grid's distinct points
  EXPECT_EQ(r.vertices_merged, split - original);
  EXPECT_EQ(r.triangles_repeated_index + r.triangles_zero_area, 0u);
  // Per triangle (positions, UVs of both layers, mask) the sub-material it
  // renders with is the same, and no group changed id.
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  for (size_t g = 0; g < before.objects[0].groups.size(); ++g)
    EXPECT_EQ(doc.objects[0].groups[g].id, before.objects[0].groups[g].id);
  testing::expect_valid_round_trip(doc);
}

// ---- unused and degenerate ------------------------------------------------------

TEST(WeldDegenerate, CountsUnusedRepeatedAndZeroArea) {
  Document before;
  Object& o = before.objects.emplace_back();
  o.name = "Mixed";
  o.positions = {
      {0, 0, 0},        // 0
      {1, 0, 0},        // 1
      {0, 1, 0},        // 2
      {1, 2, 3},        // 3  collinear with 0 and 4
      {2, 4, 6},        // 4
      {5, 5, 5},        // 5  unused
      {1, 0, 0},        // 6  duplicate of 1
      {2, 0, 0},        // 7  used only by a zero-area triangle
      {0x1p-60f, 0, 0}, // 8  with 9 and 10: area 2^-61, which a double cross product rounds to 0
      {1, 1, 0},        // 9
      {2, 2, 0},        // 10
      {3, 3, 0.5f},     // 11 only in the input's repeated-index triangle
  };
  Group& g = o.groups.emplace_back();
  g.triangles = {
      {{0, 1, 2}, 1},   // kept
      {{11, 11, 2}, 1}, // repeated index in the input
      {{1, 6, 2}, 1},   // repeated after welding (6 == 1)
      {{0, 3, 4}, 1},   // three distinct collinear points: zero area
      {{0, 1, 7}, 1},   // collinear on the x axis: zero area
      {{8, 9, 10}, 1},  // a sliver of positive area: kept
      {{2, 6, 0}, 1},   // kept, with 1's duplicate welded
  };
  ASSERT_EQ(check_document(before), "");
  // The sliver is not collinear; a double cross product says it is.
  ASSERT_FALSE(testing::rational_collinear(o.positions[8], o.positions[9], o.positions[10]));
  {
    const double ux = double(o.positions[9].x) - double(o.positions[8].x);
    const double vx = double(o.positions[10].x) - double(o.positions[8].x);
    ASSERT_EQ(ux * 2.0 - 1.0 * vx, 0.0);
  }

  Document doc = before;
  WeldReport r;
  ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
  EXPECT_EQ(r.triangles_before, 7u);
  EXPECT_EQ(r.triangles_repeated_index, 2u);
  EXPECT_EQ(r.triangles_zero_area, 2u);
  EXPECT_EQ(r.triangles_after, 3u);
  // 6 merged into 1; dropped as unused: 5 (never used), 11, 3, 4 and 7 (only
  // in dropped triangles).
  EXPECT_EQ(r.vertices_merged, 1u);
  EXPECT_EQ(r.vertices_unused, 5u);
  const Object& out = doc.objects[0];
  const std::vector<uint32_t> kept = {0, 1, 2, 8, 9, 10}; // in their old order
  ASSERT_EQ(out.positions.size(), kept.size());
  for (size_t i = 0; i < kept.size(); ++i)
    EXPECT_EQ(testing::vec_text(out.positions[i]), testing::vec_text(o.positions[kept[i]])) << i;
  // The kept triangles, in order, on the new indices: (0,1,2), (8,9,10) -> (3,4,5), (2,6,0) -> (2,1,0).
  ASSERT_EQ(out.groups[0].triangles.size(), 3u);
  EXPECT_EQ(out.groups[0].triangles[0].v, (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(out.groups[0].triangles[1].v, (std::array<uint32_t, 3>{3, 4, 5}));
  EXPECT_EQ(out.groups[0].triangles[2].v, (std::array<uint32_t, 3>{2, 1, 0}));
  testing::expect_valid_round_trip(doc);

  // Without degenerate removal every triangle stays; only the never-used
  // vertex is dropped besides the merge.
  Document all = before;
  WeldOptions keep;
  keep.remove_degenerate = false;
  ASSERT_TRUE(weld(all, keep, &r).ok());
  EXPECT_EQ(r.triangles_after, 7u);
  EXPECT_EQ(r.triangles_repeated_index + r.triangles_zero_area, 0u);
  EXPECT_EQ(r.vertices_merged, 1u);
  EXPECT_EQ(r.vertices_unused, 1u);
  EXPECT_EQ(all.objects[0].positions.size(), 10u);
  EXPECT_EQ(all.objects[0].groups[0].triangles[2].v[0], all.objects[0].groups[0].triangles[2].v[1]);
}

TEST(WeldDegenerate, ZeroAreaMustHoldInEveryFrame) {
  // A triangle collinear in frame 0 that opens in frame 1 is kept; one that
  // is collinear in both is dropped.
  Document doc;
  doc.header = Header::MeshMultiframe;
  doc.animation_mode = AnimationMode::Full;
  doc.frame_count = 2;
  doc.frame_labels = {0, 1};
  Object& o = doc.objects.emplace_back();
  o.name = "Opening";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}};
  o.frame_positions = {{{0, 0, 0}, {1, 1, 0}, {2, 0, 0}, {0, 0, 1}, {1, 0, 1}, {3, 0, 1}}};
  o.groups.emplace_back().triangles = {{{0, 1, 2}, 0}, {{3, 4, 5}, 0}};
  ASSERT_EQ(check_document(doc), "");
  WeldReport r;
  ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
  EXPECT_EQ(r.triangles_zero_area, 1u);
  ASSERT_EQ(doc.objects[0].triangle_count(), 1u);
  EXPECT_EQ(doc.objects[0].frame_positions[0][doc.objects[0].groups[0].triangles[0].v[1]].y, 1.0f);
  testing::expect_frames(doc, 2);
  testing::expect_valid_round_trip(doc);
}

// ---- animation, colors, skins, normals -------------------------------------------

/// make_full_animation with two extra strip vertices: A, equal to vertex 3
/// in every frame, and B, equal to vertex 5 except in frame 2 (0.5 higher),
/// each in one new triangle.
Document full_animation_with_duplicates(uint32_t* a, uint32_t* b) {
  Document doc = testing::make_full_animation(4, 20, 9);
  Object& strip = doc.objects[0];
  *a = static_cast<uint32_t>(strip.positions.size());
  *b = *a + 1;
  strip.positions.push_back(strip.positions[3]);
  strip.positions.push_back(strip.positions[5]);
  for (size_t f = 0; f < strip.frame_positions.size(); ++f) {
    std::vector<Vec3>& p = strip.frame_positions[f];
    p.push_back(p[3]);
    Vec3 moved = p[5];
    if (f + 1 == 2) moved.z += 0.5f;
    p.push_back(moved);
  }
  strip.tex_coords.push_back(strip.tex_coords[3]);
  strip.tex_coords.push_back(strip.tex_coords[5]);
  Group& g = strip.groups[0];
  g.triangles.push_back({{*a, 4, 8}, 1});
  g.tex[0].push_back({*a, 4, 8});
  g.triangles.push_back({{*b, 6, 10}, 1});
  g.tex[0].push_back({*b, 6, 10});
  return doc;
}

TEST(WeldFull, KeepsFramesAndSeparatesVerticesThatMoveApart) {
  uint32_t a = 0, b = 0;
  const Document before = full_animation_with_duplicates(&a, &b);
  ASSERT_EQ(check_document(before), "");
  for (double tolerance : {0.0, 1.0}) {
    Document doc = before;
    WeldOptions options;
    options.tolerance = tolerance;
    WeldReport r;
    ASSERT_TRUE(weld(doc, options, &r).ok());
    testing::expect_frames(doc, 4);
    // A joins vertex 3 (equal in every frame); B stays: 0.5 apart in frame 2
    // (the tolerance is 1 % of a diagonal of about 2.6).
    EXPECT_EQ(r.vertices_merged, 1u) << tolerance;
    EXPECT_EQ(doc.objects[0].positions.size(), 21u) << tolerance;
    const Object& s = doc.objects[0];
    const Triangle& ta = s.groups[0].triangles[s.groups[0].triangles.size() - 2];
    const Triangle& tb = s.groups[0].triangles.back();
    EXPECT_EQ(ta.v[0], 3u) << tolerance;
    EXPECT_NE(tb.v[0], 5u) << tolerance;
    EXPECT_EQ(testing::vec_text(s.frame_positions[1][tb.v[0]]),
              testing::vec_text(before.objects[0].frame_positions[1][b]));
    EXPECT_EQ(testing::vec_text(s.frame_positions[1][5]),
              testing::vec_text(before.objects[0].frame_positions[1][5]));
    if (tolerance == 0.0) {
      // Exact welding moves nothing: every triangle, in every frame, is where it was.
      EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
    }
    testing::expect_valid_round_trip(doc);
  }
}

TEST(WeldColors, VerticesOfDifferentColorsStaySeparate) {
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Painted";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  o.colors = std::vector<Color>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {1, 1, 1}, {0.5f, 0.5f, 0.5f}};
  o.groups.emplace_back().triangles = {{{0, 1, 2}, 0}, {{3, 4, 5}, 0}};
  const Document before = doc;
  for (double tolerance : {0.0, 5.0}) {
    Document d = before;
    WeldOptions options;
    options.tolerance = tolerance;
    WeldReport r;
    ASSERT_TRUE(weld(d, options, &r).ok());
    // 3 has 0's position and color: merged. 4 has 1's position, another color: kept.
    EXPECT_EQ(r.vertices_merged, 1u) << tolerance;
    const Object& w = d.objects[0];
    ASSERT_EQ(w.positions.size(), 5u);
    ASSERT_TRUE(w.colors && w.colors->size() == 5u);
    EXPECT_EQ(w.groups[0].triangles[1].v[0], 0u);
    // Per corner, position and color are those of the input corner.
    for (size_t t = 0; t < 2; ++t)
      for (int k = 0; k < 3; ++k) {
        const uint32_t ov = before.objects[0].groups[0].triangles[t].v[k], nv = w.groups[0].triangles[t].v[k];
        EXPECT_EQ(testing::vec_text(w.positions[nv]), testing::vec_text(before.objects[0].positions[ov]));
        EXPECT_EQ((*w.colors)[nv].g, (*before.objects[0].colors)[ov].g);
        EXPECT_EQ((*w.colors)[nv].b, (*before.objects[0].colors)[ov].b);
      }
    testing::expect_valid_round_trip(d);
  }
}

TEST(WeldSkin, KeepsTheVertexListOfSkinnedObjects) {
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Skinned";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {7, 7, 7}};
  o.skin.flag = Flag::Yes;
  o.skin.lines = {"opaque weights 1", "opaque weights 2"};
  o.groups.emplace_back().triangles = {{{0, 1, 2}, 0}, {{0, 3, 2}, 0}, {{1, 1, 2}, 0}};
  const Document before = doc;
  WeldReport r;
  ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
  EXPECT_EQ(r.objects_vertices_kept, 1u);
  EXPECT_EQ(r.vertices_merged + r.vertices_unused, 0u);
  EXPECT_EQ(doc.objects[0].positions.size(), 5u);
  EXPECT_EQ(doc.objects[0].skin.lines, before.objects[0].skin.lines);
  // Triangles are still cleaned: the repeated index goes; the corner on the
  // duplicate vertex 3 keeps its index (the list is not touched).
  EXPECT_EQ(r.triangles_repeated_index, 1u);
  ASSERT_EQ(doc.objects[0].triangle_count(), 2u);
  EXPECT_EQ(doc.objects[0].groups[0].triangles[1].v[1], 3u);
  testing::expect_valid_round_trip(doc);
}

TEST(WeldNormals, NormalIndicesFollowTheirTrianglesAndUnusedNormalsGo) {
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Lit";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  o.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {0, 0, 1}};
  Group& g = o.groups.emplace_back();
  g.triangles = {{{0, 1, 3}, 0}, {{0, 1, 2}, 0}}; // the first is collinear
  g.normal_indices = {{3, 4, 5}, {0, 6, 2}};
  WeldReport r;
  ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
  EXPECT_EQ(r.triangles_zero_area, 1u);
  // Normals 3, 4, 5 and the never-used 1 go; weld does not merge equal normals (compact does).
  EXPECT_EQ(r.normals_unused, 4u);
  const Object& w = doc.objects[0];
  ASSERT_EQ(w.normals.size(), 3u);
  ASSERT_EQ(w.groups[0].normal_indices.size(), 1u);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(w.normals[w.groups[0].normal_indices[0][k]].z, 1.0f);
  EXPECT_EQ(check_document(doc), "");
}

// ---- multi-materials ---------------------------------------------------------------

TEST(WeldMaterials, NestedMultiMaterialTrianglesStayOnTheirSubMaterials) {
  const Document before = testing::make_nested_multimaterial(2, 3);
  for (double tolerance : {0.0, 0.01}) {
    Document doc = before;
    WeldOptions options;
    options.tolerance = tolerance;
    ASSERT_TRUE(weld(doc, options).ok());
    EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before)) << tolerance;
    testing::expect_valid_round_trip(doc);
  }
}

// ---- the filter --------------------------------------------------------------------

class CancelAfter : public Progress {
public:
  explicit CancelAfter(int calls) : left_(calls) {}
  bool update(double) override { return left_-- > 0; }

private:
  int left_;
};

TEST(WeldFilter, DescribesItsParametersFromTheDefaults) {
  const Filter& f = filters::weld_filter();
  const FilterInfo& info = f.info();
  EXPECT_EQ(info.id, "weld");
  EXPECT_EQ(info.category, FilterCategory::Cleaning);
  const ParamSpec* tol = info.find_param("tolerance");
  ASSERT_NE(tol, nullptr);
  EXPECT_EQ(tol->type, ParamType::Percentage);
  EXPECT_EQ(std::get<double>(tol->default_value), 0.0);
  EXPECT_EQ(tol->min, 0.0);
  EXPECT_EQ(tol->max, 100.0);
  ASSERT_NE(info.find_param("merge_tex_coords"), nullptr);
  EXPECT_EQ(std::get<bool>(info.find_param("remove_degenerate")->default_value), true);
  ParamSet params = ParamSet::defaults(info);
  EXPECT_NE(params.set_text(info, "tolerance", "150"), "");
  EXPECT_EQ(params.set_text(info, "tolerance", "0.01"), "");

  // apply == the direct call, and its outputs are the report's counts.
  CloudSpec spec;
  spec.base = 600;
  spec.near = static_cast<float>(std::sqrt(3.0) * 1e-4);
  const Document cloud = make_cloud(spec);
  Document by_filter = cloud, direct = cloud;
  Progress progress;
  FilterResult result = f.apply(by_filter, params, progress);
  ASSERT_TRUE(result.status.ok()) << result.status.message;
  WeldOptions options;
  options.tolerance = 0.01;
  WeldReport r;
  ASSERT_TRUE(weld(direct, options, &r).ok());
  EXPECT_EQ(first_difference(by_filter, direct), "");
  std::map<std::string, OutputValue> out;
  for (const FilterOutput& o : result.outputs)
    out[o.name] = o.value;
  EXPECT_EQ(std::get<int64_t>(out.at("vertices_merged")), static_cast<int64_t>(r.vertices_merged));
  EXPECT_EQ(std::get<int64_t>(out.at("triangles_zero_area")), static_cast<int64_t>(r.triangles_zero_area));
  EXPECT_EQ(std::get<double>(out.at("tolerance_distance")), r.tolerance_distance);
  EXPECT_GT(r.vertices_merged, 0u);
  EXPECT_NE(result.summary.find("merged " + std::to_string(r.vertices_merged) + " vertices"),
            std::string::npos);
}

TEST(WeldFilter, RejectsBadOptionsAndCancelsCleanly) {
  const Document before = testing::make_full_animation(3, 12, 4);
  Document doc = before;
  WeldOptions bad;
  bad.tolerance = 150;
  EXPECT_EQ(weld(doc, bad).code, Status::Code::InvalidInput);
  bad.tolerance = -1;
  EXPECT_EQ(weld(doc, bad).code, Status::Code::InvalidInput);
  EXPECT_EQ(first_difference(doc, before), "");

  CancelAfter at_once(0);
  EXPECT_EQ(weld(doc, filters::kWeldDefaults, nullptr, &at_once).code, Status::Code::Cancelled);
  EXPECT_EQ(first_difference(doc, before), "");
  // Cancelled after the first object: the document stays valid.
  uint32_t a = 0, b = 0;
  Document two = full_animation_with_duplicates(&a, &b);
  CancelAfter after_one(1);
  EXPECT_EQ(weld(two, filters::kWeldDefaults, nullptr, &after_one).code, Status::Code::Cancelled);
  EXPECT_EQ(two.objects[0].positions.size(), 21u); // the first object was welded
  testing::expect_valid_round_trip(two);
}

TEST(WeldFilter, IsDeterministic) {
  CloudSpec spec;
  spec.seed = 21;
  spec.frames = 3;
  const Document cloud = make_cloud(spec);
  Document a = cloud, b = cloud;
  WeldOptions options;
  options.tolerance = 0.5;
  ASSERT_TRUE(weld(a, options).ok());
  ASSERT_TRUE(weld(b, options).ok());
  EXPECT_TRUE(a == b);
  EXPECT_EQ(write_string(a), write_string(b));
}

// ---- real files --------------------------------------------------------------------

TEST(WeldRealFiles, KeepsEveryNonDegenerateTriangle) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    SCOPED_TRACE(path);
    ReadResult read = read_file(path);
    ASSERT_TRUE(read.ok()) << (read.error() ? read.error()->format() : "");
    const Document before = std::move(*read.document);
    testing::KeyOptions non_degenerate;
    non_degenerate.skip_degenerate = true;
    const std::vector<std::string> expected = testing::triangle_keys(before, non_degenerate);

    Document doc = before;
    WeldReport r;
    ASSERT_TRUE(weld(doc, filters::kWeldDefaults, &r).ok());
    // Exactly the degenerate triangles went: the non-degenerate ones (with
    // their UVs, masks and materials) are all there, and nothing else.
    EXPECT_EQ(testing::triangle_keys(doc), expected);
    EXPECT_EQ(r.triangles_after, expected.size());
    EXPECT_LE(doc.vertex_count(), before.vertex_count());
    testing::expect_valid_round_trip(doc);

    // With the tolerance the output is valid and no larger.
    Document tol = before;
    WeldOptions options;
    options.tolerance = 0.01;
    ASSERT_TRUE(weld(tol, options, &r).ok());
    EXPECT_LE(tol.triangle_count(), doc.triangle_count());
    EXPECT_LE(tol.vertex_count(), doc.vertex_count());
    testing::expect_valid_round_trip(tol);
  }
}

} // namespace
} // namespace aam
