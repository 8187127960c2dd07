// The format document's own examples (data/spec/, transcribed by hand from
// ../shared/spec/aamformat.txt), read and checked value by value.
//
// Every expected value below is typed from the example text of
// aamformat.txt (the section named in each test), never from program
// output. Floats are compared exactly: the reader must give the float
// nearest to the decimal the file holds, which is what the literal `0.5880f`
// is. The round-trip promises are checked on each file as well.
#include "roundtrip_check.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

namespace {

using aam::AnimationMode;
using aam::Document;
using aam::Flag;
using aam::Header;
using aam::Material;
using aam::Object;
using aam::TrackKind;

std::string spec_path(const std::string& name) {
  return aam::testing::data_dir() + "/spec/" + name;
}

/// Reads data/spec/NAME and fails unless it reads with no diagnostic.
void load(const std::string& name, Document* out) {
  aam::ReadResult r = aam::read_file(spec_path(name));
  ASSERT_TRUE(r.ok()) << name << ": " << (r.error() ? r.error()->format() : std::string("no error?"));
  EXPECT_TRUE(r.diagnostics.empty()) << name << ": " << r.diagnostics.front().format();
  *out = std::move(*r.document);
  // Every transcription is a text file with CR LF line ends.
  EXPECT_EQ(out->encoding, aam::Encoding::Text);
  EXPECT_EQ(out->line_end, aam::LineEnd::CrLf);
}

void expect_color(const std::optional<aam::Color>& c, float r, float g, float b, const char* what) {
  ASSERT_TRUE(c.has_value()) << what;
  EXPECT_EQ(c->r, r) << what;
  EXPECT_EQ(c->g, g) << what;
  EXPECT_EQ(c->b, b) << what;
}

void expect_vec3(const aam::Vec3& v, float x, float y, float z, size_t index) {
  EXPECT_EQ(v.x, x) << "vertex " << index;
  EXPECT_EQ(v.y, y) << "vertex " << index;
  EXPECT_EQ(v.z, z) << "vertex " << index;
}

void expect_vec2(const aam::Vec2& v, float x, float y, size_t index) {
  EXPECT_EQ(v.x, x) << "texture vertex " << index;
  EXPECT_EQ(v.y, y) << "texture vertex " << index;
}

/// The color part of a material body: Name, Class, Am, Di, Sp, Tr, Sh.
struct Colors {
  const char* name;
  const char* class_name;
  std::array<float, 3> am, di, sp;
  float tr, sh;
};

void expect_material_colors(const Material& m, const Colors& e) {
  EXPECT_EQ(m.name, std::optional<std::string>(e.name));
  EXPECT_EQ(m.class_name, std::optional<std::string>(e.class_name));
  EXPECT_FALSE(m.is_multi()) << e.name;
  expect_color(m.ambient, e.am[0], e.am[1], e.am[2], "Am:");
  expect_color(m.diffuse, e.di[0], e.di[1], e.di[2], "Di:");
  expect_color(m.specular, e.sp[0], e.sp[1], e.sp[2], "Sp:");
  EXPECT_EQ(m.transparency, std::optional<float>(e.tr)) << e.name;
  EXPECT_EQ(m.shininess, std::optional<float>(e.sh)) << e.name;
  // The examples have no 3ds Max extras and nothing unknown.
  EXPECT_FALSE(m.wire_size.has_value()) << e.name;
  EXPECT_FALSE(m.shading.has_value()) << e.name;
  EXPECT_TRUE(m.extras.empty()) << e.name;
}

/// Every texture block of the PLAIN example has the same tags apart from FN:
/// and the presence of Ch: (secondary maps only).
void expect_plain_texture(const aam::TextureSlot& slot, const char* file, std::optional<int32_t> channel) {
  ASSERT_EQ(slot.flag, Flag::Yes) << file;
  const aam::Texture& t = slot.texture;
  EXPECT_EQ(t.file, std::optional<std::string>(file));
  EXPECT_EQ(t.filtering, std::optional<std::string>("PYRAMIDAL")) << file;
  EXPECT_EQ(t.channel, channel) << file;
  EXPECT_EQ(t.intensity, std::optional<float>(1.0f)) << file;
  EXPECT_EQ(t.u_angle, std::optional<float>(0.0f)) << file;
  EXPECT_EQ(t.v_angle, std::optional<float>(0.0f)) << file;
  EXPECT_EQ(t.w_angle, std::optional<float>(0.0f)) << file;
  EXPECT_EQ(t.u_offset, std::optional<float>(0.0f)) << file;
  EXPECT_EQ(t.v_offset, std::optional<float>(0.0f)) << file;
  EXPECT_EQ(t.u_tiling, std::optional<float>(1.0f)) << file;
  EXPECT_EQ(t.v_tiling, std::optional<float>(1.0f)) << file;
  EXPECT_TRUE(t.extras.empty()) << file;
}

struct Tri {
  uint32_t a, b, c, s;
};
using TI = std::array<uint32_t, 3>;

void expect_triangles(const aam::Group& g, const std::vector<Tri>& expected) {
  ASSERT_EQ(g.triangles.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    const aam::Triangle& t = g.triangles[k];
    EXPECT_EQ(t.v[0], expected[k].a) << "triangle " << k;
    EXPECT_EQ(t.v[1], expected[k].b) << "triangle " << k;
    EXPECT_EQ(t.v[2], expected[k].c) << "triangle " << k;
    EXPECT_EQ(t.smoothing, expected[k].s) << "triangle " << k;
  }
}

void expect_stream(const std::vector<aam::TexTriangle>& stream, const std::vector<TI>& expected, int which) {
  ASSERT_EQ(stream.size(), expected.size()) << "TI stream " << which;
  for (size_t k = 0; k < expected.size(); ++k)
    EXPECT_EQ(stream[k], expected[k]) << "TI stream " << which << ", triangle " << k;
}

/// The 12 triangles of the one-group box used by the MULTIFRAME and both
/// CHARACTERS examples (identical `I:` lines in the three).
const std::vector<Tri> kBoxTriangles = {
    {0, 2, 3, 2},  {3, 1, 0, 2},  {4, 5, 7, 4},  {7, 6, 4, 4},  {0, 1, 5, 8},  {5, 4, 0, 8},
    {1, 3, 7, 16}, {7, 5, 1, 16}, {3, 2, 6, 32}, {6, 7, 3, 32}, {2, 0, 4, 64}, {4, 6, 2, 64},
};

/// `Color0`, the one material of the MULTIFRAME and CHARACTERS examples.
void expect_color0(const Document& doc) {
  ASSERT_EQ(doc.materials.size(), 1u);
  const Material& m = doc.materials[0];
  EXPECT_EQ(m.id, 0);
  expect_material_colors(m, {"Color0",
                             "Color",
                             {0.3412f, 0.8784f, 0.5608f},
                             {0.3412f, 0.8784f, 0.5608f},
                             {0.0f, 0.0f, 0.0f},
                             0.0f,
                             0.0f});
  EXPECT_EQ(m.primary.flag, Flag::No);
  EXPECT_EQ(m.secondary.flag, Flag::No);
}

/// Object block without character fields, tracks or extras.
void expect_plain_object_fields(const Object& o) {
  EXPECT_FALSE(o.pivot.has_value());
  EXPECT_FALSE(o.mirror.has_value());
  EXPECT_FALSE(o.transform.has_value());
  EXPECT_FALSE(o.user_prop.has_value());
  EXPECT_EQ(o.skin.flag, Flag::Absent);
  EXPECT_FALSE(o.colors.has_value());
  EXPECT_EQ(o.anim_ctrl, Flag::Absent);
  EXPECT_TRUE(o.tracks.empty());
  EXPECT_TRUE(o.extras.empty());
}

void expect_geometry_line(const Document& doc, int32_t frames, AnimationMode mode) {
  EXPECT_TRUE(doc.smoothing_groups_enabled) << "every example says GEOMETRY SmGEnabled";
  EXPECT_EQ(doc.frame_count, frames);
  EXPECT_EQ(doc.animation_mode, mode);
  EXPECT_TRUE(doc.extras.empty());
}

// ---- PLAIN AAM MESHES (data/spec/boxes.aam) ----------------------------------

TEST(SpecBoxes, HeaderAndMaterials) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("boxes.aam", &doc));
  EXPECT_EQ(doc.header, Header::Mesh);
  ASSERT_EQ(doc.materials.size(), 2u); // MatCount: 2

  const Material& m0 = doc.materials[0];
  EXPECT_EQ(m0.id, 0);
  expect_material_colors(m0, {"Box02_mtl [Box02]",
                              "Shell Material",
                              {0.5880f, 0.5880f, 0.5880f},
                              {0.8941f, 0.6000f, 0.7216f},
                              {0.1000f, 0.1000f, 0.1000f},
                              0.0000f,
                              0.1000f});
  EXPECT_EQ(m0.primary.flag, Flag::No); // Tx: N
  // TS: Y, the baked lighting map on channel 5 (self-illumination)
  expect_plain_texture(m0.secondary, "Box02LightingMap.jpg", 5);

  const Material& m1 = doc.materials[1];
  EXPECT_EQ(m1.id, 1);
  expect_material_colors(m1, {"01 - Default [Box01]",
                              "Shell Material",
                              {0.5882f, 0.5882f, 0.5882f},
                              {0.5882f, 0.5882f, 0.5882f},
                              {0.1000f, 0.1000f, 0.1000f},
                              0.0000f,
                              0.1000f});
  // Tx: Y without Ch: (the primary block of the example has none)
  expect_plain_texture(m1.primary, "opengl_logo.jpg", std::nullopt);
  expect_plain_texture(m1.secondary, "Box01LightingMap.jpg", 5);
}

