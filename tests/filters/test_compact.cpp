// compact: undoing a hand-made pre-split object back to its original counts,
// Full frames, colors, skins, sub-materials, the filter registration, and
// the real exporter files.
#include "cleaning_checks.h"
#include "compact.h"
#include "core_filters.h"
#include "generators.h"
#include "split.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <map>
#include <tuple>

namespace aam {
namespace {

using filters::compact;
using filters::CompactReport;

/// A cube with separate lists, as an older exporter writes it: 8 positions;
/// layer 0 a cross-shaped unwrap (14 texture vertices: 6 faces sharing the
/// cross's inner edges); layer 1 a lighting map with its own chart per face
/// (24 texture vertices, stored after layer 0's); 6 face normals.
Document make_separate_cube() {
  Document doc;
  Material m;
  m.id = 0;
  m.class_name = "Standard";
  m.diffuse = Color{0.8f, 0.8f, 0.8f};
  m.primary.flag = Flag::Yes;
  m.primary.texture.file = "crate.png";
  m.secondary.flag = Flag::Yes;
  m.secondary.texture.file = "crate_light.png";
  m.secondary.texture.channel = 5;
  doc.materials.push_back(m);

  Object& o = doc.objects.emplace_back();
  o.name = "Crate";
  o.material_id = 0;
  for (int i = 0; i < 8; ++i)
    o.positions.push_back({float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
  // The cross: row 0 has points 0, 1 at x = 2, 3; rows 1 and 2 have x = 0..4
  // (points 2..6 and 7..11); row 3 has points 12, 13 at x = 2, 3.
  const float cross[14][2] = {{2, 0}, {3, 0}, {0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1},
                              {0, 2}, {1, 2}, {2, 2}, {3, 2}, {4, 2}, {2, 3}, {3, 3}};
  for (const auto& c : cross)
    o.tex_coords.push_back({c[0] / 4, c[1] / 4});
  // Faces: position quad, layer-0 quad (cross cells), normal.
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const uint32_t uv0[6][4] = {{0, 1, 5, 4},  {2, 3, 8, 7},   {3, 4, 9, 8},
                              {4, 5, 10, 9}, {5, 6, 11, 10}, {9, 10, 13, 12}};
  const Vec3 normals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {-1, 0, 0}, {1, 0, 0}};
  for (const Vec3& n : normals)
    o.normals.push_back(n);
  Group& g = o.groups.emplace_back();
  for (uint32_t f = 0; f < 6; ++f) {
    // The lighting map: face f's chart in its own cell (v in 0.6..0.67, which
    // the cross never uses), 4 texture vertices.
    const uint32_t lm = static_cast<uint32_t>(o.tex_coords.size());
    const float u = 0.5f + 0.08f * float(f);
    o.tex_coords.push_back({u, 0.6f});
    o.tex_coords.push_back({u + 0.07f, 0.6f});
    o.tex_coords.push_back({u + 0.07f, 0.67f});
    o.tex_coords.push_back({u, 0.67f});
    for (const auto& c : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      g.triangles.push_back({{faces[f][c[0]], faces[f][c[1]], faces[f][c[2]]}, 1u << f});
      g.tex[0].push_back({uv0[f][c[0]], uv0[f][c[1]], uv0[f][c[2]]});
      g.tex[1].push_back({lm + c[0], lm + c[1], lm + c[2]});
      g.normal_indices.push_back({f, f, f});
    }
  }
  return doc;
}

/// The pre-split layout, built by hand: one vertex per distinct corner
/// (position, layer-0 UV, layer-1 UV, normal) in order of first use;
/// TV_List = layer 0 at [0, V) and layer 1 at [V, 2V); TI: 0 = I:, TI: 1 =
/// I: + V; one normal per vertex, normal_indices = I:. Full frames and
/// per-vertex colors follow the vertices.
Document pre_split(const Document& in) {
  Document doc = in;
  for (Object& o : doc.objects) {
    const Object src = o;
    std::map<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>, uint32_t> vertex_of;
    std::vector<std::tuple<uint32_t, uint32_t, uint32_t, uint32_t>> corners;
    for (Group& g : o.groups)
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
          const auto key = std::make_tuple(g.triangles[t].v[k], g.tex[0].empty() ? 0u : g.tex[0][t][k],
                                           g.tex[1].empty() ? 0u : g.tex[1][t][k],
                                           g.normal_indices.empty() ? 0u : g.normal_indices[t][k]);
          auto it = vertex_of.emplace(key, static_cast<uint32_t>(corners.size()));
          if (it.second) corners.push_back(key);
        }
    const uint32_t n = static_cast<uint32_t>(corners.size());
    o.positions.clear();
    for (auto& f : o.frame_positions)
      f.clear();
    if (o.colors) o.colors->clear();
    o.tex_coords.assign(2 * size_t(n), Vec2{});
    o.normals.clear();
    for (uint32_t i = 0; i < n; ++i) {
      const auto [v, t0, t1, nr] = corners[i];
      o.positions.push_back(src.positions[v]);
      for (size_t f = 0; f < o.frame_positions.size(); ++f)
        o.frame_positions[f].push_back(src.frame_positions[f][v]);
      if (o.colors) o.colors->push_back((*src.colors)[v]);
      if (!src.tex_coords.empty()) {
        o.tex_coords[i] = src.tex_coords[t0];
        o.tex_coords[n + i] = src.tex_coords[t1];
      }
      if (!src.normals.empty()) o.normals.push_back(src.normals[nr]);
    }
    for (Group& g : o.groups)
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
          const auto key = std::make_tuple(g.triangles[t].v[k], g.tex[0].empty() ? 0u : g.tex[0][t][k],
                                           g.tex[1].empty() ? 0u : g.tex[1][t][k],
                                           g.normal_indices.empty() ? 0u : g.normal_indices[t][k]);
          const uint32_t v = vertex_of.at(key);
          g.triangles[t].v[k] = v;
          if (!g.tex[0].empty()) g.tex[0][t][k] = v;
          if (!g.tex[1].empty()) g.tex[1][t][k] = v + n;
          if (!g.normal_indices.empty()) g.normal_indices[t][k] = v;
        }
  }
  return doc;
}

/// Per corner, the normal's value (normals are not part of triangle_keys).
std::vector<std::string> normal_keys(const Document& doc) {
  std::vector<std::string> keys;
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups)
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        std::string key;
        for (int k = 0; k < 3; ++k)
          key += testing::vec_text(o.positions[g.triangles[t].v[k]]) + ">" +
                 (g.normal_indices.empty() ? "-" : testing::vec_text(o.normals[g.normal_indices[t][k]])) +
                 ";";
        keys.push_back(key);
      }
  std::sort(keys.begin(), keys.end());
  return keys;
}

