// The real exporter files of ../shared/data/aam-real (BlockWorld CAVE demo;
// not in the repository: no license). Every file reads, round-trips and
// converts text <-> binary; then one hand check per kind of file.
//
// The numbers in the hand checks were established without our reader: by
// grep / awk / sed on the text files and by a small Python `struct` decoder
// of the binary layout (AAM.md, "What real files show"), as each comment
// says. Tests skip with a message when the corpus is absent.
#include "roundtrip_check.h"
#include "test_paths.h"

#include <aam/aamio.h>

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

using aam::Document;
using aam::Flag;
using aam::Header;
using aam::Material;
using aam::Object;

std::string real_path(const std::string& name) {
  auto dir = aam::testing::shared_dir();
  return (dir ? *dir : std::string()) + "/data/aam-real/" + name;
}

/// Reads a corpus file; fails unless it reads with no diagnostic.
void load(const std::string& path, Document* out) {
  aam::ReadResult r = aam::read_file(path);
  ASSERT_TRUE(r.ok()) << path << ": " << (r.error() ? r.error()->format() : std::string("no error?"));
  EXPECT_TRUE(r.diagnostics.empty()) << path << ": " << r.diagnostics.front().format();
  *out = std::move(*r.document);
}

uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

void expect_vec3(const aam::Vec3& v, float x, float y, float z) {
  EXPECT_EQ(v.x, x);
  EXPECT_EQ(v.y, y);
  EXPECT_EQ(v.z, z);
}

void expect_tri(const aam::Triangle& t, uint32_t a, uint32_t b, uint32_t c, uint32_t s) {
  EXPECT_EQ(t.v, (std::array<uint32_t, 3>{a, b, c}));
  EXPECT_EQ(t.smoothing, s);
}

// ---- every file ---------------------------------------------------------------

TEST(RealFiles, CorpusPresent) {
  AAM_REQUIRE_REAL_FILES();
  // 12 files in the corpus as delivered (ls | wc -l).
  EXPECT_EQ(aam::testing::real_files().size(), 12u);
}

class RealFile : public ::testing::TestWithParam<std::string> {};

TEST_P(RealFile, ReadsWithoutErrors) {
  const std::string& path = GetParam();
  aam::ReadResult r = aam::read_file(path);
  ASSERT_TRUE(r.ok()) << (r.error() ? r.error()->format() : std::string("no error?"));
  size_t warnings = 0;
  for (const aam::Diagnostic& d : r.diagnostics) {
    EXPECT_NE(d.severity, aam::Severity::Error) << d.format();
    if (d.severity == aam::Severity::Warning) {
      ++warnings;
      std::cout << "  " << d.format() << "\n";
    }
  }
  std::cout << "  " << std::filesystem::path(path).filename().string() << ": " << warnings << " warning(s)\n";
  RecordProperty("warnings", static_cast<int>(warnings));
  // Every line of every corpus file starts with a tag the format knows, and
  // the lone braces balance (counted with awk and a Python script over the
  // text parts), so no warning is expected.
  EXPECT_EQ(warnings, 0u);

  // The encoding is what the first line says (checked here on the raw bytes).
  auto bytes = aam::read_bytes(path, nullptr);
  ASSERT_TRUE(bytes.has_value());
  const bool binary = bytes->compare(0, 7, "BINARY\n") == 0;
  EXPECT_EQ(r.document->encoding, binary ? aam::Encoding::Binary : aam::Encoding::Text);
  // The text files are CR LF (file(1)); binary files use LF.
  EXPECT_EQ(r.document->line_end, binary ? aam::LineEnd::Lf : aam::LineEnd::CrLf);
}

TEST_P(RealFile, RoundTripsAndConvertsTextBinaryText) {
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(GetParam(), &doc));
  aam::testing::expect_round_trips(doc);
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = std::filesystem::path(info.param).filename().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, RealFile, ::testing::ValuesIn(aam::testing::real_files()), param_name);
// Without the corpus the list is empty; RealFiles.CorpusPresent says so.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RealFile);