TEST(SpecBoxes, GeometryAndBox01) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("boxes.aam", &doc));
  expect_geometry_line(doc, 1, AnimationMode::None);
  EXPECT_EQ(doc.frame_labels, std::vector<int32_t>{0});
  ASSERT_EQ(doc.objects.size(), 2u); // NObj: 2

  const Object& o = doc.objects[0];
  EXPECT_EQ(o.id, 0);
  EXPECT_EQ(o.name, "Box01");
  EXPECT_EQ(o.parent, -1);
  EXPECT_EQ(o.material_id, 1);
  expect_plain_object_fields(o);
  EXPECT_TRUE(o.frame_positions.empty());

  // V_List: 8, every vertex
  ASSERT_EQ(o.positions.size(), 8u);
  expect_vec3(o.positions[0], -0.5f, -0.5f, 0.0f, 0);
  expect_vec3(o.positions[1], 0.5f, -0.5f, 0.0f, 1);
  expect_vec3(o.positions[2], -0.5f, 0.5f, 0.0f, 2);
  expect_vec3(o.positions[3], 0.5f, 0.5f, 0.0f, 3);
  expect_vec3(o.positions[4], -0.5f, -0.5f, 1.0f, 4);
  expect_vec3(o.positions[5], 0.5f, -0.5f, 1.0f, 5);
  expect_vec3(o.positions[6], -0.5f, 0.5f, 1.0f, 6);
  expect_vec3(o.positions[7], 0.5f, 0.5f, 1.0f, 7);

  // TV_List: 36, selected entries: the first, the first non-unit one (12),
  // a few in the middle and the last.
  ASSERT_EQ(o.tex_coords.size(), 36u);
  expect_vec2(o.tex_coords[0], 0.0f, 0.0f, 0);
  expect_vec2(o.tex_coords[3], 1.0f, 1.0f, 3);
  expect_vec2(o.tex_coords[11], 1.0f, 1.0f, 11);
  expect_vec2(o.tex_coords[12], 0.3506f, 0.6494f, 12);
  expect_vec2(o.tex_coords[19], 0.3287f, 0.9700f, 19);
  expect_vec2(o.tex_coords[20], 0.6713f, 0.0300f, 20);
  expect_vec2(o.tex_coords[25], 0.0300f, 0.0300f, 25);
  expect_vec2(o.tex_coords[30], 0.3287f, 0.6494f, 30);
  expect_vec2(o.tex_coords[35], 0.6494f, 0.3287f, 35);

  // I_List: 12 1, NEWGROUP: 1 (the group id equals the MatID)
  EXPECT_EQ(o.triangle_count(), 12u);
  ASSERT_EQ(o.groups.size(), 1u);
  const aam::Group& g = o.groups[0];
  EXPECT_EQ(g.id, 1);
  expect_triangles(g, {{0, 2, 3, 2},
                       {3, 1, 0, 2},
                       {4, 5, 7, 4},
                       {7, 6, 4, 4},
                       {0, 1, 5, 8},
                       {5, 4, 0, 8},
                       {1, 3, 7, 16},
                       {7, 5, 1, 16},
                       {3, 2, 6, 32},
                       {6, 7, 3, 32},
                       {2, 0, 4, 64},
                       {4, 6, 2, 64}});
  // Two TI: lines per triangle: the first for the main layer, the second for
  // the secondary map.
  ASSERT_EQ(g.tex_stream_count(), 2);
  expect_stream(g.tex[0],
                {{9, 11, 10},
                 {10, 8, 9},
                 {8, 9, 11},
                 {11, 10, 8},
                 {4, 5, 7},
                 {7, 6, 4},
                 {0, 1, 3},
                 {3, 2, 0},
                 {4, 5, 7},
                 {7, 6, 4},
                 {0, 1, 3},
                 {3, 2, 0}},
                0);
  expect_stream(g.tex[1],
                {{12, 14, 15},
                 {15, 13, 12},
                 {16, 17, 19},
                 {19, 18, 16},
                 {32, 33, 35},
                 {35, 34, 32},
                 {20, 21, 23},
                 {23, 22, 20},
                 {29, 28, 30},
                 {30, 31, 29},
                 {25, 24, 26},
                 {26, 27, 25}},
                1);

  // Material 1 has Tx: Y and TS: Y: stream 0 is layer 0, stream 1 layer 1.
  const Material* mat = aam::group_material(doc, o, g);
  ASSERT_EQ(mat, &doc.materials[1]);
  EXPECT_EQ(aam::texture_layer_of_stream(mat, 2, 0), 0);
  EXPECT_EQ(aam::texture_layer_of_stream(mat, 2, 1), 1);
}