TEST(Compact, UndoesAPreSplitCubeToTheOriginalCounts) {
  const Document original = make_separate_cube();
  ASSERT_EQ(check_document(original), "");
  const Document split = pre_split(original);
  ASSERT_EQ(check_document(split), "");
  // Every face has its own lighting-map chart, so every corner of a face is
  // its own render vertex: 6 faces x 4 corners.
  ASSERT_EQ(split.objects[0].positions.size(), 24u);
  ASSERT_EQ(split.objects[0].tex_coords.size(), 48u);
  ASSERT_EQ(split.objects[0].normals.size(), 24u);
  EXPECT_EQ(testing::triangle_keys(split), testing::triangle_keys(original));

  Document doc = split;
  CompactReport r;
  ASSERT_TRUE(compact(doc, filters::kCompactDefaults, &r).ok());
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.positions.size(), 8u);
  EXPECT_EQ(o.tex_coords.size(), 14u + 24u);
  EXPECT_EQ(o.normals.size(), 6u);
  EXPECT_EQ(r.vertices_merged, 24u - 8u);
  EXPECT_EQ(r.tex_coords_merged, 48u - 38u);
  EXPECT_EQ(r.normals_merged, 24u - 6u);
  EXPECT_EQ(r.vertices_unused + r.tex_coords_unused + r.normals_unused, 0u);
  EXPECT_EQ(o.triangle_count(), 12u);
  // Every corner renders as before: position, both UVs, mask, material, normal.
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(original));
  EXPECT_EQ(normal_keys(doc), normal_keys(original));
  testing::expect_valid_round_trip(doc);

  // Compacting again changes nothing.
  Document again = doc;
  ASSERT_TRUE(compact(again, filters::kCompactDefaults, &r).ok());
  EXPECT_EQ(first_difference(again, doc), "");
  EXPECT_TRUE(again.objects[0].normals.size() == 6u);
}