// ---- hand checks, one per kind of file ------------------------------------------

// Blender exporter, text: no header, no material.
TEST(RealFilesHandCheck, BlenderTextCone) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("Shapes_cone.aam"), &doc));
  // head -3: "MATERIALS", "MatCount: 0", "ENDMATERIALS" (no header line)
  EXPECT_EQ(doc.header, Header::None);
  EXPECT_EQ(doc.encoding, aam::Encoding::Text);
  EXPECT_TRUE(doc.materials.empty());
  EXPECT_TRUE(doc.smoothing_groups_enabled); // line 4: GEOMETRY SmGEnabled
  EXPECT_EQ(doc.animation_mode, aam::AnimationMode::None);
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.id, 0);
  EXPECT_EQ(o.name, "Cone"); // line 10: "Obj: 0 Cone"
  EXPECT_EQ(o.parent, -1);
  EXPECT_EQ(o.material_id, -1); // line 13: "MatID: -1"
  EXPECT_EQ(aam::find_material(doc, o.material_id), nullptr);
  EXPECT_FALSE(o.user_prop.has_value()); // grep -c UserProp: 0
  // V_List: 34 at line 14, TV_List at line 49: lines 15..48 are the 34 vertices.
  ASSERT_EQ(o.positions.size(), 34u);
  expect_vec3(o.positions.front(), 0.7071f, 0.7071f, -1.0f); // sed -n 15p
  expect_vec3(o.positions.back(), 0.0f, 0.0f, -1.0f);        // sed -n 48p
  EXPECT_TRUE(o.tex_coords.empty());                         // TV_List: 0
  // I_List: 64 1; grep -c "^\t\tI: " = 64, all with mask 1 (awk '{print $5}' | uniq -c);
  // grep -c TI: = 0.
  ASSERT_EQ(o.groups.size(), 1u);
  const aam::Group& g = o.groups[0];
  EXPECT_EQ(g.id, 0);
  ASSERT_EQ(g.triangles.size(), 64u);
  EXPECT_EQ(g.tex_stream_count(), 0);
  expect_tri(g.triangles.front(), 1, 0, 32, 1); // line 52
  expect_tri(g.triangles[1], 32, 2, 1, 1);      // line 53
  expect_tri(g.triangles.back(), 31, 0, 33, 1); // line 115
  for (const aam::Triangle& t : g.triangles)
    EXPECT_EQ(t.smoothing, 1u);
}