TEST(SpecBoxes, Box02SingleStreamAddressesTheLightingMap) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("boxes.aam", &doc));
  ASSERT_EQ(doc.objects.size(), 2u);
  const Object& o = doc.objects[1];
  EXPECT_EQ(o.id, 1);
  EXPECT_EQ(o.name, "Box02");
  EXPECT_EQ(o.parent, -1);
  EXPECT_EQ(o.material_id, 0);
  expect_plain_object_fields(o);

  ASSERT_EQ(o.positions.size(), 8u);
  expect_vec3(o.positions[0], -2.5f, -2.5607f, 0.0f, 0);
  expect_vec3(o.positions[3], 2.5f, 2.4393f, 0.0f, 3);
  expect_vec3(o.positions[4], -2.5f, -2.5607f, -0.1f, 4);
  expect_vec3(o.positions[7], 2.5f, 2.4393f, -0.1f, 7);

  ASSERT_EQ(o.tex_coords.size(), 24u);
  expect_vec2(o.tex_coords[0], 0.0300f, 0.0300f, 0);
  expect_vec2(o.tex_coords[5], 0.4900f, 0.9700f, 5);
  expect_vec2(o.tex_coords[8], 0.6570f, 0.0300f, 8);
  expect_vec2(o.tex_coords[13], 0.6080f, 0.0300f, 13);
  expect_vec2(o.tex_coords[18], 0.5682f, 0.4900f, 18);
  expect_vec2(o.tex_coords[23], 0.5192f, 0.4900f, 23);

  ASSERT_EQ(o.groups.size(), 1u);
  const aam::Group& g = o.groups[0];
  EXPECT_EQ(g.id, 0);
  expect_triangles(g, {{2, 0, 3, 2},
                       {1, 3, 0, 2},
                       {5, 4, 7, 4},
                       {6, 7, 4, 4},
                       {1, 0, 5, 8},
                       {4, 5, 0, 8},
                       {3, 1, 7, 16},
                       {5, 7, 1, 16},
                       {2, 3, 6, 32},
                       {7, 6, 3, 32},
                       {0, 2, 4, 64},
                       {6, 4, 2, 64}});
  ASSERT_EQ(g.tex_stream_count(), 1);
  EXPECT_TRUE(g.tex[1].empty());
  expect_stream(g.tex[0],
                {{2, 0, 3},
                 {1, 3, 0},
                 {5, 4, 7},
                 {6, 7, 4},
                 {21, 20, 23},
                 {22, 23, 20},
                 {9, 8, 11},
                 {10, 11, 8},
                 {16, 17, 18},
                 {19, 18, 17},
                 {12, 13, 14},
                 {15, 14, 13}},
                0);

  // Material 0 has Tx: N, TS: Y: the one stream is the secondary layer.
  const Material* mat = aam::group_material(doc, o, g);
  ASSERT_EQ(mat, &doc.materials[0]);
  EXPECT_EQ(aam::texture_layer_of_stream(mat, 1, 0), 1);
}