TEST(Compact, NeverDropsATriangle) {
  // Vertices 0 and 3 are equal: the second triangle gets a repeated index
  // and stays (dropping degenerate triangles is weld's job).
  Document doc;
  Object& o = doc.objects.emplace_back();
  o.name = "Pinched";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {9, 9, 9}};
  o.tex_coords = {{0, 0}, {1, 0}, {0, 1}, {0, 0}, {0.5f, 0.5f}};
  Group& g = o.groups.emplace_back();
  g.triangles = {{{0, 1, 2}, 0}, {{0, 3, 1}, 0}};
  g.tex[0] = {{0, 1, 2}, {3, 1, 0}};
  const Document before = doc;
  CompactReport r;
  ASSERT_TRUE(compact(doc, filters::kCompactDefaults, &r).ok());
  ASSERT_EQ(doc.objects[0].triangle_count(), 2u);
  EXPECT_EQ(doc.objects[0].groups[0].triangles[1].v, (std::array<uint32_t, 3>{0, 0, 1}));
  EXPECT_EQ(r.vertices_merged, 1u);
  EXPECT_EQ(r.vertices_unused, 1u);
  EXPECT_EQ(r.tex_coords_merged, 1u);
  EXPECT_EQ(r.tex_coords_unused, 1u);
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);
}

TEST(Compact, FullFramesKeepTheirCountAndMotion) {
  // make_full_animation's strip already has one texture vertex per vertex
  // (TI: equal to I:). Add A, equal to vertex 3 in every frame, and B, equal
  // to vertex 5 except in frame 2.
  Document doc = testing::make_full_animation(4, 20, 9);
  Object& strip = doc.objects[0];
  const uint32_t a = static_cast<uint32_t>(strip.positions.size()), b = a + 1;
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
  strip.groups[0].triangles.push_back({{a, 4, 8}, 1});
  strip.groups[0].tex[0].push_back({a, 4, 8});
  strip.groups[0].triangles.push_back({{b, 6, 10}, 1});
  strip.groups[0].tex[0].push_back({b, 6, 10});
  ASSERT_EQ(check_document(doc), "");
  const Document before = doc;

  CompactReport r;
  ASSERT_TRUE(compact(doc, filters::kCompactDefaults, &r).ok());
  testing::expect_frames(doc, 4);
  EXPECT_EQ(r.vertices_merged, 1u); // A; B moves apart in frame 2
  EXPECT_EQ(doc.objects[0].positions.size(), 21u);
  // Both texture copies have their source's values.
  EXPECT_EQ(r.tex_coords_merged, 2u);
  EXPECT_EQ(doc.objects[0].tex_coords.size(), 20u);
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  testing::expect_valid_round_trip(doc);

  // The same through the pre-split layout of the whole document.
  Document presplit = pre_split(before);
  ASSERT_EQ(check_document(presplit), "");
  ASSERT_TRUE(compact(presplit, filters::kCompactDefaults, &r).ok());
  testing::expect_frames(presplit, 4);
  EXPECT_EQ(presplit.objects[0].positions.size(), 21u);
  EXPECT_EQ(presplit.objects[1].positions.size(), 3u);
  EXPECT_EQ(testing::triangle_keys(presplit), testing::triangle_keys(before));
}