// 3ds Max exporter, text, one multi-material with 6 sub-materials.
TEST(RealFilesHandCheck, MaxTextMultiMaterialFacility) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("shapes_Facility.AAM"), &doc));
  EXPECT_EQ(doc.header, Header::Mesh);
  ASSERT_EQ(doc.materials.size(), 1u);
  const Material& multi = doc.materials[0];
  EXPECT_EQ(multi.name, std::optional<std::string>("Material #35"));
  EXPECT_EQ(multi.class_name, std::optional<std::string>("Multi"));
  ASSERT_TRUE(multi.is_multi());
  // NSubs: 6; the Sub k blocks' Name: lines (grep -n "Name:")
  const std::vector<std::string> names = {"metal_1", "wall_2", "glass", "metal_2", "wall_1", "metal_3"};
  const std::vector<Material>& subs = *multi.sub_materials;
  ASSERT_EQ(subs.size(), names.size());
  for (size_t k = 0; k < subs.size(); ++k) {
    EXPECT_EQ(subs[k].id, static_cast<int32_t>(k));
    EXPECT_EQ(subs[k].name, std::optional<std::string>(names[k]));
    EXPECT_EQ(subs[k].class_name, std::optional<std::string>("Standard"));
    EXPECT_EQ(subs[k].primary.flag, Flag::No);
    EXPECT_EQ(subs[k].secondary.flag, Flag::No);
  }
  // Sub 0 (lines 11-19): Am/Di 0.7373 0.7529 0.7686, Sp 0.8980 x3, Tr 0, Sh 0.1500
  ASSERT_TRUE(subs[0].diffuse.has_value());
  EXPECT_EQ(subs[0].diffuse->r, 0.7373f);
  EXPECT_EQ(subs[0].diffuse->g, 0.7529f);
  EXPECT_EQ(subs[0].diffuse->b, 0.7686f);
  EXPECT_EQ(subs[0].shininess, std::optional<float>(0.15f));
  // Sub 2 "glass": Tr: 0.1000, Sh: 0.0100
  EXPECT_EQ(subs[2].transparency, std::optional<float>(0.1f));
  EXPECT_EQ(subs[2].shininess, std::optional<float>(0.01f));

  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.name, "Company");
  EXPECT_EQ(o.material_id, 0);
  EXPECT_EQ(o.user_prop, std::optional<std::string>("(null)")); // line 93
  // V_List: 4789 at line 94, TV_List: 0 at line 4884 (4884 - 94 - 1 = 4789 lines)
  ASSERT_EQ(o.positions.size(), 4789u);
  expect_vec3(o.positions.front(), -10.7681f, 33.7324f, 220.0f); // line 95
  expect_vec3(o.positions.back(), -153.2681f, 63.7327f, 705.0f); // line 4883
  EXPECT_TRUE(o.tex_coords.empty());
  // I_List: 7797 6; triangles per group by
  //   awk '/NEWGROUP:/{g=$2;n=0} /^\t\tI: /{n++} /ENDGROUP/{print g,n}'
  // = 1768 582 282 3364 1507 294 (sum 7797); grep -c TI: = 0.
  const std::array<size_t, 6> per_group = {1768, 582, 282, 3364, 1507, 294};
  ASSERT_EQ(o.groups.size(), 6u);
  EXPECT_EQ(o.triangle_count(), 7797u);
  for (size_t k = 0; k < 6; ++k) {
    SCOPED_TRACE("group " + std::to_string(k));
    const aam::Group& g = o.groups[k];
    EXPECT_EQ(g.id, static_cast<int32_t>(k));
    EXPECT_EQ(g.triangles.size(), per_group[k]);
    EXPECT_EQ(g.tex_stream_count(), 0);
    EXPECT_EQ(aam::group_material(doc, o, g), &subs[k]);
  }
  expect_tri(o.groups[0].triangles.front(), 4, 5, 7, 4);         // line 4887
  expect_tri(o.groups[5].triangles.back(), 4786, 4788, 4784, 0); // line 12693
}