TEST(SpecBoxes, GeometryWithoutSmGEnabledReadsAsDisabled) {
  // The example says SmGEnabled; the same file without it must read as
  // disabled, or the check above would pass on a reader that ignores it.
  auto bytes = aam::read_bytes(spec_path("boxes.aam"), nullptr);
  ASSERT_TRUE(bytes.has_value());
  const std::string tag = "GEOMETRY SmGEnabled\r\n";
  const size_t at = bytes->find(tag);
  ASSERT_NE(at, std::string::npos);
  bytes->replace(at, tag.size(), "GEOMETRY\r\n");
  Document doc;
  ASSERT_NO_FATAL_FAILURE(aam::testing::expect_clean_read(*bytes, "boxes.aam without SmGEnabled", &doc));
  EXPECT_FALSE(doc.smoothing_groups_enabled);
}

// ---- MULTIFRAME AAM MESHES (data/spec/multiframe_box.aam) --------------------

TEST(SpecMultiframe, FramesAndPositions) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("multiframe_box.aam", &doc));
  EXPECT_EQ(doc.header, Header::MeshMultiframe);
  ASSERT_NO_FATAL_FAILURE(expect_color0(doc));
  // The source has NFrames: 11 and elides frames 2..9; the transcription
  // keeps the three frames shown, so NFrames: 3 and labels 0, 1, 10.
  expect_geometry_line(doc, 3, AnimationMode::Full);
  EXPECT_EQ(doc.frame_labels, (std::vector<int32_t>{0, 1, 10}));

  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.id, 0);
  EXPECT_EQ(o.name, "Box01");
  EXPECT_EQ(o.parent, -1);
  EXPECT_EQ(o.material_id, 0);
  expect_plain_object_fields(o);

  // Frame 0: full description.
  ASSERT_EQ(o.positions.size(), 8u);
  expect_vec3(o.positions[0], -32.0756f, -40.8935f, 0.0f, 0);
  expect_vec3(o.positions[1], 27.0309f, -40.8935f, 0.0f, 1);
  expect_vec3(o.positions[2], -32.0756f, 20.2749f, 0.0f, 2);
  expect_vec3(o.positions[3], 27.0309f, 20.2749f, 0.0f, 3);
  expect_vec3(o.positions[4], -32.0756f, -40.8935f, 49.4845f, 4);
  expect_vec3(o.positions[5], 27.0309f, -40.8935f, 49.4845f, 5);
  expect_vec3(o.positions[6], -32.0756f, 20.2749f, 49.4845f, 6);
  expect_vec3(o.positions[7], 27.0309f, 20.2749f, 49.4845f, 7);
  EXPECT_TRUE(o.tex_coords.empty()); // TV_List: 0
  ASSERT_EQ(o.groups.size(), 1u);
  EXPECT_EQ(o.groups[0].id, 0);
  expect_triangles(o.groups[0], kBoxTriangles);
  EXPECT_EQ(o.groups[0].tex_stream_count(), 0);

  // Frames 1 and 10: only the V_List.
  ASSERT_EQ(o.frame_positions.size(), 2u);
  const auto& f1 = o.frame_positions[0];
  ASSERT_EQ(f1.size(), 8u);
  expect_vec3(f1[0], -29.3581f, -40.8935f, 0.0f, 0);
  expect_vec3(f1[1], 29.7484f, -40.8935f, 0.0f, 1);
  expect_vec3(f1[2], -29.3581f, 20.2749f, 0.0f, 2);
  expect_vec3(f1[3], 29.7484f, 20.2749f, 0.0f, 3);
  expect_vec3(f1[4], -29.3581f, -40.8935f, 49.4845f, 4);
  expect_vec3(f1[5], 29.7484f, -40.8935f, 49.4845f, 5);
  expect_vec3(f1[6], -29.3581f, 20.2749f, 49.4845f, 6);
  expect_vec3(f1[7], 29.7484f, 20.2749f, 49.4845f, 7);
  const auto& f10 = o.frame_positions[1];
  ASSERT_EQ(f10.size(), 8u);
  expect_vec3(f10[0], 64.9769f, -40.8935f, 0.0f, 0);
  expect_vec3(f10[1], 124.0834f, -40.8935f, 0.0f, 1);
  expect_vec3(f10[2], 64.9769f, 20.2749f, 0.0f, 2);
  expect_vec3(f10[3], 124.0834f, 20.2749f, 0.0f, 3);
  expect_vec3(f10[4], 64.9769f, -40.8935f, 49.4845f, 4);
  expect_vec3(f10[5], 124.0834f, -40.8935f, 49.4845f, 5);
  expect_vec3(f10[6], 64.9769f, 20.2749f, 49.4845f, 6);
  expect_vec3(f10[7], 124.0834f, 20.2749f, 49.4845f, 7);
}

