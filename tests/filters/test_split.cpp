// The split filter (filters/split.h): render vertices in the pre-split
// layout, the two-layer layout, unchanged rendered corners, frames,
// materials, and compact as its inverse.
//
// Vertex counts are predicted by hand from the seams (the reasoning is in
// the comments), never taken from the filter's output.
#include "split.h"

#include "compact.h"
#include "core_filters.h"
#include "generators.h"
#include "normals.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace aam {
namespace {

using filters::SplitOptions;
using filters::SplitReport;

// ---- the box with two UV layers --------------------------------------------------------

// Unit cube: vertex v = x + 2y + 4z; faces wound outwards. Face order:
// bottom (z=0), top (z=1), front (y=0), back (y=1), left (x=0), right (x=1).
const uint32_t kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
enum Face { kBottom, kTop, kFront, kBack, kLeft, kRight };

/// The UV of cube vertex `v` on face `f` in a layer that unwraps the four
/// sides as one strip starting (u = 0) and ending (u = 1) at the vertical
/// edge `seam` ((x, y) of that edge; the strip runs front, right, back, left
/// from (0,0), or back, left, front, right from (1,1)), v = z, and each cap
/// as its own island (bottom at u = 2 + x, top at u = 4 + x, v = y). `base`
/// is added to u so the two layers never share a value.
Vec2 box_uv(int seam_x, int seam_y, float base, int f, uint32_t v) {
  const int x = v & 1, y = (v >> 1) & 1, z = (v >> 2) & 1;
  if (f == kBottom) return {base + 2 + x, float(y)};
  if (f == kTop) return {base + 4 + x, float(y)};
  // The strip's columns in order, from the seam round the box.
  static const int order00[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  static const int order11[4][2] = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
  const int(*order)[2] = seam_x == 0 && seam_y == 0 ? order00 : order11;
  int column = 0;
  while (order[column][0] != x || order[column][1] != y)
    ++column;
  // At the seam column, the face that ends the strip takes u = 1.
  const bool last_face = (seam_x == 0 && seam_y == 0) ? f == kLeft : f == kRight;
  if (column == 0 && last_face) column = 4;
  return {base + 0.25f * column, float(z)};
}

/// Index of `uv` in `list`, appended when new.
uint32_t tv_index(std::vector<Vec2>& list, Vec2 uv) {
  for (size_t i = 0; i < list.size(); ++i)
    if (list[i].x == uv.x && list[i].y == uv.y) return static_cast<uint32_t>(i);
  list.push_back(uv);
  return static_cast<uint32_t>(list.size() - 1);
}

Material textured(int id, bool primary, bool secondary) {
  Material m;
  m.id = id;
  m.name = "M" + std::to_string(id);
  m.class_name = "Standard";
  m.primary.flag = primary ? Flag::Yes : Flag::No;
  if (primary) m.primary.texture.file = "wood.png";
  m.secondary.flag = secondary ? Flag::Yes : Flag::No;
  if (secondary) m.secondary.texture.file = "light.png";
  return m;
}

/// A box object: 8 vertices, 12 triangles in one group, one smoothing group,
/// `layers` = {layer 0?, layer 1?}: layer 0 seam at edge (0,0), layer 1 seam
/// at edge (1,1). Streams in file order (layer 0 first).
Object box_object(int material, std::array<bool, 2> layers) {
  Object o;
  o.name = "Box";
  o.material_id = material;
  for (int v = 0; v < 8; ++v)
    o.positions.push_back({float(v & 1), float((v >> 1) & 1), float((v >> 2) & 1)});
  Group& g = o.groups.emplace_back();
  g.id = 0;
  for (int f = 0; f < 6; ++f) {
    const uint32_t* q = kFaces[f];
    for (const std::array<int, 3>& c : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      Triangle t;
      t.v = {q[c[0]], q[c[1]], q[c[2]]};
      t.smoothing = 1;
      g.triangles.push_back(t);
      int stream = 0;
      for (int layer = 0; layer < 2; ++layer) {
        if (!layers[static_cast<size_t>(layer)]) continue;
        TexTriangle tt;
        for (int k = 0; k < 3; ++k)
          tt[static_cast<size_t>(k)] =
              tv_index(o.tex_coords, layer == 0 ? box_uv(0, 0, 0, f, t.v[static_cast<size_t>(k)])
                                                : box_uv(1, 1, 10, f, t.v[static_cast<size_t>(k)]));
        g.tex[static_cast<size_t>(stream++)].push_back(tt);
      }
    }
  }
  return o;
}

/// Materials: 0 = Tx: Y + TS: Y (two streams: layers 0, 1); 1 = Tx: N + TS: Y
/// (one stream, which is layer 1).
Document box_document() {
  Document doc;
  doc.header = Header::Mesh;
  doc.materials = {textured(0, true, true), textured(1, false, true)};
  doc.objects.push_back(box_object(0, {true, true}));
  doc.objects.push_back(box_object(1, {false, true}));
  doc.objects[1].name = "LightmapOnly";
  return doc;
}

// ---- what a renderer sees ----------------------------------------------------------

/// One corner as rendered: position in every frame, normal (when present),
/// UV of layer 0 and of layer 1 (when the group has them), and its group id.
struct Corner {
  std::vector<float> values;
  bool operator==(const Corner& o) const { return values == o.values; }
};

std::array<int, 2> layers_of(const Document& doc, const Object& o, const Group& g) {
  std::array<int, 2> l{-1, -1};
  const int n = g.tex_stream_count();
  for (int s = 0; s < n; ++s)
    l[static_cast<size_t>(s)] = texture_layer_of_stream(group_material(doc, o, g), n, s);
  return l;
}

/// Every corner of every object, in order.
std::vector<std::vector<Corner>> rendered(const Document& doc) {
  std::vector<std::vector<Corner>> out;
  for (const Object& o : doc.objects) {
    std::vector<Corner>& corners = out.emplace_back();
    for (const Group& g : o.groups) {
      const std::array<int, 2> layer = layers_of(doc, o, g);
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (size_t k = 0; k < 3; ++k) {
          Corner c;
          const uint32_t v = g.triangles[t].v[k];
          c.values.push_back(static_cast<float>(g.id));
          c.values.push_back(static_cast<float>(g.triangles[t].smoothing));
          const Vec3& p = o.positions[v];
          c.values.insert(c.values.end(), {p.x, p.y, p.z});
          for (const auto& frame : o.frame_positions)
            c.values.insert(c.values.end(), {frame[v].x, frame[v].y, frame[v].z});
          if (!g.normal_indices.empty()) {
            const Vec3& n = o.normals[g.normal_indices[t][k]];
            c.values.insert(c.values.end(), {n.x, n.y, n.z});
          }
          for (int want = 0; want < 2; ++want)
            for (size_t s = 0; s < 2; ++s)
              if (layer[s] == want) {
                const Vec2& uv = o.tex_coords[g.tex[s][t][k]];
                c.values.insert(c.values.end(), {float(want), uv.x, uv.y});
              }
          corners.push_back(c);
        }
    }
  }
  return out;
}

void run_normals(Document& doc) {
  Status s = filters::normals(doc, filters::kNormalsDefaults);
  ASSERT_TRUE(s.ok()) << s.message;
}

void run_split(Document& doc, const SplitOptions& options = filters::kSplitDefaults,
               SplitReport* report = nullptr) {
  Status s = filters::split(doc, options, report);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(check_document(doc), "");
}

/// Fails unless every TI: of `o` is its I: plus the offset of its layer
/// (V for layer 1 when the object uses both layers, else 0).
void expect_pre_split(const Document& doc, const Object& o, bool two_layers) {
  const uint32_t v = static_cast<uint32_t>(o.positions.size());
  for (const Group& g : o.groups) {
    const std::array<int, 2> layer = layers_of(doc, o, g);
    for (size_t s = 0; s < static_cast<size_t>(g.tex_stream_count()); ++s)
      for (size_t t = 0; t < g.triangles.size(); ++t)
        for (size_t k = 0; k < 3; ++k)
          ASSERT_EQ(g.tex[s][t][k], g.triangles[t].v[k] + (two_layers && layer[s] == 1 ? v : 0))
              << o.name << " group " << g.id << " stream " << s << " triangle " << t;
    if (!g.normal_indices.empty()) {
      for (size_t t = 0; t < g.triangles.size(); ++t)
        ASSERT_EQ(g.normal_indices[t], g.triangles[t].v) << o.name << " triangle " << t;
    }
  }
}

Document without_normals(Document doc) {
  for (Object& o : doc.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  return doc;
}

// ---- the tests -------------------------------------------------------------------------

TEST(Split, BoxWithTwoUvLayersSplitsIntoThePredictedVertexCount) {
  // One smoothing group: the normals give one normal per position, so only
  // the UV seams split. At each of the 8 positions meet an x face (left or
  // right), a y face (front or back) and a z face (bottom or top).
  // - The z face is a cap island in both layers: its corner is alone: 1.
  // - The x and y faces are both on the side strip in both layers, so they
  //   share one render vertex, unless the position is on a strip's seam
  //   edge, where that layer gives them different UVs: 2.
  //   Layer 0's seam is the edge (x, y) = (0, 0): vertices 0 and 4;
  //   layer 1's seam is the edge (1, 1): vertices 3 and 7.
  // Total: 4 seam positions x 3 + 4 other positions x 2 = 20.
  // The lighting-map-only box (one stream, layer 1 by its material): only
  // layer 1's seam splits: 2 x 3 + 6 x 2 = 18.
  Document doc = box_document();
  ASSERT_EQ(check_document(doc), "");
  // Before: 8 vertices each; layer 0 has 5 strip columns x 2 rows + 2 caps
  // x 4 = 18 texture vertices, layer 1 as many: 36, and 18.
  ASSERT_EQ(doc.objects[0].tex_coords.size(), 36u);
  ASSERT_EQ(doc.objects[1].tex_coords.size(), 18u);
  run_normals(doc);
  ASSERT_EQ(doc.objects[0].normals.size(), 8u);
  const auto before = rendered(doc);

  SplitReport report;
  run_split(doc, filters::kSplitDefaults, &report);
  const Object& box = doc.objects[0];
  const Object& lightmap = doc.objects[1];
  EXPECT_EQ(box.positions.size(), 20u);
  EXPECT_EQ(lightmap.positions.size(), 18u);
  // Two layers: layer 0 at TV[0..20), layer 1 at TV[20..40).
  EXPECT_EQ(box.tex_coords.size(), 40u);
  expect_pre_split(doc, box, true);
  // One layer: the plain pre-split form, TV as long as V and TI equal to I.
  EXPECT_EQ(lightmap.tex_coords.size(), 18u);
  expect_pre_split(doc, lightmap, false);
  // One normal per vertex.
  EXPECT_EQ(box.normals.size(), 20u);
  EXPECT_EQ(lightmap.normals.size(), 18u);

  // Every corner renders as before.
  EXPECT_TRUE(rendered(doc) == before);

  EXPECT_EQ(report.objects_split, 2u);
  EXPECT_EQ(report.objects_skipped, 0u);
  EXPECT_EQ(report.two_layer_objects, 1u);
  EXPECT_EQ(report.vertices_before, 16u);
  EXPECT_EQ(report.vertices_after, 38u);
  EXPECT_EQ(report.tex_coords_before, 54u);
  EXPECT_EQ(report.tex_coords_after, 58u);
}

TEST(Split, OnlyLayerZeroGivesItsOwnCount) {
  // The box without its layer-1 stream: only layer 0's seam (vertices 0, 4)
  // splits: 2 x 3 + 6 x 2 = 18 vertices, 18 texture vertices.
  Document doc;
  doc.materials = {textured(0, true, false)};
  doc.objects.push_back(box_object(0, {true, false}));
  run_normals(doc);
  run_split(doc);
  EXPECT_EQ(doc.objects[0].positions.size(), 18u);
  EXPECT_EQ(doc.objects[0].tex_coords.size(), 18u);
  expect_pre_split(doc, doc.objects[0], false);
}

TEST(Split, CompactAfterSplitGivesBackTheOriginalCounts) {
  // compact merges equal positions, texture vertices and normals: the
  // split box goes back to 8 vertices, 36 texture vertices (the layers
  // share no value) and 8 normals; the lighting-map box to 8, 18, 8.
  Document doc = box_document();
  run_normals(doc);
  const auto before = rendered(doc);
  run_split(doc);
  filters::CompactReport report;
  Status s = filters::compact(doc, filters::kCompactDefaults, &report);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(check_document(doc), "");
  EXPECT_EQ(doc.objects[0].positions.size(), 8u);
  EXPECT_EQ(doc.objects[0].tex_coords.size(), 36u);
  EXPECT_EQ(doc.objects[0].normals.size(), 8u);
  EXPECT_EQ(doc.objects[1].positions.size(), 8u);
  EXPECT_EQ(doc.objects[1].tex_coords.size(), 18u);
  EXPECT_EQ(doc.objects[1].normals.size(), 8u);
  EXPECT_TRUE(rendered(doc) == before);
}

TEST(Split, SixSmoothingGroupsSplitTheBoxByFace) {
  // One bit per face: every face gets its own normal at each of its
  // corners, so each position has 3 render vertices: 24, whatever the UVs
  // (layer 0's strip never splits a face inside).
  Document doc;
  doc.materials = {textured(0, true, true)};
  doc.objects.push_back(box_object(0, {true, true}));
  for (size_t t = 0; t < 12; ++t)
    doc.objects[0].groups[0].triangles[t].smoothing = 1u << (t / 2);
  run_normals(doc);
  const auto before = rendered(doc);
  run_split(doc);
  EXPECT_EQ(doc.objects[0].positions.size(), 24u);
  EXPECT_EQ(doc.objects[0].tex_coords.size(), 48u);
  expect_pre_split(doc, doc.objects[0], true);
  EXPECT_TRUE(rendered(doc) == before);
}

TEST(Split, WithoutUvsSplitsByPositionAndNormalOnly) {
  // uv = false: one vertex per (position, normal); TV_List and TI: stay.
  // Six groups: 8 positions x 3 normals = 24; one group: 8.
  Document doc = box_document();
  for (size_t t = 0; t < 12; ++t)
    doc.objects[0].groups[0].triangles[t].smoothing = 1u << (t / 2);
  run_normals(doc);
  const Document before = doc;
  const auto corners = rendered(doc);
  SplitOptions options;
  options.uv = false;
  run_split(doc, options);
  EXPECT_EQ(doc.objects[0].positions.size(), 24u);
  EXPECT_EQ(doc.objects[1].positions.size(), 8u);
  for (size_t i = 0; i < 2; ++i) {
    ASSERT_EQ(doc.objects[i].tex_coords.size(), before.objects[i].tex_coords.size());
    for (size_t t = 0; t < before.objects[i].tex_coords.size(); ++t) {
      EXPECT_EQ(doc.objects[i].tex_coords[t].x, before.objects[i].tex_coords[t].x);
      EXPECT_EQ(doc.objects[i].tex_coords[t].y, before.objects[i].tex_coords[t].y);
    }
    EXPECT_TRUE(doc.objects[i].groups[0].tex == before.objects[i].groups[0].tex);
  }
  EXPECT_TRUE(rendered(doc) == corners);
}

TEST(Split, MultiMaterialTrianglesStayOnTheirSubMaterials) {
  // A multi-material with sub 0 = Tx: Y + TS: Y and sub 1 = Tx: N + TS: Y.
  // The box's caps (bottom, top: triangles 0..3) move to group 1, whose one
  // stream is therefore layer 1: its TI: must be I: + V, the sides' layer-0
  // stream I: and layer-1 stream I: + V. The count is still 20: a cap corner
  // is alone at its position through its layer-1 cap UV.
  Document doc;
  Material multi;
  multi.id = 0;
  multi.name = "Multi";
  multi.class_name = "Multi";
  multi.sub_materials = std::vector<Material>{textured(0, true, true), textured(1, false, true)};
  doc.materials.push_back(multi);
  Object o = box_object(0, {true, true});
  Group caps;
  caps.id = 1;
  Group& sides = o.groups[0];
  for (size_t t = 0; t < 4; ++t) {
    caps.triangles.push_back(sides.triangles[t]);
    caps.tex[0].push_back(sides.tex[1][t]); // the caps keep only their layer-1 stream
  }
  sides.triangles.erase(sides.triangles.begin(), sides.triangles.begin() + 4);
  for (auto& stream : sides.tex)
    stream.erase(stream.begin(), stream.begin() + 4);
  o.groups.push_back(caps);
  doc.objects.push_back(o);
  ASSERT_EQ(check_document(doc), "");
  run_normals(doc);
  const auto before = rendered(doc);
  run_split(doc);
  const Object& after = doc.objects[0];
  EXPECT_EQ(after.positions.size(), 20u);
  EXPECT_EQ(after.tex_coords.size(), 40u);
  ASSERT_EQ(after.groups.size(), 2u);
  EXPECT_EQ(after.groups[0].id, 0);
  EXPECT_EQ(after.groups[0].triangles.size(), 8u);
  EXPECT_EQ(after.groups[1].id, 1);
  EXPECT_EQ(after.groups[1].triangles.size(), 4u);
  expect_pre_split(doc, after, true);
  for (size_t t = 0; t < 4; ++t) // spelled out for the layer-1-only group
    for (size_t k = 0; k < 3; ++k)
      EXPECT_EQ(after.groups[1].tex[0][t][k], after.groups[1].triangles[t].v[k] + 20);
  EXPECT_TRUE(rendered(doc) == before); // corners carry their group id

  // The nested generator: every group keeps its id and triangles.
  Document nested = testing::make_nested_multimaterial(2, 3);
  run_normals(nested);
  const auto nested_before = rendered(nested);
  run_split(nested);
  EXPECT_TRUE(rendered(nested) == nested_before);
}

TEST(Split, FullAnimationKeepsFourFramesAndEveryTrajectory) {
  Document doc = testing::make_full_animation(4, 40, 11);
  run_normals(doc);
  const auto before = rendered(doc); // positions of every frame per corner
  run_split(doc);
  ASSERT_EQ(doc.frame_labels.size(), 4u);
  for (const Object& o : doc.objects) {
    ASSERT_EQ(o.frame_positions.size(), 3u);
    for (const auto& f : o.frame_positions)
      EXPECT_EQ(f.size(), o.positions.size());
    expect_pre_split(doc, o, false);
  }
  EXPECT_TRUE(rendered(doc) == before);
}

TEST(Split, VerticesMergeOnlyWhenEqualInEveryFrame) {
  // Full, 2 frames. Vertices 0..2 a triangle; vertex 3 equals vertex 0 in
  // frame 0 only (it moves in frame 1); vertex 4 equals vertex 1 in both.
  // Triangles (0 1 2), (3 2 1) and (0 4 2); no normals, no UVs: 3 merges
  // into nothing (4 vertices stay: 0, 1, 2, 3), 4 merges into 1.
  Document doc;
  doc.header = Header::MeshMultiframe;
  doc.animation_mode = AnimationMode::Full;
  doc.frame_count = 2;
  doc.frame_labels = {0, 1};
  Object& o = doc.objects.emplace_back();
  o.name = "Moving";
  o.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}};
  o.frame_positions = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}}};
  Group& g = o.groups.emplace_back();
  for (const std::array<uint32_t, 3>& v : {std::array<uint32_t, 3>{0, 1, 2}, {3, 2, 1}, {0, 4, 2}}) {
    Triangle t;
    t.v = v;
    g.triangles.push_back(t);
  }
  ASSERT_EQ(check_document(doc), "");
  const auto before = rendered(doc);
  run_split(doc);
  EXPECT_EQ(doc.objects[0].positions.size(), 4u);
  EXPECT_TRUE(rendered(doc) == before);
  EXPECT_TRUE(doc.objects[0].tex_coords.empty());
}