// 3ds Max exporter, text, a textured material with the 3ds Max extras and
// pre-split UVs (TV_List as long as V_List, each TI: equal to its I:).
TEST(RealFilesHandCheck, MaxTextTexturedLamp) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("shapes_Lamp.AAM"), &doc));
  EXPECT_EQ(doc.header, Header::Mesh);
  ASSERT_EQ(doc.materials.size(), 1u);
  const Material& m = doc.materials[0];
  // lines 6-28
  EXPECT_EQ(m.name, std::optional<std::string>("01 - Default"));
  EXPECT_EQ(m.class_name, std::optional<std::string>("Standard"));
  ASSERT_TRUE(m.specular.has_value());
  EXPECT_EQ(m.specular->r, 0.8980f);
  EXPECT_EQ(m.shininess, std::optional<float>(0.1f));        // line 12: Sh: 0.1000
  EXPECT_EQ(m.wire_size, std::optional<float>(1.0f));        // line 13: WS: 1.0000
  EXPECT_EQ(m.shading, std::optional<std::string>("PHONG")); // line 14: Sh: PHONG
  ASSERT_EQ(m.primary.flag, Flag::Yes);
  const aam::Texture& t = m.primary.texture;
  EXPECT_EQ(t.file, std::optional<std::string>("TEXTURE.BMP")); // line 17
  EXPECT_EQ(t.filtering, std::optional<std::string>("PYRAMIDAL"));
  EXPECT_FALSE(t.channel.has_value());
  EXPECT_EQ(t.intensity, std::optional<float>(1.0f));
  // "WA: -0.0000" and "VO: -0.0000": the sign survives (bits 0x80000000).
  ASSERT_TRUE(t.w_angle.has_value());
  EXPECT_EQ(bits(*t.w_angle), 0x80000000u);
  ASSERT_TRUE(t.v_offset.has_value());
  EXPECT_EQ(bits(*t.v_offset), 0x80000000u);
  ASSERT_TRUE(t.u_offset.has_value());
  EXPECT_EQ(bits(*t.u_offset), 0x00000000u); // "UO: 0.0000"
  EXPECT_EQ(m.secondary.flag, Flag::No);

  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.name, "objpolySur");
  EXPECT_EQ(o.user_prop, std::optional<std::string>("(null)"));
  // V_List: 124 (line 42), TV_List: 124 (line 167), I_List: 64 1 (line 292)
  ASSERT_EQ(o.positions.size(), 124u);
  ASSERT_EQ(o.tex_coords.size(), o.positions.size());
  expect_vec3(o.positions.front(), 1.6765f, 0.6299f, 0.0157f);   // line 43
  expect_vec3(o.positions.back(), -1.4870f, -0.8068f, 17.7233f); // line 166
  EXPECT_EQ(o.tex_coords.front().x, 0.3750f);                    // line 168
  EXPECT_EQ(o.tex_coords.front().y, 0.7898f);
  EXPECT_EQ(o.tex_coords.back().x, 0.3852f); // line 291
  EXPECT_EQ(o.tex_coords.back().y, 0.0640f);
  ASSERT_EQ(o.groups.size(), 1u);
  const aam::Group& g = o.groups[0];
  EXPECT_EQ(g.id, 0);
  ASSERT_EQ(g.triangles.size(), 64u);
  // One TI: per I: (awk: 64 TI lines, all 64 equal to the I: before them).
  ASSERT_EQ(g.tex_stream_count(), 1);
  for (size_t k = 0; k < g.triangles.size(); ++k)
    EXPECT_EQ(g.tex[0][k], g.triangles[k].v) << "triangle " << k;
  expect_tri(g.triangles.front(), 0, 1, 7, 2);      // line 294
  expect_tri(g.triangles.back(), 121, 122, 123, 0); // line 420
  // Masks (awk '{print $5}' | sort | uniq -c): 28 x 0 and 6 each of 2..64.
  std::array<int, 7> masks{};
  for (const aam::Triangle& tri : g.triangles) {
    switch (tri.smoothing) {
    case 0: ++masks[0]; break;
    case 2: ++masks[1]; break;
    case 4: ++masks[2]; break;
    case 8: ++masks[3]; break;
    case 16: ++masks[4]; break;
    case 32: ++masks[5]; break;
    case 64: ++masks[6]; break;
    default: ADD_FAILURE() << "unexpected mask " << tri.smoothing;
    }
  }
  EXPECT_EQ(masks, (std::array<int, 7>{28, 6, 6, 6, 6, 6, 6}));
  // Tx: Y, TS: N: the one stream is the primary layer.
  EXPECT_EQ(aam::texture_layer_of_stream(aam::group_material(doc, o, g), 1, 0), 0);
}