// ---- AAM CHARACTERS (data/spec/character_static.aam, character.aam) ----------

/// The Box01 of both character examples, apart from Piv/TM and tracks.
void expect_character_box(const Object& o) {
  EXPECT_EQ(o.id, 0);
  EXPECT_EQ(o.name, "Box01");
  EXPECT_EQ(o.parent, -1);
  EXPECT_EQ(o.material_id, 0);
  EXPECT_EQ(o.mirror, std::optional<int32_t>(0)); // Mir: 0
  EXPECT_FALSE(o.user_prop.has_value());
  EXPECT_TRUE(o.extras.empty());
  ASSERT_EQ(o.positions.size(), 8u);
  expect_vec3(o.positions[0], -29.5533f, -30.5842f, 0.0f, 0);
  expect_vec3(o.positions[1], 29.5533f, -30.5842f, 0.0f, 1);
  expect_vec3(o.positions[2], -29.5533f, 30.5842f, 0.0f, 2);
  expect_vec3(o.positions[3], 29.5533f, 30.5842f, 0.0f, 3);
  expect_vec3(o.positions[4], -29.5533f, -30.5842f, 49.4845f, 4);
  expect_vec3(o.positions[5], 29.5533f, -30.5842f, 49.4845f, 5);
  expect_vec3(o.positions[6], -29.5533f, 30.5842f, 49.4845f, 6);
  expect_vec3(o.positions[7], 29.5533f, 30.5842f, 49.4845f, 7);
  EXPECT_TRUE(o.frame_positions.empty());
  EXPECT_TRUE(o.tex_coords.empty());
  ASSERT_EQ(o.groups.size(), 1u);
  EXPECT_EQ(o.groups[0].id, 0);
  expect_triangles(o.groups[0], kBoxTriangles);
  EXPECT_EQ(o.groups[0].tex_stream_count(), 0);
}