TEST(Split, OutputIsValidAndRoundTripsWithoutItsNormals) {
  for (Document doc : {box_document(), testing::make_large_mesh(3000, 4),
                       testing::make_character_all_tracks(2), testing::make_full_animation(4, 25, 3)}) {
    run_normals(doc);
    run_split(doc);
    ReadResult r = read_memory(write_string(doc));
    ASSERT_TRUE(r.ok()) << (r.error() ? r.error()->format() : "");
    EXPECT_EQ(first_difference(*r.document, without_normals(doc)), "");
  }
}

TEST(Split, SplittingTwiceChangesNothing) {
  Document doc = testing::make_large_mesh(20000, 5);
  run_normals(doc);
  run_split(doc);
  const Document once = doc;
  run_split(doc);
  EXPECT_EQ(first_difference(doc, once), "");
}

TEST(Split, LargeMeshRendersTheSameAndIsPreSplit) {
  // make_large_mesh: two layers with different seams, masks varying by
  // region (some 0), several groups on a multi-material.
  Document doc = testing::make_large_mesh(50000, 2);
  run_normals(doc);
  const auto before = rendered(doc);
  SplitReport report;
  run_split(doc, filters::kSplitDefaults, &report);
  EXPECT_TRUE(rendered(doc) == before);
  expect_pre_split(doc, doc.objects[0], true);
  EXPECT_EQ(doc.objects[0].tex_coords.size(), 2 * doc.objects[0].positions.size());
  EXPECT_EQ(report.vertices_after, doc.objects[0].positions.size());
}

