// Invariants every core filter keeps (issue 3, "Filters work on every kind of
// file" and "Done when"), checked through the registrations (X_filter() with
// the default ParamSet), one filter at a time and in the optimize orders:
//   - the document stays valid after every filter and round-trips;
//   - a 4-frame Full file keeps 4 frames with equal vertex counts, and every
//     corner keeps its trajectory (its position in every frame);
//   - every triangle keeps its material (multi-materials: its sub-material)
//     and its corners (positions in every frame, texture coordinates of each
//     layer, normals once computed), up to rotation; only triangles weld may
//     drop as degenerate go missing;
//   - characters keep their tracks, pivots, transforms and parents;
//   - the real exporter files do all of the above.
#include <aam/aamio.h>

#include "core_filters.h"
#include "generators.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace aam {
namespace {

// ---- the steps ----------------------------------------------------------------

struct Step {
  std::string name;
  std::vector<const Filter*> filters;
};

std::vector<Step> all_steps() {
  using namespace filters;
  const Filter *c = &cleanup_filter(), *w = &weld_filter(), *k = &compact_filter(), *n = &normals_filter(),
               *s = &split_filter(), *r = &reorder_filter();
  return {
      {"cleanup", {c}},
      {"weld", {w}},
      {"compact", {k}},
      {"normals", {n}},
      {"split", {s}},
      {"reorder", {r}},
      {"cleanup weld normals split reorder", {c, w, n, s, r}},
      {"cleanup weld normals compact reorder", {c, w, n, k, r}},
      {"cleanup weld reorder (default recipe)", {c, w, r}},
      {"split compact", {s, k}},
  };
}

bool is_snake_case(const std::string& s) {
  if (s.empty() || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  for (char ch : s)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) return false;
  return true;
}

/// Runs `f` with its defaults and checks the contract of one run: success,
/// a valid document, outputs with unique snake_case names, a one-line summary.
void apply_checked(const Filter& f, Document& doc) {
  const FilterInfo& info = f.info();
  Progress progress;
  FilterResult r = f.apply(doc, ParamSet::defaults(info), progress);
  ASSERT_TRUE(r.status.ok()) << info.id << ": " << r.status.message;
  ASSERT_EQ(check_document(doc), "") << "after " << info.id;
  std::set<std::string> names;
  for (const FilterOutput& o : r.outputs) {
    EXPECT_TRUE(is_snake_case(o.name)) << info.id << ": output '" << o.name << "'";
    EXPECT_TRUE(names.insert(o.name).second) << info.id << ": output '" << o.name << "' twice";
  }
  EXPECT_FALSE(r.summary.empty()) << info.id;
  EXPECT_EQ(r.summary.find('\n'), std::string::npos) << info.id << ": " << r.summary;
}

// ---- what a document renders ---------------------------------------------------

/// Float bits compared as numbers: -0.0 counts as 0.0 (weld merges them).
uint32_t value_bits(float f) {
  f += 0.0f;
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

/// A material's content without its id and names (cleanup may renumber
/// materials and merge identical ones), as canonical AAM text.
std::string material_key(const Material* m) {
  if (!m) return "(no material)";
  Material copy = *m;
  copy.id = 0;
  auto strip = [](Material& mat, auto& self) -> void {
    mat.name.reset();
    if (mat.sub_materials)
      for (Material& s : *mat.sub_materials)
        self(s, self);
  };
  strip(copy, strip);
  Document d;
  d.materials.push_back(std::move(copy));
  return write_string(d);
}

struct SurfaceOptions {
  bool texture = true;  ///< corners carry their texture coordinates (per layer)
  bool normals = false; ///< corners carry their normal
};

/// One rendered triangle: object name, material key, then per corner its
/// trajectory, texture coordinate of each layer (by layer, not stream) and
/// normal; rotated so the smallest corner comes first (winding kept).
struct Rendered {
  std::vector<uint32_t> key;
  bool degenerate = false; ///< repeated position or zero area in frame 0 (weld may drop it)
  bool operator<(const Rendered& o) const { return key < o.key; }
  bool operator==(const Rendered& o) const { return key == o.key; }
};

bool degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
  const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  return nx == 0 && ny == 0 && nz == 0;
}

std::vector<Rendered> surface(const Document& doc, SurfaceOptions opt) {
  std::map<std::string, uint32_t> ids; // material and object keys, numbered
  auto id_of = [&](const std::string& s) {
    return ids.emplace(s, static_cast<uint32_t>(ids.size())).first->second;
  };
  std::vector<Rendered> out;
  for (const Object& o : doc.objects)
    for (const Group& g : o.groups) {
      const Material* m = group_material(doc, o, g);
      const uint32_t object_key = id_of("object " + o.name), material = id_of(material_key(m));
      const int streams = g.tex_stream_count();
      for (size_t t = 0; t < g.triangles.size(); ++t) {
        std::vector<uint32_t> corner[3];
        for (int k = 0; k < 3; ++k) {
          std::vector<uint32_t>& c = corner[k];
          const uint32_t v = g.triangles[t].v[k];
          auto push3 = [&](const Vec3& p) {
            c.insert(c.end(), {value_bits(p.x), value_bits(p.y), value_bits(p.z)});
          };
          push3(o.positions[v]);
          for (const auto& f : o.frame_positions)
            push3(f[v]);
          if (o.colors && o.colors->size() == o.positions.size()) {
            const Color& col = (*o.colors)[v];
            push3({col.r, col.g, col.b});
          }
          if (opt.texture) {
            uint32_t uv[2][2] = {{~0u, ~0u}, {~0u, ~0u}};
            for (int s = 0; s < streams; ++s) {
              const int layer = texture_layer_of_stream(m, streams, s);
              const Vec2& p = o.tex_coords[g.tex[s][t][k]];
              uv[layer][0] = value_bits(p.x);
              uv[layer][1] = value_bits(p.y);
            }
            c.insert(c.end(), {uv[0][0], uv[0][1], uv[1][0], uv[1][1]});
          }
          if (opt.normals) {
            if (g.normal_indices.empty())
              c.insert(c.end(), {~0u, ~0u, ~0u});
            else
              push3(o.normals[g.normal_indices[t][k]]);
          }
        }
        int first = 0;
        for (int k = 1; k < 3; ++k)
          if (corner[k] < corner[first]) first = k;
        Rendered r;
        r.key.push_back(object_key);
        r.key.push_back(material);
        for (int k = 0; k < 3; ++k)
          r.key.insert(r.key.end(), corner[(first + k) % 3].begin(), corner[(first + k) % 3].end());
        const Triangle& tri = g.triangles[t];
        r.degenerate = degenerate(o.positions[tri.v[0]], o.positions[tri.v[1]], o.positions[tri.v[2]]);
        out.push_back(std::move(r));
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

/// `after` must be `before` less some degenerate triangles (as multisets);
/// fails with the first triangle that appeared or vanished otherwise.
void expect_same_surface(const std::vector<Rendered>& before, const std::vector<Rendered>& after,
                         const std::string& what) {
  std::vector<Rendered> vanished, appeared;
  std::set_difference(before.begin(), before.end(), after.begin(), after.end(), std::back_inserter(vanished));
  std::set_difference(after.begin(), after.end(), before.begin(), before.end(), std::back_inserter(appeared));
  EXPECT_TRUE(appeared.empty()) << what << ": " << appeared.size() << " triangle(s) appeared";
  size_t lost = 0;
  for (const Rendered& r : vanished)
    lost += !r.degenerate;
  EXPECT_EQ(lost, 0u) << what << ": " << lost << " non-degenerate triangle(s) vanished (" << vanished.size()
                      << " in all)";
}

Document without_normals(Document doc) {
  for (Object& o : doc.objects) {
    o.normals.clear();
    for (Group& g : o.groups)
      g.normal_indices.clear();
  }
  return doc;
}

bool has_normals(const Document& doc) {
  for (const Object& o : doc.objects)
    if (!o.normals.empty()) return true;
  return false;
}

/// Text and binary output read back to the same document. (Warnings are
/// allowed: a wrapped group id stays wrapped, and XVR accepts it.)
void expect_round_trip(const Document& doc) {
  for (Encoding encoding : {Encoding::Text, Encoding::Binary}) {
    WriteOptions options;
    options.encoding = encoding;
    ReadResult r = read_memory(write_string(doc, options));
    ASSERT_TRUE(r.ok()) << encoding_name(encoding) << ": " << r.error()->format();
    EXPECT_EQ(first_difference(doc, *r.document), "") << encoding_name(encoding);
  }
}

/// Whether every TI: of the object is its I: plus a fixed multiple of the
/// vertex count per group and stream, with TV_List a whole multiple of
/// V_List (the layout split writes). Objects without TI: lines count as
/// pre-split.
bool pre_split(const Object& o) {
  const size_t nv = o.positions.size();
  bool any = false;
  for (const Group& g : o.groups)
    for (const auto& stream : g.tex)
      for (size_t t = 0; t < stream.size(); ++t) {
        any = true;
        const long offset = long(stream[0][0]) - long(g.triangles[0].v[0]);
        for (int k = 0; k < 3; ++k)
          if (long(stream[t][k]) - long(g.triangles[t].v[k]) != offset) return false;
        if (offset < 0 || nv == 0 || offset % long(nv) != 0) return false;
      }
  return !any || (nv > 0 && o.tex_coords.size() % nv == 0);
}

/// Runs a step on a copy of `input`, checking after every filter what holds
/// for any document, plus `after_each` (for the kind of document), and at
/// the end the rendered surface and the round trip.
template <class Check>
Document run_step(const Step& step, const Document& input, const std::string& what, Check&& after_each) {
  SCOPED_TRACE(what + ", step '" + step.name + "'");
  Document doc = input;
  const auto surface_before = surface(input, {});
  Document after_normals;
  bool normals_seen = false;
  std::vector<char> split_objects; // after split: which objects it left pre-split
  for (const Filter* f : step.filters) {
    apply_checked(*f, doc);
    if (::testing::Test::HasFatalFailure()) return doc;
    if (f->info().id == "split") {
      split_objects.clear();
      for (const Object& o : doc.objects)
        split_objects.push_back(pre_split(o));
    } else if (!split_objects.empty() && f->info().id == "reorder") {
      EXPECT_EQ(split_objects.size(), doc.objects.size());
      for (size_t i = 0; i < doc.objects.size() && i < split_objects.size(); ++i) {
        if (split_objects[i]) {
          EXPECT_TRUE(pre_split(doc.objects[i])) << doc.objects[i].name << ": reorder after split";
        }
      }
    }
    EXPECT_LE(doc.triangle_count(), input.triangle_count()) << "after " << f->info().id;
    after_each(doc, f->info().id);
    if (f->info().id == "normals") {
      after_normals = doc;
      normals_seen = true;
      for (const Object& o : doc.objects)
        for (const Group& g : o.groups)
          EXPECT_EQ(g.normal_indices.size(), g.triangles.size())
              << o.name << ": normals gives every corner one";
    }
  }
  expect_same_surface(surface_before, surface(doc, {}), what + " after '" + step.name + "'");
  if (normals_seen && has_normals(doc)) // later filters keep each corner's normal (or clear them all)
    expect_same_surface(surface(after_normals, {true, true}), surface(doc, {true, true}),
                        what + ": normals after '" + step.name + "'");
  expect_round_trip(without_normals(doc));
  return doc;
}

void no_extra_check(const Document&, const std::string&) {}

// ---- inputs ---------------------------------------------------------------------

/// make_full_animation(4, ...) plus, in object 0, a copy of vertex 5 that
/// follows it in every frame (weld may merge it) and a copy of vertex 6 that
/// is at vertex 6 in frame 0 only (weld must not), each used by a triangle.
Document full_animation_with_twins() {
  Document doc = testing::make_full_animation(4, 40, 3);
  Object& o = doc.objects[0];
  const uint32_t twin = static_cast<uint32_t>(o.positions.size());
  o.positions.push_back(o.positions[5]);
  o.positions.push_back(o.positions[6]);
  o.tex_coords.push_back(o.tex_coords[5]);
  o.tex_coords.push_back(o.tex_coords[6]);
  for (size_t f = 0; f < o.frame_positions.size(); ++f) {
    std::vector<Vec3>& p = o.frame_positions[f];
    p.push_back(p[5]);
    Vec3 moved = p[6];
    moved.z += 0.25f * static_cast<float>(f + 1);
    p.push_back(moved);
  }
  Group& g = o.groups[0];
  for (const Triangle& t : {Triangle{{twin, 3, 1}, 1}, Triangle{{twin + 1, 8, 10}, 1}}) {
    g.triangles.push_back(t);
    g.tex[0].push_back(t.v);
  }
  return doc;
}

void expect_four_full_frames(const Document& doc, const std::string& after) {
  EXPECT_EQ(doc.animation_mode, AnimationMode::Full) << "after " << after;
  EXPECT_EQ(doc.frame_labels, (std::vector<int32_t>{0, 1, 2, 3})) << "after " << after;
  EXPECT_EQ(doc.frame_count, 4) << "after " << after;
  for (const Object& o : doc.objects) {
    ASSERT_EQ(o.frame_positions.size(), 3u) << o.name << " after " << after;
    for (const auto& f : o.frame_positions)
      EXPECT_EQ(f.size(), o.positions.size()) << o.name << " after " << after;
  }
}

/// Multi-materials: make_nested_multimaterial(1, 4) with an extra group whose
/// id wraps (id 6 of 4 sub-materials: sub-material 2), and the large mesh's
/// 4-way multi-material with two groups per sub-material for some.
std::vector<std::pair<std::string, Document>> multi_material_documents() {
  Document nested = testing::make_nested_multimaterial(1, 4);
  {
    Object& o = nested.objects[0];
    const uint32_t v = static_cast<uint32_t>(o.positions.size()),
                   t = static_cast<uint32_t>(o.tex_coords.size());
    o.positions.insert(o.positions.end(), {{0, 5, 0}, {1, 5, 0}, {1, 6, 0}});
    o.tex_coords.insert(o.tex_coords.end(), {{0, 0}, {1, 0}, {1, 1}});
    Group& g = o.groups.emplace_back();
    g.id = 6;
    g.triangles.push_back({{v, v + 1, v + 2}, 1});
    g.tex[0].push_back({t, t + 1, t + 2});
    g.tex[1].push_back({t + 2, t + 1, t});
  }
  return {{"nested multi-material", std::move(nested)},
          {"large mesh (4 sub-materials, 6 groups)", testing::make_large_mesh(3000, 4)}};
}

/// What makes an object a scene-graph node, by name: cleanup may remove
/// objects without triangles and renumber the rest, so ids are not compared,
/// parents are compared by name.
struct ObjectAnimation {
  std::string name, parent; ///< parent: its name, "" for -1, "(missing)" if no object has that id
  std::optional<std::array<float, 7>> pivot;
  std::optional<int32_t> mirror;
  std::optional<std::array<float, 15>> transform;
  std::optional<std::string> user_prop;
  Flag anim_ctrl, skin;
  std::vector<std::string> skin_lines;
  std::string tracks;   ///< the tracks as the writer writes them
  bool is_node = false; ///< has tracks, Piv: or TM:, or is some object's parent
};

std::vector<ObjectAnimation> animation_of(const Document& doc) {
  std::map<int32_t, std::string> names;
  std::set<int32_t> parents;
  for (const Object& o : doc.objects) {
    names.emplace(o.id, o.name);
    parents.insert(o.parent);
  }
  std::vector<ObjectAnimation> out;
  for (const Object& o : doc.objects) {
    Document one; // the tracks, as text: exact and easy to compare
    Object& copy = one.objects.emplace_back();
    copy.anim_ctrl = o.anim_ctrl;
    copy.tracks = o.tracks;
    const std::string parent = o.parent == -1 ? "" : names.count(o.parent) ? names[o.parent] : "(missing)";
    const bool node = !o.tracks.empty() || o.pivot || o.transform || parents.count(o.id);
    out.push_back({o.name, parent, o.pivot, o.mirror, o.transform, o.user_prop, o.anim_ctrl, o.skin.flag,
                   o.skin.lines, write_string(one), node});
  }
  return out;
}

/// Every node of `before` is in `after` (matched by name, in order) with the
/// same parent, pivot, transform, tracks, ...
void expect_nodes_kept(const std::vector<ObjectAnimation>& before, const std::vector<ObjectAnimation>& after,
                       const std::string& step) {
  std::vector<char> taken(after.size(), 0);
  for (const ObjectAnimation& a : before) {
    if (!a.is_node) continue;
    SCOPED_TRACE(a.name + " after " + step);
    size_t k = 0;
    while (k < after.size() && (taken[k] || after[k].name != a.name))
      ++k;
    ASSERT_LT(k, after.size()) << "a scene-graph node was removed";
    taken[k] = 1;
    const ObjectAnimation& b = after[k];
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_TRUE(a.pivot == b.pivot);
    EXPECT_TRUE(a.mirror == b.mirror);
    EXPECT_TRUE(a.transform == b.transform);
    EXPECT_TRUE(a.user_prop == b.user_prop);
    EXPECT_EQ(a.anim_ctrl, b.anim_ctrl);
    EXPECT_EQ(a.skin, b.skin);
    EXPECT_EQ(a.skin_lines, b.skin_lines);
    EXPECT_EQ(a.tracks, b.tracks);
  }
}

/// Objects the filters must treat specially, in one document: SKIN: Y
/// (opaque per-vertex weights: vertex lists must not change), per-vertex
/// colors (they separate otherwise equal vertices), a material with only a
/// lighting map (Tx: N, TS: Y: its single TI: stream is layer 1), duplicated
/// vertices and texture vertices (weld merges them), an unused vertex, and a
/// degenerate triangle (weld may drop it).
Document odd_objects() {
  Document doc;
  Material lightmap_only;
  lightmap_only.id = 0;
  lightmap_only.name = "Lightmap only";
  lightmap_only.class_name = "Standard";
  lightmap_only.diffuse = Color{0.5f, 0.5f, 0.5f};
  lightmap_only.primary.flag = Flag::No;
  lightmap_only.secondary.flag = Flag::Yes;
  lightmap_only.secondary.texture.file = "light.jpg";
  lightmap_only.secondary.texture.channel = 5;
  doc.materials.push_back(lightmap_only);
  Material plain;
  plain.id = 1;
  plain.name = "Plain";
  plain.class_name = "Standard";
  plain.diffuse = Color{1.0f, 0.0f, 0.0f};
  doc.materials.push_back(plain);

  // A quad strip of 3 quads; every object below starts from it.
  auto strip = [](Object& o, int streams) {
    for (int i = 0; i <= 3; ++i) {
      o.positions.push_back({float(i), 0, 0});
      o.positions.push_back({float(i), 1, 0});
      o.tex_coords.push_back({float(i) / 3, 0});
      o.tex_coords.push_back({float(i) / 3, 1});
    }
    Group& g = o.groups.emplace_back();
    for (uint32_t i = 0; i < 3; ++i) {
      const uint32_t a = 2 * i, b = a + 2, c = a + 3, d = a + 1;
      g.triangles.push_back({{a, b, c}, 1});
      g.triangles.push_back({{a, c, d}, 1});
      for (int s = 0; s < streams; ++s) {
        g.tex[s].push_back({a, b, c});
        g.tex[s].push_back({a, c, d});
      }
    }
  };
  Object& skinned = doc.objects.emplace_back();
  skinned.id = 0;
  skinned.name = "Skinned";
  skinned.material_id = 1;
  strip(skinned, 0);
  skinned.groups[0].id = 1;
  skinned.positions.push_back(skinned.positions[0]); // a duplicate, used below
  skinned.groups[0].triangles.push_back({{8, 2, 3}, 2});
  skinned.skin.flag = Flag::Yes;
  skinned.skin.lines = {"9", "0 0 1.0", "1 0 1.0"}; // opaque, one line per vertex in some layout

  Object& colored = doc.objects.emplace_back();
  colored.id = 1;
  colored.name = "Colored";
  colored.material_id = 1;
  strip(colored, 0);
  colored.groups[0].id = 1;
  colored.colors.emplace();
  for (size_t v = 0; v < colored.positions.size(); ++v)
    colored.colors->push_back({float(v % 2), 0.5f, 0.25f});
  // A twin of vertex 2 with another color (must stay apart) and one with the
  // same color (may merge).
  colored.positions.push_back(colored.positions[2]);
  colored.colors->push_back({1.0f, 1.0f, 1.0f});
  colored.positions.push_back(colored.positions[2]);
  colored.colors->push_back((*colored.colors)[2]);
  colored.groups[0].triangles.push_back({{8, 4, 5}, 1});
  colored.groups[0].triangles.push_back({{9, 3, 1}, 1});

  Object& lit = doc.objects.emplace_back();
  lit.id = 2;
  lit.name = "Lightmapped";
  lit.material_id = 0;
  strip(lit, 1);
  lit.groups[0].id = 0;
  lit.positions.push_back({9, 9, 9});          // unused
  lit.tex_coords.push_back(lit.tex_coords[3]); // a duplicate texture vertex, used below
  lit.groups[0].triangles.push_back({{2, 4, 5}, 1});
  lit.groups[0].tex[0].push_back({2, 4, 8});
  lit.groups[0].triangles.push_back({{0, 1, 1}, 1}); // degenerate: repeated index
  lit.groups[0].tex[0].push_back({0, 1, 1});
  return doc;
}

// ---- the tests ------------------------------------------------------------------

TEST(FilterInvariants, TheCoreFiltersAreRegisteredWithDistinctIds) {
  std::set<std::string> ids;
  for (const Filter* f : {&filters::cleanup_filter(), &filters::weld_filter(), &filters::compact_filter(),
                          &filters::normals_filter(), &filters::split_filter(), &filters::reorder_filter(),
                          &filters::simplify_filter()}) {
    const FilterInfo& info = f->info();
    EXPECT_TRUE(is_snake_case(info.id)) << info.id;
    EXPECT_TRUE(ids.insert(info.id).second) << info.id;
    EXPECT_FALSE(info.name.empty()) << info.id;
    EXPECT_FALSE(info.description.empty()) << info.id;
    for (const ParamSpec& p : info.params) {
      EXPECT_TRUE(is_snake_case(p.name)) << info.id << "." << p.name;
      EXPECT_FALSE(p.help.empty()) << info.id << "." << p.name;
      // The default must pass the filter's own checks.
      ParamSet set = ParamSet::defaults(info);
      EXPECT_EQ(set.set(info, p.name, p.default_value), "") << info.id << "." << p.name;
    }
  }
  EXPECT_EQ(ids,
            (std::set<std::string>{"cleanup", "weld", "compact", "normals", "split", "reorder", "simplify"}));
}

TEST(FilterInvariants, FullAnimationKeepsFourFramesAndItsMotion) {
  const Document input = full_animation_with_twins();
  ASSERT_EQ(check_document(input), "");
  for (const Step& step : all_steps()) {
    Document out = run_step(step, input, "4-frame Full", expect_four_full_frames);
    if (::testing::Test::HasFatalFailure()) return;
    // The surface check compares trajectories, so a weld that merged the
    // frame-0-only twin fails above. Weld alone: the strip's 40 vertices are
    // distinct (x = 0.1 * (i / 2), y = i % 2), the twin that follows vertex 5
    // in every frame merges, the other stays: 41.
    if (step.name == "weld") {
      EXPECT_EQ(out.objects[0].positions.size(), 41u);
    }
  }
}

TEST(FilterInvariants, MultiMaterialTrianglesKeepTheirSubMaterials) {
  for (const auto& [what, input] : multi_material_documents()) {
    ASSERT_EQ(check_document(input), "") << what;
    for (const Step& step : all_steps()) {
      run_step(step, input, what, no_extra_check);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(FilterInvariants, SkinnedColoredAndLightmapOnlyObjectsKeepTheirSurfaces) {
  const Document input = odd_objects();
  ASSERT_EQ(check_document(input), "");
  for (const Step& step : all_steps()) {
    run_step(step, input, "odd objects", [&](const Document& doc, const std::string& after) {
      ASSERT_EQ(doc.objects.size(), 3u) << "after " << after;
      const Object &skinned = doc.objects[0], &before = input.objects[0];
      EXPECT_EQ(skinned.skin.lines, before.skin.lines) << "after " << after;
      ASSERT_EQ(skinned.positions.size(), before.positions.size())
          << "SKIN: Y vertices must stay, after " << after;
      for (size_t v = 0; v < before.positions.size(); ++v)
        EXPECT_TRUE(skinned.positions[v].x == before.positions[v].x &&
                    skinned.positions[v].y == before.positions[v].y &&
                    skinned.positions[v].z == before.positions[v].z)
            << "SKIN: Y vertex " << v << " moved after " << after;
    });
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(FilterInvariants, CharactersKeepTracksPivotsTransformsAndParents) {
  // As generated (every bone has a box), and with the root bone's geometry
  // removed: an animated parent without triangles is still a scene-graph
  // node and must survive cleanup.
  Document bare_root = testing::make_character_all_tracks(6);
  {
    Object& root = bare_root.objects[0];
    ASSERT_EQ(root.parent, -1);
    root.positions.clear();
    root.tex_coords.clear();
    root.groups.clear();
  }
  for (const auto& [what, document] :
       {std::make_pair(std::string("character"), testing::make_character_all_tracks(6)),
        std::make_pair(std::string("character with a bare root"), bare_root)}) {
    const Document& input = document; // C++17 lambdas cannot capture a structured binding
    ASSERT_EQ(check_document(input), "") << what;
    const auto animation = animation_of(input);
    for (const Step& step : all_steps()) {
      run_step(step, input, what, [&](const Document& doc, const std::string& after) {
        EXPECT_EQ(doc.header, Header::Character) << "after " << after;
        EXPECT_EQ(doc.animation_mode, AnimationMode::Keyframe) << "after " << after;
        EXPECT_EQ(doc.frame_count, 100) << "after " << after;
        EXPECT_EQ(doc.objects.size(), input.objects.size()) << "every object is a node here";
        expect_nodes_kept(animation, animation_of(doc), after);
      });
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(FilterInvariants, RealFiles) {
  AAM_REQUIRE_REAL_FILES();
  for (const std::string& path : testing::real_files()) {
    ReadResult r = read_file(path);
    ASSERT_TRUE(r.ok()) << r.error()->format();
    const Document& input = *r.document;
    const std::string name = path.substr(path.find_last_of('/') + 1);
    const auto animation = animation_of(input);
    // Parents stay resolvable: every Par: names an object (or -1).
    auto parents_resolve = [](const Document& doc) {
      std::set<int32_t> ids;
      for (const Object& o : doc.objects)
        ids.insert(o.id);
      for (const Object& o : doc.objects)
        if (o.parent != -1 && !ids.count(o.parent)) return false;
      return true;
    };
    const bool parents_before = parents_resolve(input);
    for (const Step& step : all_steps()) {
      run_step(step, input, name, [&](const Document& doc, const std::string& after) {
        EXPECT_EQ(doc.header, input.header) << "after " << after;
        EXPECT_EQ(doc.animation_mode, input.animation_mode) << "after " << after;
        EXPECT_EQ(doc.frame_labels, input.frame_labels) << "after " << after;
        if (parents_before) {
          EXPECT_TRUE(parents_resolve(doc)) << "a Par: names a removed object after " << after;
        }
        expect_nodes_kept(animation, animation_of(doc), after);
      });
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
}

} // namespace
} // namespace aam