// 3ds Max exporter, binary, with TI records.
TEST(RealFilesHandCheck, BinaryWithTexIndicesBench) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("shapes_Bench1.AAM"), &doc));
  // The numbers below come from a Python decoder (struct.unpack '<3f', '<2f',
  // '<4i', '<3i' after each count line / "I: " / "\nTI: ").
  EXPECT_EQ(doc.encoding, aam::Encoding::Binary);
  EXPECT_EQ(doc.header, Header::Mesh);
  EXPECT_TRUE(doc.materials.empty()); // MatCount: 0
  ASSERT_EQ(doc.objects.size(), 1u);
  const Object& o = doc.objects[0];
  EXPECT_EQ(o.name, "object");
  EXPECT_EQ(o.material_id, -1);
  EXPECT_EQ(o.user_prop, std::optional<std::string>("(null)"));
  EXPECT_EQ(o.skin.flag, Flag::No); // "SKIN: N" after the vertex bytes
  EXPECT_TRUE(o.skin.lines.empty());
  ASSERT_EQ(o.positions.size(), 272u); // V_List: 272
  // first vertex, bytes 39594f3f 94451bbe 7f1203bb
  EXPECT_EQ(bits(o.positions[0].x), 0x3f4f5939u);
  EXPECT_EQ(bits(o.positions[0].y), 0xbe1b4594u);
  EXPECT_EQ(bits(o.positions[0].z), 0xbb03127fu);
  ASSERT_EQ(o.tex_coords.size(), 299u);            // TV_List: 299
  EXPECT_EQ(bits(o.tex_coords[0].x), 0x3f000000u); // 0.5
  EXPECT_EQ(bits(o.tex_coords[0].y), 0x3ce81b60u);
  // I_List: 386 3; groups 0, 1, 2 of 58, 60 and 268 triangles, one TI each
  ASSERT_EQ(o.groups.size(), 3u);
  EXPECT_EQ(o.triangle_count(), 386u);
  const std::array<size_t, 3> per_group = {58, 60, 268};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(o.groups[k].id, static_cast<int32_t>(k));
    EXPECT_EQ(o.groups[k].triangles.size(), per_group[k]);
    EXPECT_EQ(o.groups[k].tex_stream_count(), 1);
    // No material: the stream is layer 0.
    EXPECT_EQ(aam::texture_layer_of_stream(aam::group_material(doc, o, o.groups[k]), 1, 0), 0);
  }
  // First record after "NEWGROUP: 0\n": "I: " 0 1 2 0, "\nTI: " 0 1 2
  expect_tri(o.groups[0].triangles[0], 0, 1, 2, 0);
  EXPECT_EQ(o.groups[0].tex[0][0], (aam::TexTriangle{0, 1, 2}));
  // Second: I: 3 0 4 0, TI: 4 0 5
  expect_tri(o.groups[0].triangles[1], 3, 0, 4, 0);
  EXPECT_EQ(o.groups[0].tex[0][1], (aam::TexTriangle{4, 0, 5}));
  // Last of each group
  expect_tri(o.groups[0].triangles.back(), 250, 236, 234, 0);
  EXPECT_EQ(o.groups[0].tex[0].back(), (aam::TexTriangle{273, 259, 257}));
  expect_tri(o.groups[1].triangles.front(), 26, 27, 28, 0);
  EXPECT_EQ(o.groups[1].tex[0].front(), (aam::TexTriangle{28, 29, 30}));
  expect_tri(o.groups[2].triangles.back(), 201, 203, 214, 0);
  EXPECT_EQ(o.groups[2].tex[0].back(), (aam::TexTriangle{223, 225, 236}));
}