TEST(Compact, ColorsAndSkins) {
  Document doc;
  Object& painted = doc.objects.emplace_back();
  painted.name = "Painted";
  painted.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}};
  painted.colors = std::vector<Color>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {1, 1, 0}};
  painted.groups.emplace_back().triangles = {{{0, 1, 2}, 0}, {{3, 4, 2}, 0}};
  Object& skinned = doc.objects.emplace_back();
  skinned.id = 1;
  skinned.name = "Skinned";
  skinned.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  skinned.skin.flag = Flag::Yes;
  skinned.skin.lines = {"weights"};
  skinned.tex_coords = {{0, 0}, {0, 0}, {1, 1}, {0.5f, 0.5f}};
  Group& g = skinned.groups.emplace_back();
  g.triangles = {{{0, 1, 2}, 0}, {{0, 3, 2}, 0}};
  g.tex[0] = {{0, 1, 2}, {1, 0, 2}};
  const Document before = doc;
  CompactReport r;
  ASSERT_TRUE(compact(doc, filters::kCompactDefaults, &r).ok());
  // 3 has 0's position and color; 4 has 1's position but another color.
  EXPECT_EQ(doc.objects[0].positions.size(), 4u);
  ASSERT_TRUE(doc.objects[0].colors.has_value());
  EXPECT_EQ(doc.objects[0].colors->size(), 4u);
  // The skinned object keeps its 4 vertices; its texture vertices compact (0 == 1; 3 unused).
  EXPECT_EQ(r.objects_vertices_kept, 1u);
  EXPECT_EQ(doc.objects[1].positions.size(), 4u);
  EXPECT_EQ(doc.objects[1].tex_coords.size(), 2u);
  EXPECT_EQ(r.vertices_merged, 1u);
  EXPECT_EQ(r.tex_coords_merged, 1u);
  EXPECT_EQ(r.tex_coords_unused, 1u);
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
  for (size_t t = 0; t < 2; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t ov = before.objects[0].groups[0].triangles[t].v[k],
                     nv = doc.objects[0].groups[0].triangles[t].v[k];
      EXPECT_EQ((*doc.objects[0].colors)[nv].g, (*before.objects[0].colors)[ov].g);
      EXPECT_EQ((*doc.objects[0].colors)[nv].r, (*before.objects[0].colors)[ov].r);
    }
  testing::expect_valid_round_trip(doc);
}

TEST(Compact, MultiMaterialTrianglesStayOnTheirSubMaterials) {
  const Document original = testing::make_nested_multimaterial(2, 3);
  const Document split = pre_split(original);
  ASSERT_EQ(check_document(split), "");
  Document doc = split;
  ASSERT_TRUE(compact(doc, filters::kCompactDefaults).ok());
  EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(original));
  ASSERT_EQ(doc.objects[0].groups.size(), original.objects[0].groups.size());
  for (size_t g = 0; g < doc.objects[0].groups.size(); ++g)
    EXPECT_EQ(doc.objects[0].groups[g].id, original.objects[0].groups[g].id);
  // The generator's lists hold no duplicates: compact gives its counts back.
  EXPECT_EQ(doc.objects[0].positions.size(), original.objects[0].positions.size());
  EXPECT_EQ(doc.objects[0].tex_coords.size(), original.objects[0].tex_coords.size());
  testing::expect_valid_round_trip(doc);

  // And on the large mesh (two layers with different seams, 4 sub-materials).
  const Document large = testing::make_large_mesh(5000, 2);
  Document large_split = pre_split(large);
  ASSERT_GT(large_split.objects[0].positions.size(), large.objects[0].positions.size());
  ASSERT_TRUE(compact(large_split, filters::kCompactDefaults).ok());
  EXPECT_EQ(large_split.objects[0].positions.size(), large.objects[0].positions.size());
  EXPECT_EQ(large_split.objects[0].tex_coords.size(), large.objects[0].tex_coords.size());
  EXPECT_EQ(testing::triangle_keys(large_split), testing::triangle_keys(large));
}