TEST(Split, SkinnedObjectsAreSkipped) {
  Document doc = box_document();
  doc.objects[1].skin.flag = Flag::Yes;
  doc.objects[1].skin.lines = {"opaque weights"};
  const Object skinned = doc.objects[1];
  SplitReport report;
  run_split(doc, filters::kSplitDefaults, &report);
  EXPECT_EQ(report.objects_skipped, 1u);
  EXPECT_EQ(report.objects_split, 1u);
  Document a, b;
  a.objects = {skinned};
  b.objects = {doc.objects[1]};
  EXPECT_EQ(first_difference(a, b), ""); // untouched
}

class Cancel : public Progress {
public:
  bool update(double) override { return false; }
};

TEST(Split, FilterDescribesItsParametersAndReportsOutputs) {
  const Filter& f = filters::split_filter();
  const FilterInfo& info = f.info();
  EXPECT_EQ(info.id, "split");
  const ParamSpec* uv = info.find_param("uv");
  ASSERT_NE(uv, nullptr);
  EXPECT_EQ(uv->type, ParamType::Bool);
  EXPECT_EQ(std::get<bool>(uv->default_value), filters::kSplitDefaults.uv);
  EXPECT_NE(info.description.find("TV[V..2V)"), std::string::npos) << info.description;

  Document doc = box_document();
  run_normals(doc);
  Progress progress;
  FilterResult result = f.apply(doc, ParamSet::defaults(info), progress);
  ASSERT_TRUE(result.status.ok()) << result.status.message;
  std::map<std::string, OutputValue> out;
  for (const FilterOutput& o : result.outputs)
    out[o.name] = o.value;
  EXPECT_EQ(std::get<int64_t>(out.at("vertices_before")), 16);
  EXPECT_EQ(std::get<int64_t>(out.at("vertices_after")), 38);
  EXPECT_EQ(std::get<int64_t>(out.at("tex_coords_before")), 54);
  EXPECT_EQ(std::get<int64_t>(out.at("tex_coords_after")), 58);
  EXPECT_EQ(std::get<int64_t>(out.at("two_layer_objects")), 1);
  EXPECT_NE(result.summary.find("16 -> 38 vertices"), std::string::npos) << result.summary;

  Document other = box_document();
  const Document before = other;
  Cancel cancel;
  result = f.apply(other, ParamSet::defaults(info), cancel);
  EXPECT_EQ(result.status.code, Status::Code::Cancelled);
  EXPECT_TRUE(other == before);
}

} // namespace
} // namespace aam