void expect_transform(const Object& o, float tx) {
  // TM: rotation identity (row by row), translation (tx, -10.3093, 0),
  // scale (1, 1, 1); the example wraps its 15 numbers over four lines.
  ASSERT_TRUE(o.transform.has_value());
  const std::array<float, 15> expected = {1.0f, 0.0f, 0.0f,      0.0f, 1.0f, 0.0f, 0.0f, 0.0f,
                                          1.0f, tx,   -10.3093f, 0.0f, 1.0f, 1.0f, 1.0f};
  EXPECT_EQ(*o.transform, expected);
}

TEST(SpecCharacter, StaticCharacter) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("character_static.aam", &doc));
  EXPECT_EQ(doc.header, Header::Character);
  ASSERT_NO_FATAL_FAILURE(expect_color0(doc));
  expect_geometry_line(doc, 1, AnimationMode::Keyframe);
  EXPECT_EQ(doc.frame_labels, std::vector<int32_t>{0});
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  ASSERT_NO_FATAL_FAILURE(expect_character_box(o));
  // Piv: seven zeros, wrapped 3 + 4
  ASSERT_TRUE(o.pivot.has_value());
  EXPECT_EQ(*o.pivot, (std::array<float, 7>{0, 0, 0, 0, 0, 0, 0}));
  // This example's translation is +2.5223 (the animated one has -2.5223).
  expect_transform(o, 2.5223f);
  EXPECT_EQ(o.anim_ctrl, Flag::No); // Anim_Ctrl: N
  EXPECT_TRUE(o.tracks.empty());
}

void expect_key(const aam::Track& t, size_t key, int32_t frame, const std::vector<float>& values,
                int32_t flag) {
  const size_t n = static_cast<size_t>(aam::track_floats_per_key(t.kind));
  ASSERT_EQ(values.size(), n);
  ASSERT_GT(t.frames.size(), key);
  EXPECT_EQ(t.frames[key], frame) << aam::track_tag(t.kind) << " key " << key;
  ASSERT_GE(t.values.size(), (key + 1) * n);
  for (size_t i = 0; i < n; ++i)
    EXPECT_EQ(t.values[key * n + i], values[i]) << aam::track_tag(t.kind) << " key " << key << " value " << i;
  ASSERT_GT(t.flags.size(), key);
  EXPECT_EQ(t.flags[key], flag) << aam::track_tag(t.kind) << " key " << key;
}

TEST(SpecCharacter, TrackLayoutsMatchTheSpecTable) {
  // AAM.md's table: tokens per key = frame + floats (+ flag for Bezier).
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::PsBez) + 1, 11);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::RtBez) + 1, 11);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::ScBez) + 1, 15);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::PsSam), 4);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::RtSam), 5);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::ScSam), 8);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::RtTcb), 10);
  EXPECT_EQ(1 + aam::track_floats_per_key(TrackKind::RtIPA), 4);
  EXPECT_TRUE(aam::track_has_flag(TrackKind::PsBez));
  EXPECT_TRUE(aam::track_has_flag(TrackKind::RtBez));
  EXPECT_TRUE(aam::track_has_flag(TrackKind::ScBez));
  EXPECT_FALSE(aam::track_has_flag(TrackKind::PsSam));
  EXPECT_FALSE(aam::track_has_flag(TrackKind::RtSam));
  EXPECT_FALSE(aam::track_has_flag(TrackKind::ScSam));
  EXPECT_FALSE(aam::track_has_flag(TrackKind::RtTcb));
  EXPECT_FALSE(aam::track_has_flag(TrackKind::RtIPA));
}