TEST(Compact, UndoesTheSplitFilter) {
  // The round trip: split (one render vertex per distinct position
  // and UV pair, pre-split layout) and then compact give back the counts of
  // a document whose lists hold no duplicates and no unused items.
  for (const Document& original : {testing::make_large_mesh(5000, 2), make_separate_cube()}) {
    Document doc = original;
    for (Object& o : doc.objects) { // split without normals: by position and UVs
      o.normals.clear();
      for (Group& g : o.groups)
        g.normal_indices.clear();
    }
    filters::SplitReport sr;
    ASSERT_TRUE(filters::split(doc, filters::kSplitDefaults, &sr).ok());
    ASSERT_GT(doc.objects[0].positions.size(), original.objects[0].positions.size());
    ASSERT_TRUE(compact(doc, filters::kCompactDefaults).ok());
    EXPECT_EQ(doc.objects[0].positions.size(), original.objects[0].positions.size());
    EXPECT_EQ(doc.objects[0].tex_coords.size(), original.objects[0].tex_coords.size());
    EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(original));
    testing::expect_valid_round_trip(doc);
  }
}

TEST(CompactFilter, DescribesItsParametersAndReportsCounts) {
  const Filter& f = filters::compact_filter();
  EXPECT_EQ(f.info().id, "compact");
  const ParamSpec* normals = f.info().find_param("normals");
  ASSERT_NE(normals, nullptr);
  EXPECT_EQ(std::get<bool>(normals->default_value), filters::kCompactDefaults.normals);
  Document doc = pre_split(make_separate_cube());
  Progress progress;
  FilterResult result = f.apply(doc, ParamSet::defaults(f.info()), progress);
  ASSERT_TRUE(result.status.ok());
  std::map<std::string, OutputValue> out;
  for (const FilterOutput& o : result.outputs)
    out[o.name] = o.value;
  EXPECT_EQ(std::get<int64_t>(out.at("vertices_after")), 8);
  EXPECT_EQ(std::get<int64_t>(out.at("tex_coords_after")), 38);
  EXPECT_EQ(std::get<int64_t>(out.at("normals_after")), 6);
  EXPECT_EQ(result.summary, "vertices 24 -> 8, texture vertices 48 -> 38, normals 24 -> 6");

  // normals=false leaves the normals alone.
  Document keep = pre_split(make_separate_cube());
  filters::CompactOptions options;
  options.normals = false;
  ASSERT_TRUE(compact(keep, options).ok());
  EXPECT_EQ(keep.objects[0].normals.size(), 24u);
  EXPECT_EQ(keep.objects[0].positions.size(), 8u);
}

TEST(CompactRealFiles, KeepsEveryTriangle) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    SCOPED_TRACE(path);
    ReadResult read = read_file(path);
    ASSERT_TRUE(read.ok()) << (read.error() ? read.error()->format() : "");
    const Document before = std::move(*read.document);
    Document doc = before;
    CompactReport r;
    ASSERT_TRUE(compact(doc, filters::kCompactDefaults, &r).ok());
    EXPECT_EQ(doc.triangle_count(), before.triangle_count());
    EXPECT_EQ(testing::triangle_keys(doc), testing::triangle_keys(before));
    EXPECT_LE(doc.vertex_count(), before.vertex_count());
    EXPECT_EQ(r.vertices_before - r.vertices_after, r.vertices_merged + r.vertices_unused);
    testing::expect_valid_round_trip(doc);
  }
}

} // namespace
} // namespace aam