// 3ds Max exporter, binary, 16 objects, no material, no UVs.
TEST(RealFilesHandCheck, BinaryMultiObjectStreetlamp) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("shapes_streetlamp2.AAM"), &doc));
  EXPECT_EQ(doc.encoding, aam::Encoding::Binary);
  EXPECT_TRUE(doc.materials.empty());
  // grep -a -o "Obj: [0-9]* ..." and the Python decoder: name, V, triangles
  struct Expect {
    const char* name;
    size_t v, t;
  };
  const std::vector<Expect> expected = {
      {"Box04", 137, 150},    {"Cone01", 47, 48},   {"Cone03", 29, 24},   {"Cone04", 47, 48},
      {"Cylinder01", 50, 58}, {"Pyramid01", 14, 8}, {"Pyramid02", 14, 8}, {"Sphere02", 48, 48},
      {"Torus01", 65, 100},   {"Torus02", 54, 72},  {"Torus03", 54, 72},  {"Torus04", 54, 72},
      {"Torus05", 28, 32},    {"Box01", 80, 36},    {"Cone02", 24, 44},   {"Sphere01", 42, 80},
  };
  ASSERT_EQ(doc.objects.size(), 16u); // NObj: 16
  for (size_t k = 0; k < expected.size(); ++k) {
    SCOPED_TRACE(expected[k].name);
    const Object& o = doc.objects[k];
    EXPECT_EQ(o.id, static_cast<int32_t>(k));
    EXPECT_EQ(o.name, expected[k].name);
    EXPECT_EQ(o.material_id, -1);
    EXPECT_EQ(o.user_prop, std::optional<std::string>("(null)"));
    EXPECT_EQ(o.skin.flag, Flag::Absent); // grep -a -c SKIN = 0
    EXPECT_EQ(o.positions.size(), expected[k].v);
    EXPECT_TRUE(o.tex_coords.empty()); // TV_List: 0
    ASSERT_EQ(o.groups.size(), 1u);    // I_List: t 1
    EXPECT_EQ(o.groups[0].id, -1);     // grep -a -c "NEWGROUP: -1" = 16
    EXPECT_EQ(o.groups[0].triangles.size(), expected[k].t);
    EXPECT_EQ(o.groups[0].tex_stream_count(), 0);
    EXPECT_EQ(aam::group_material(doc, o, o.groups[0]), nullptr);
  }
  EXPECT_EQ(doc.vertex_count(), 787u);
  EXPECT_EQ(doc.triangle_count(), 900u);
  // Box04's first vertex (bytes b2cd0942 823a7243 a9c05b43) and triangle
  ASSERT_FALSE(doc.objects[0].positions.empty());
  EXPECT_EQ(bits(doc.objects[0].positions[0].x), 0x4209cdb2u);
  EXPECT_EQ(bits(doc.objects[0].positions[0].y), 0x43723a82u);
  EXPECT_EQ(bits(doc.objects[0].positions[0].z), 0x435bc0a9u);
  expect_tri(doc.objects[0].groups[0].triangles[0], 3, 1, 0, 2);
}

// 3ds Max exporter, binary, several materials (one textured) over several
// objects.
TEST(RealFilesHandCheck, BinaryMultiMaterialMarketStand) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("shapes_MarketStand.AAM"), &doc));
  EXPECT_EQ(doc.encoding, aam::Encoding::Binary);
  // The text lines up to ENDMATERIALS (printed by the Python decoder)
  const std::vector<std::string> names = {"tur", "Tuch", "holz_lang", "Holz_quer", "Holz_quer2"};
  ASSERT_EQ(doc.materials.size(), 5u); // MatCount: 5
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(doc.materials[k].id, static_cast<int32_t>(k));
    EXPECT_EQ(doc.materials[k].name, std::optional<std::string>(names[k]));
    EXPECT_EQ(doc.materials[k].class_name, std::optional<std::string>("Standard"));
    EXPECT_EQ(doc.materials[k].primary.flag, k == 1 ? Flag::Yes : Flag::No);
    EXPECT_EQ(doc.materials[k].secondary.flag, Flag::No);
  }
  EXPECT_EQ(doc.materials[1].primary.texture.file, std::optional<std::string>("TUCHRW.JPG"));
  ASSERT_TRUE(doc.materials[1].diffuse.has_value());
  EXPECT_EQ(doc.materials[1].diffuse->r, 0.7686f);                    // Di: 0.7686 0.7686 0.7686
  EXPECT_EQ(doc.materials[0].shininess, std::optional<float>(0.18f)); // tur: Sh: 0.1800

  // objects object1..object5 with MatID k, NEWGROUP: k; V / TV / triangles
  // from the Python decoder.
  struct Expect {
    size_t v, tv, t;
  };
  const std::array<Expect, 5> expected = {
      {{2447, 0, 4738}, {197, 258, 268}, {112, 0, 148}, {104, 0, 148}, {60, 0, 76}}};
  ASSERT_EQ(doc.objects.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    SCOPED_TRACE("object" + std::to_string(k + 1));
    const Object& o = doc.objects[k];
    EXPECT_EQ(o.name, "object" + std::to_string(k + 1));
    EXPECT_EQ(o.material_id, static_cast<int32_t>(k));
    EXPECT_EQ(o.positions.size(), expected[k].v);
    EXPECT_EQ(o.tex_coords.size(), expected[k].tv);
    ASSERT_EQ(o.groups.size(), 1u);
    EXPECT_EQ(o.groups[0].id, static_cast<int32_t>(k));
    EXPECT_EQ(o.groups[0].triangles.size(), expected[k].t);
    EXPECT_EQ(o.groups[0].tex_stream_count(), k == 1 ? 1 : 0);
    EXPECT_EQ(aam::group_material(doc, o, o.groups[0]), &doc.materials[k]);
  }
  // object2: first triangle I: 4 5 3 1 with TI: 10 11 7; first UV bytes
  // e78f2840 264cad3f (2.63378..., 1.35388...)
  const Object& o2 = doc.objects[1];
  ASSERT_FALSE(o2.groups[0].triangles.empty());
  expect_tri(o2.groups[0].triangles[0], 4, 5, 3, 1);
  ASSERT_FALSE(o2.groups[0].tex[0].empty());
  EXPECT_EQ(o2.groups[0].tex[0][0], (aam::TexTriangle{10, 11, 7}));
  ASSERT_FALSE(o2.tex_coords.empty());
  EXPECT_EQ(bits(o2.tex_coords[0].x), 0x40288fe7u);
  EXPECT_EQ(bits(o2.tex_coords[0].y), 0x3fad4c26u);
}