TEST(SpecCharacter, AnimatedCharacterEveryKey) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("character.aam", &doc));
  // The animated example starts with MATERIALS: no header line.
  EXPECT_EQ(doc.header, Header::None);
  ASSERT_NO_FATAL_FAILURE(expect_color0(doc));
  expect_geometry_line(doc, 11, AnimationMode::Keyframe); // NFrames: 11
  EXPECT_EQ(doc.frame_labels, std::vector<int32_t>{0});
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  ASSERT_NO_FATAL_FAILURE(expect_character_box(o));
  // Piv: seven zeros, wrapped 3 + 1 + 3
  ASSERT_TRUE(o.pivot.has_value());
  EXPECT_EQ(*o.pivot, (std::array<float, 7>{0, 0, 0, 0, 0, 0, 0}));
  expect_transform(o, -2.5223f);
  EXPECT_EQ(o.anim_ctrl, Flag::Yes); // Anim_Ctrl: Y

  ASSERT_EQ(o.tracks.size(), 3u);
  const aam::Track& ps = o.tracks[0];
  EXPECT_EQ(ps.kind, TrackKind::PsBez);
  ASSERT_EQ(ps.key_count(), 2u); // PsBez: 2
  EXPECT_EQ(ps.values.size(), 2u * 9u);
  // position xyz, in-tangent xyz, out-tangent xyz, flag
  expect_key(ps, 0, 0, {-2.5223f, -10.3093f, 0, 0, 0, 0, 0, 0, 0}, 6912);
  expect_key(ps, 1, 10, {94.5301f, -10.3093f, 0, 0, 0, 0, 0, 0, 0}, 6912);

  const aam::Track& rt = o.tracks[1];
  EXPECT_EQ(rt.kind, TrackKind::RtBez);
  ASSERT_EQ(rt.key_count(), 2u); // RtBez: 2
  EXPECT_EQ(rt.values.size(), 2u * 9u);
  expect_key(rt, 0, 0, {0, 0, 0, 0, 0, 0, 0, 0, 0}, 6912);
  expect_key(rt, 1, 10, {0, 0, 0, 0, 0, 0, 0, 0, 0}, 6912);

  const aam::Track& sc = o.tracks[2];
  EXPECT_EQ(sc.kind, TrackKind::ScBez);
  ASSERT_EQ(sc.key_count(), 2u); // ScBez: 2
  EXPECT_EQ(sc.values.size(), 2u * 13u);
  // scale xyz, scale-axis quaternion xyzw, in-tangent xyz, out-tangent xyz
  // (the first key's tenth number is written "0.000" in the source)
  expect_key(sc, 0, 0, {1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, 6912);
  expect_key(sc, 1, 10, {1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, 6912);
}

// ---- MULTIMATERIALS (data/spec/multimaterial_box.aam) ------------------------

TEST(SpecMultimaterial, SubMaterialsAndGroups) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("multimaterial_box.aam", &doc));
  EXPECT_EQ(doc.header, Header::None); // the example has no header line
  ASSERT_EQ(doc.materials.size(), 1u);
  const Material& multi = doc.materials[0];
  EXPECT_EQ(multi.id, 0);
  EXPECT_EQ(multi.name, std::optional<std::string>("01 - Default"));
  EXPECT_EQ(multi.class_name, std::optional<std::string>("Multi"));
  ASSERT_TRUE(multi.is_multi());
  EXPECT_FALSE(multi.ambient.has_value());
  EXPECT_FALSE(multi.diffuse.has_value());
  EXPECT_EQ(multi.primary.flag, Flag::Absent);
  EXPECT_EQ(multi.secondary.flag, Flag::Absent);

  const std::vector<Material>& subs = *multi.sub_materials;
  ASSERT_EQ(subs.size(), 6u); // NSubs: 6
  const std::array<Colors, 6> expected = {{
      {"Material #26",
       "Standard",
       {0.5880f, 0.5880f, 0.5880f},
       {0.5882f, 0.8000f, 0.7333f},
       {0.1f, 0.1f, 0.1f},
       0.0f,
       0.1f},
      {"Material #27",
       "Standard",
       {0.5880f, 0.5880f, 0.5880f},
       {0.6353f, 0.6118f, 0.5882f},
       {0.1f, 0.1f, 0.1f},
       0.0f,
       0.1f},
      {"Material #28",
       "Standard",
       {0.5880f, 0.5880f, 0.5880f},
       {0.5882f, 0.6157f, 0.8196f},
       {0.1f, 0.1f, 0.1f},
       0.0f,
       0.1f},
      {"Material #29",
       "Standard",
       {0.5880f, 0.5880f, 0.5880f},
       {0.9529f, 0.7098f, 0.5922f},
       {0.1f, 0.1f, 0.1f},
       0.0f,
       0.1f},
      {"Material #30",
       "Standard",
       {0.5880f, 0.5880f, 0.5880f},
       {0.8588f, 0.8627f, 0.5882f},
       {0.1f, 0.1f, 0.1f},
       0.0f,
       0.1f},
      {"Material #31",
       "Standard",
       {0.5880f, 0.5880f, 0.5880f},
       {0.8980f, 0.5882f, 0.6745f},
       {0.1f, 0.1f, 0.1f},
       0.0f,
       0.1f},
  }};
  for (size_t k = 0; k < subs.size(); ++k) {
    SCOPED_TRACE("Sub " + std::to_string(k));
    EXPECT_EQ(subs[k].id, static_cast<int32_t>(k));
    expect_material_colors(subs[k], expected[k]);
    EXPECT_EQ(subs[k].primary.flag, Flag::No);
    EXPECT_EQ(subs[k].secondary.flag, Flag::No);
  }

  expect_geometry_line(doc, 1, AnimationMode::None);
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.id, 0);
  EXPECT_EQ(o.name, "Box01");
  EXPECT_EQ(o.parent, -1);
  EXPECT_EQ(o.material_id, 0);
  expect_plain_object_fields(o);
  ASSERT_EQ(o.positions.size(), 8u);
  expect_vec3(o.positions[0], -45.0172f, -56.0137f, 0.0f, 0);
  expect_vec3(o.positions[1], 31.9588f, -56.0137f, 0.0f, 1);
  expect_vec3(o.positions[2], -45.0172f, 34.0206f, 0.0f, 2);
  expect_vec3(o.positions[3], 31.9588f, 34.0206f, 0.0f, 3);
  expect_vec3(o.positions[4], -45.0172f, -56.0137f, 63.2302f, 4);
  expect_vec3(o.positions[5], 31.9588f, -56.0137f, 63.2302f, 5);
  expect_vec3(o.positions[6], -45.0172f, 34.0206f, 63.2302f, 6);
  expect_vec3(o.positions[7], 31.9588f, 34.0206f, 63.2302f, 7);
  EXPECT_TRUE(o.tex_coords.empty());

  // I_List: 12 6; NEWGROUP: k uses sub-material k.
  EXPECT_EQ(o.triangle_count(), 12u);
  ASSERT_EQ(o.groups.size(), 6u);
  const std::array<std::vector<Tri>, 6> tris = {{
      {{4, 5, 7, 4}, {7, 6, 4, 4}},
      {{0, 2, 3, 2}, {3, 1, 0, 2}},
      {{2, 0, 4, 64}, {4, 6, 2, 64}},
      {{1, 3, 7, 16}, {7, 5, 1, 16}},
      {{0, 1, 5, 8}, {5, 4, 0, 8}},
      {{3, 2, 6, 32}, {6, 7, 3, 32}},
  }};
  for (size_t k = 0; k < 6; ++k) {
    SCOPED_TRACE("NEWGROUP " + std::to_string(k));
    const aam::Group& g = o.groups[k];
    EXPECT_EQ(g.id, static_cast<int32_t>(k));
    expect_triangles(g, tris[k]);
    EXPECT_EQ(g.tex_stream_count(), 0);
    EXPECT_EQ(aam::group_material(doc, o, g), &subs[k]);
  }
}