// The other binary multi-material file: one-decimal floats with double spaces
// ("Am:  0.0  0.0  0.0"), a .TGA texture.
TEST(RealFilesHandCheck, BinaryMultiMaterialDirection) {
  AAM_REQUIRE_REAL_FILES();
  Document doc;
  ASSERT_NO_FATAL_FAILURE(load(real_path("shapes_direction.AAM"), &doc));
  EXPECT_EQ(doc.encoding, aam::Encoding::Binary);
  ASSERT_EQ(doc.materials.size(), 2u);
  EXPECT_EQ(doc.materials[0].name, std::optional<std::string>("metal"));
  EXPECT_EQ(doc.materials[0].primary.texture.file, std::optional<std::string>("METAL.JPG"));
  ASSERT_TRUE(doc.materials[0].diffuse.has_value());
  EXPECT_EQ(doc.materials[0].diffuse->r, 0.7f); // Di:  0.7  0.0  0.0
  EXPECT_EQ(doc.materials[0].diffuse->g, 0.0f);
  EXPECT_EQ(doc.materials[0].shininess, std::optional<float>(0.3f));
  EXPECT_EQ(doc.materials[1].name, std::optional<std::string>("cock"));
  EXPECT_EQ(doc.materials[1].primary.texture.file, std::optional<std::string>("COCK.TGA"));
  EXPECT_EQ(doc.materials[1].ambient->r, 0.2f); // Am:  0.2  0.0  0.0
  // 9 objects; 7 on material 0 then 2 on material 1, each with as many UVs
  // as vertices and one TI stream.
  const std::vector<std::string> objects = {"Cylinder01", "Text04",     "Text03",     "Text02", "Text01",
                                            "Cylinder03", "Cylinder02", "WHEATERVAN", "Line02"};
  const std::vector<size_t> verts = {29, 24, 89, 70, 20, 20, 20, 645, 272};
  const std::vector<size_t> tris = {24, 44, 72, 136, 36, 24, 24, 1290, 104};
  ASSERT_EQ(doc.objects.size(), objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    SCOPED_TRACE(objects[k]);
    const Object& o = doc.objects[k];
    EXPECT_EQ(o.name, objects[k]);
    EXPECT_EQ(o.material_id, k < 7 ? 0 : 1);
    EXPECT_EQ(o.positions.size(), verts[k]);
    EXPECT_EQ(o.tex_coords.size(), verts[k]);
    ASSERT_EQ(o.groups.size(), 1u);
    EXPECT_EQ(o.groups[0].triangles.size(), tris[k]);
    EXPECT_EQ(o.groups[0].tex_stream_count(), 1);
  }
}

} // namespace