TEST(SpecMultimaterial, GroupIdsWrapModuloNSubs) {
  // XVR's rule (AAM.md): a group id past NSubs uses sub-material id mod NSubs.
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load("multimaterial_box.aam", &doc));
  ASSERT_EQ(doc.objects.size(), 1u);
  aam::Group g = doc.objects[0].groups[0];
  g.id = 8; // 8 mod 6 = 2
  const Material* m = aam::group_material(doc, doc.objects[0], g);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->name, std::optional<std::string>("Material #28"));
}

// ---- promises shared by every file -------------------------------------------

class SpecFile : public ::testing::TestWithParam<const char*> {};

TEST_P(SpecFile, RoundTrips) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(GetParam(), &doc));
  aam::testing::expect_round_trips(doc);
}

TEST_P(SpecFile, LfAndCrLfWritesDifferOnlyInLineEnds) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(GetParam(), &doc));
  const std::string crlf = aam::write_string(doc);
  aam::WriteOptions lf_options;
  lf_options.line_end = aam::LineEnd::Lf;
  std::string lf = aam::write_string(doc, lf_options);
  std::string crlf_stripped;
  for (char c : crlf)
    if (c != '\r') crlf_stripped += c;
  EXPECT_TRUE(crlf_stripped == lf);
}

INSTANTIATE_TEST_SUITE_P(Data, SpecFile,
                         ::testing::Values("boxes.aam", "multiframe_box.aam", "character.aam",
                                           "character_static.aam", "multimaterial_box.aam"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

} // namespace
